#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

// Runs the `dor` under test (DOR_BIN) as a user would, from a shell.
struct Run {
  int code = -1;
  std::string out;  // stdout and stderr
};

inline Run runDor(const std::string& args) {
  Run r;
  const std::string command = std::string(DOR_BIN) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) r.out += buffer.data();
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}
