#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "dor/core/Params.hpp"

// --preset NAME and --params FILE, as `dor run`, `dor clean` and `dor-gui` take them.
struct ParamOptions {
  std::string paramsFile;
  std::string preset;  // a name of dor::listPresets(); --params applies over it

  void addTo(CLI::App& app);
  // The preset (or the defaults) with the parameter file over it; throws std::runtime_error
  // naming the file or the unknown preset.
  dor::PipelineParams params() const;
};
