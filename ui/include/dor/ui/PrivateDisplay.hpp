#pragma once

#include <memory>
#include <string>

// Debian's VTK renders through GLX only, so even offscreen images need an X server. Where
// there is none (no DISPLAY), dor-gui --headless starts a private Xvfb for its own use.
namespace dor::ui {

class PrivateDisplay {
 public:
  // With DISPLAY set: nothing to do, returns null. Without: starts `Xvfb -displayfd ...
  // -screen 0 1920x1080x24 -nolisten tcp -noreset` on a free display, waits until it accepts
  // connections and sets DISPLAY. Throws std::runtime_error naming the fix when Xvfb is not
  // installed or does not start.
  static std::unique_ptr<PrivateDisplay> startIfNeeded();
  ~PrivateDisplay();  // stops the server and unsets DISPLAY
  PrivateDisplay(const PrivateDisplay&) = delete;
  PrivateDisplay& operator=(const PrivateDisplay&) = delete;

  const std::string& display() const { return display_; }

 private:
  PrivateDisplay(int pid, std::string display) : pid_(pid), display_(std::move(display)) {}
  int pid_;
  std::string display_;
};

// An executable of that name on PATH, or "".
std::string findOnPath(const std::string& name);

}  // namespace dor::ui
