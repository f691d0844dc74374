#pragma once

#include <string>

#include "InputOptions.hpp"

struct HeadlessOptions {
  const InputOptions* inputs = nullptr;
  bool hasInputs = false;  // false: the demo scene
  std::string out;
  std::string size = "1280x960";
  std::string camera = "home";
};

// dor-gui --headless: the four views and the grid as PNGs plus what `dor run` writes.
// Returns the exit code: 0, 2 for bad input, 1 for any other failure.
int runHeadless(const HeadlessOptions& options);
