#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "ParamOptions.hpp"
#include "SequenceOptions.hpp"
#include "dor/core/Inputs.hpp"
#include "dor/core/Params.hpp"

// The input options shared by `dor run` and `dor-gui --headless`.
struct InputOptions {
  dor::InputSpec spec;
  std::vector<std::size_t> pair;  // --pair I J
  std::string sensorOrigin;       // "X,Y,Z"
  ParamOptions parameters;        // --preset, --params
  std::optional<double> timeA, timeB;
  std::string align = "auto";
  std::string viewpoint = "pose";
  SequenceOptions bag;  // --bag, --topic, --pose-topic (scans addressed by --pair)

  void addTo(CLI::App& app);
  // Checks the combination and fills `spec`; throws std::runtime_error on a bad one.
  dor::InputSpec resolve() const;
  dor::PipelineParams params() const { return parameters.params(); }
};
