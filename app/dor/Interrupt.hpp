#pragma once

#include "dor/core/Progress.hpp"

// SIGINT and SIGTERM end `dor` within a second, leaving no temporary file and earlier outputs
// intact. Both signals are blocked in every thread and taken by a watcher thread, so no code runs
// in a signal handler: the watcher asks the run to cancel (checked between stages and between
// written files); when the run has not ended half a second later, or on a second signal, it
// removes the temporaries of writes in progress and ends the process with 128 + the signal.
// Call before any other thread starts.
void watchInterrupts();

// The signal that asked to stop, 0 when none came.
int interruptSignal();

// Cancels when a signal came; with `print`, reports each stage on stderr as it starts.
class InterruptObserver : public dor::ProgressObserver {
 public:
  explicit InterruptObserver(bool print) : print_(print) {}
  void stageStarted(const std::string& stage) override;
  bool cancelRequested() const override { return interruptSignal() != 0; }

 private:
  bool print_;
};
