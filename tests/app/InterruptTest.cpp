// `dor run` killed by SIGINT or SIGTERM at random points, many times: it must end with 130 or
// 143, leave no temporary file in the output folder and keep the earlier complete outputs, or
// (when the signal came too late) have written the new ones whole. `dor clean` the same way: it
// ends at once, leaves complete scans only, and the same command resumes to the same bytes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "../core/CleanTestUtil.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

extern char** environ;

namespace {

const std::vector<std::string> kOutputs = {"static_a.pcd", "dynamic_a.pcd", "labels_a.bin", "labels_b.bin",
                                           "report.json"};

std::string contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The bytes of every output but report.json, whose stage times differ from run to run, and of
// report.json its counts.
std::map<std::string, std::string> outputsOf(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& name : kOutputs) {
    if (!fs::exists(dir / name)) continue;
    std::string bytes = contents(dir / name);
    if (name == "report.json") bytes = bytes.substr(bytes.find("\"counts\""), 400);
    out[name] = bytes;
  }
  return out;
}

// `dor` with its stderr on a pipe.
struct Child {
  pid_t pid = -1;
  int err = -1;
  std::string stderrText;

  explicit Child(const std::vector<std::string>& args) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0)
      throw std::runtime_error("posix_spawn");
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    err = fds[0];
  }
  ~Child() {
    if (err >= 0) close(err);
  }
  // Reads what stderr holds within `ms`; false at its end.
  bool read(int ms) {
    pollfd p{err, POLLIN, 0};
    if (poll(&p, 1, ms) <= 0) return true;
    char buffer[4096];
    const ssize_t n = ::read(err, buffer, sizeof buffer);
    if (n > 0) stderrText.append(buffer, static_cast<std::size_t>(n));
    return n > 0;
  }
  // Waits up to `timeout` for the exit; -1 when it is still running.
  int wait(std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (Clock::now() > end) return -1;
      read(1);
    }
    while (read(0)) {
    }
    return status;
  }
  // Sends `sig` and waits up to 10 s for the exit: its status, or -1 when it had to be killed.
  // `slowestMs` keeps the longest time from a signal to an exit.
  int interrupt(int sig, double& slowestMs) {
    kill(pid, sig);
    const auto sent = Clock::now();
    const int status = wait(std::chrono::seconds(10));
    if (status == -1) {
      kill(pid, SIGKILL);
      wait(std::chrono::seconds(10));
      return -1;
    }
    slowestMs = std::max(slowestMs, std::chrono::duration<double, std::milli>(Clock::now() - sent).count());
    return status;
  }
};

int runToEnd(const std::vector<std::string>& args) {
  Child child(args);
  const int status = child.wait(std::chrono::minutes(2));
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(Interrupt, KilledAtRandomPointsARunLeavesEarlierOutputsOrNewOnesWhole) {
  const fs::path dir =
      fs::temp_directory_path() / ("dor_interrupt_" + std::to_string(std::random_device{}()));
  fs::create_directories(dir);
  const std::string dor = DOR_BIN, seq = (dir / "seq").string();
  ASSERT_EQ(runToEnd({dor, "demo", "--out", seq}), 0);
  const std::vector<std::string> run = {dor, "run", "--kitti",    seq,    "--pair",
                                        "0", "1",   "--progress", "--out"};
  auto runInto = [&](const fs::path& out, const std::string& pair) {
    auto args = run;
    args[5] = pair;
    args.push_back(out.string());
    return args;
  };
  // The earlier outputs (B against A) and what this run writes when it is not stopped.
  ASSERT_EQ(runToEnd(runInto(dir / "earlier", "1")), 0);
  const auto before = Clock::now();
  ASSERT_EQ(runToEnd(runInto(dir / "complete", "0")), 0);
  const auto runTime = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - before);
  const auto earlier = outputsOf(dir / "earlier"), complete = outputsOf(dir / "complete");
  ASSERT_EQ(earlier.size(), kOutputs.size());
  ASSERT_NE(earlier, complete);

  // Half of the kills at a random time, half just after a stage starts (writing included).
  const std::vector<std::string> stages = {"reading",  "motion", "outliers", "ground",
                                           "clusters", "change", "decision", "writing"};
  std::mt19937 rng(7);
  std::map<std::string, int> endings;
  double slowestMs = 0;
  constexpr int kKills = 40;
  for (int k = 0; k < kKills; ++k) {
    const fs::path out = dir / "out";
    fs::remove_all(out);
    fs::copy(dir / "earlier", out);
    const int sig = k % 2 ? SIGTERM : SIGINT;
    Child child(runInto(out, "0"));
    const auto start = Clock::now();
    std::string waitedFor;
    if (k % 4 < 2) {
      const auto at =
          std::chrono::microseconds(std::uniform_int_distribution<long>(0, runTime.count() * 11 / 10)(rng));
      while (Clock::now() - start < at && child.read(1)) {
      }
    } else {
      waitedFor = "dor: " + stages[static_cast<std::size_t>(k / 4) % stages.size()] + "\n";
      while (child.stderrText.find(waitedFor) == std::string::npos && child.read(100)) {
      }
      std::this_thread::sleep_for(
          std::chrono::microseconds(std::uniform_int_distribution<int>(0, 20000)(rng)));
    }
    const bool started = child.stderrText.find("dor: reading") != std::string::npos;
    const int status = child.interrupt(sig, slowestMs);
    if (status == -1) FAIL() << "kill " << k << ": still running 10 s after the signal\n" << child.stderrText;

    // Killed before main() could take the signal (while loading) it died of it, never later.
    if (WIFSIGNALED(status)) {
      EXPECT_FALSE(started) << "kill " << k << ": died of signal " << WTERMSIG(status) << "\n"
                            << child.stderrText;
      EXPECT_EQ(WTERMSIG(status), sig);
    } else {
      const int code = WEXITSTATUS(status);
      EXPECT_TRUE(code == 128 + sig || code == 0) << "kill " << k << ": exit " << code << "\n"
                                                  << child.stderrText;
    }
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(out)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    auto expected = kOutputs;
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(names, expected) << "kill " << k << ": a temporary or missing file";
    const auto now = outputsOf(out);
    const bool kept = now == earlier, replaced = now == complete;
    EXPECT_TRUE(kept || replaced) << "kill " << k << ": outputs mixed or damaged";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      EXPECT_TRUE(replaced) << "kill " << k;
    }
    std::string stage = "before reading";
    for (const auto& s : stages)
      if (child.stderrText.find("dor: " + s + "\n") != std::string::npos) stage = s;
    ++endings[stage + (replaced ? " (new outputs)" : "")];
  }
  std::cout << kKills << " kills of a " << runTime.count() / 1000 << " ms run; slowest exit " << slowestMs
            << " ms after the signal; last stage reached:";
  for (const auto& [stage, n] : endings) std::cout << " " << stage << " " << n << ",";
  std::cout << "\n";
  fs::remove_all(dir);
}

