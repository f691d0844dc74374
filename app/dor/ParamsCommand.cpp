#include <iostream>
#include <nlohmann/json.hpp>

#include "Commands.hpp"
#include "dor/core/Params.hpp"

void addParamsCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("params", "print the default parameters as JSON (the --params format)");
  cmd->callback([] { std::cout << dor::toJson(dor::PipelineParams{}).dump(2) << "\n"; });
}
