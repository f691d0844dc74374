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
  // Starts one with a screen of that size in any case (tests of the window at a screen size).
  static std::unique_ptr<PrivateDisplay> start(int width, int height);
  ~PrivateDisplay();  // stops the server and puts DISPLAY back as it was
  PrivateDisplay(const PrivateDisplay&) = delete;
  PrivateDisplay& operator=(const PrivateDisplay&) = delete;

  const std::string& display() const { return display_; }

 private:
  PrivateDisplay(int pid, std::string display, std::string previous)
      : pid_(pid), display_(std::move(display)), previous_(std::move(previous)) {}
  int pid_;
  std::string display_, previous_;
};

// An executable of that name on PATH, or "".
std::string findOnPath(const std::string& name);

}  // namespace dor::ui