namespace {

// Temporaries (see dor::writeFileAtomically) anywhere under `dir`.
std::vector<std::string> temporariesIn(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp") != std::string::npos) found.push_back(entry.path());
  return found;
}

}  // namespace

TEST(Interrupt, AnInterruptedCleanEndsAtOnceAndResumesToTheSameBytes) {
  const fs::path dir =
      fs::temp_directory_path() / ("dor_interrupt_clean_" + std::to_string(std::random_device{}()));
  fs::create_directories(dir);
  const std::string dor = DOR_BIN, seq = (dir / "seq").string();
  ASSERT_EQ(runToEnd({dor, "demo", "--frames", "12", "--points-scale", "0.25", "--out", seq}), 0);
  const auto clean = [&](const fs::path& out) {
    return std::vector<std::string>{dor, "clean", "--kitti", seq, "--out", out.string()};
  };
  const auto before = Clock::now();
  ASSERT_EQ(runToEnd(clean(dir / "whole")), 0);
  const auto runTime = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - before);

  // One folder, interrupted again and again; each run gets a little further.
  const fs::path out = dir / "out";
  std::mt19937 rng(11);
  double slowestMs = 0;
  int interrupted = 0;
  for (int k = 0; k < 12; ++k) {
    const int sig = k % 2 ? SIGTERM : SIGINT;
    Child child(clean(out));
    const auto at =
        std::chrono::microseconds(std::uniform_int_distribution<long>(0, runTime.count() / 3)(rng));
    const auto start = Clock::now();
    while (Clock::now() - start < at && child.read(1)) {
    }
    const int status = child.interrupt(sig, slowestMs);
    if (status == -1) FAIL() << "kill " << k << ": still running 10 s after the signal\n" << child.stderrText;
    if (WIFSIGNALED(status)) {  // before main() took the signals
      EXPECT_EQ(WTERMSIG(status), sig);
    } else {
      const int code = WEXITSTATUS(status);
      EXPECT_TRUE(code == 128 + sig || code == 0) << "kill " << k << ": exit " << code << "\n"
                                                  << child.stderrText;
      interrupted += code == 128 + sig;
      if (code == 128 + sig && child.stderrText.find("dor clean: interrupted") != std::string::npos) {
        EXPECT_NE(child.stderrText.find("resumes where it stopped"), std::string::npos) << child.stderrText;
      }
    }
    if (fs::exists(out)) {
      EXPECT_EQ(temporariesIn(out), std::vector<std::string>{}) << "kill " << k;
    }
  }
  EXPECT_GT(interrupted, 0);
  const int resumed = runToEnd(clean(out));
  ASSERT_EQ(resumed, 0);
  EXPECT_EQ(dor::test::cleanOutputs(out), dor::test::cleanOutputs(dir / "whole"));
  std::cout << interrupted << " of 12 interrupts of a " << runTime.count() / 1000
            << " ms clean took effect; slowest exit " << slowestMs << " ms after the signal\n";
  fs::remove_all(dir);
}
