#include "Interrupt.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <ctime>
#include <iostream>
#include <string>
#include <thread>

#include "dor/core/PointCloudIO.hpp"

namespace {

std::atomic<int> received{0};

sigset_t interruptSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

[[noreturn]] void watch(sigset_t set) {
  int sig = 0;
  while (sigwait(&set, &sig) != 0) {
  }
  received = sig;
  // The run stops at its next check; a stage that does not get there in time, or a second
  // signal, ends it here.
  timespec grace{0, 500'000'000};
  sigtimedwait(&set, nullptr, &grace);
  dor::abandonWritesInProgress();
  const std::string message = std::string("dor: interrupted by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") +
                              "; earlier outputs are as they were\n";
  [[maybe_unused]] const auto written = write(STDERR_FILENO, message.data(), message.size());
  _exit(128 + sig);
}

}  // namespace

void watchInterrupts() {
  const sigset_t set = interruptSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread(watch, set).detach();
}

int interruptSignal() {
  return received;
}

void InterruptObserver::stageStarted(const std::string& stage) {
  if (print_) std::cerr << "dor: " << stage << std::endl;
}
