#pragma once

#include <string>

namespace dor {

// Progress and cancellation as the core sees them; front ends adapt it (a Qt adapter lives in
// ui/). A null observer is allowed everywhere.
class ProgressObserver {
 public:
  virtual ~ProgressObserver() = default;
  virtual void stageStarted(const std::string& /*stage*/) {}
  virtual bool cancelRequested() const { return false; }
};

// Thrown between stages when the observer asks to cancel.
struct Cancelled {};

}  // namespace dor
