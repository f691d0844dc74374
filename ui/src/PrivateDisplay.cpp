#include "dor/ui/PrivateDisplay.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "dor/ui/OffscreenRenderer.hpp"

// Xlib last: its macros (None, Status, Bool) clash with other headers.
#include <X11/Xlib.h>

namespace dor::ui {

std::string findOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::istringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + name;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return "";
}

bool offscreenRenderingAvailable(std::string* why) {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    if (why)
      *why =
          "no X display (DISPLAY is not set): VTK renders through GLX, even offscreen. Install Xvfb "
          "(apt-get install xvfb) or run under xvfb-run -a -s \"-screen 0 1920x1080x24\"";
    return false;
  }
  Display* x = XOpenDisplay(nullptr);
  if (!x) {
    if (why)
      *why = std::string("cannot open X display '") + display +
             "': start an X server, unset DISPLAY so that dor-gui --headless starts a private Xvfb, or run "
             "under xvfb-run -a -s \"-screen 0 1920x1080x24\"";
    return false;
  }
  XCloseDisplay(x);
  return true;
}

std::unique_ptr<PrivateDisplay> PrivateDisplay::startIfNeeded() {
  const char* current = std::getenv("DISPLAY");
  if (current && *current) return nullptr;
  return start(1920, 1080);
}

std::unique_ptr<PrivateDisplay> PrivateDisplay::start(int width, int height) {
  const char* current = std::getenv("DISPLAY");
  const std::string previous = current ? current : "";
  const std::string screen = std::to_string(width) + "x" + std::to_string(height) + "x24";
  const std::string xvfb = findOnPath("Xvfb");
  if (xvfb.empty())
    throw std::runtime_error(
        "no X display (DISPLAY is not set) and Xvfb is not installed: VTK renders through GLX, even "
        "offscreen. Install it (apt-get install xvfb) or run under xvfb-run -a -s \"-screen 0 "
        "1920x1080x24\"");
  int fds[2];
  if (::pipe(fds) != 0)
    throw std::runtime_error(std::string("cannot start Xvfb: pipe: ") + std::strerror(errno));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot start Xvfb: fork: ") + std::strerror(errno));
  if (pid == 0) {
    // The server goes when we go, even if we crash.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(1);
    ::close(fds[0]);
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
      ::dup2(null, 0);
      ::dup2(null, 1);
      ::dup2(null, 2);
    }
    const std::string fd = std::to_string(fds[1]);
    // -noreset: otherwise the server resets whenever its last client disconnects, and a render
    // window opened just then finds no server.
    ::execl(xvfb.c_str(), "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", screen.c_str(), "-nolisten",
            "tcp", "-noreset", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  // Xvfb writes its display number once it accepts connections.
  std::string number;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  bool complete = false;
  while (!complete && std::chrono::steady_clock::now() < deadline) {
    pollfd p{fds[0], POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0) continue;
    char buffer[32];
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n <= 0) break;  // the server exited
    for (ssize_t i = 0; i < n; ++i) {
      if (buffer[i] == '\n')
        complete = true;
      else
        number += buffer[i];
    }
  }
  ::close(fds[0]);
  if (!complete || number.empty()) {
    ::kill(pid, SIGTERM);
    ::waitpid(pid, nullptr, 0);
    throw std::runtime_error("Xvfb (" + xvfb +
                             ") did not start; run under xvfb-run -a -s \"-screen 0 1920x1080x24\"");
  }
  std::unique_ptr<PrivateDisplay> display(new PrivateDisplay(pid, ":" + number, previous));
  ::setenv("DISPLAY", display->display_.c_str(), 1);
  return display;
}

PrivateDisplay::~PrivateDisplay() {
  if (previous_.empty())
    ::unsetenv("DISPLAY");
  else
    ::setenv("DISPLAY", previous_.c_str(), 1);
  ::kill(pid_, SIGTERM);
  int status = 0;
  for (int i = 0; i < 50; ++i) {
    if (::waitpid(pid_, &status, WNOHANG) == pid_) return;
    ::usleep(20000);
  }
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, &status, 0);
}

}  // namespace dor::ui
