#include <iomanip>
#include <iostream>
#include <memory>

#include "Commands.hpp"
#include "InputOptions.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/Report.hpp"

void addRunCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "remove dynamic objects from a frame pair");
  auto options = std::make_shared<InputOptions>();
  auto out = std::make_shared<std::string>();
  options->addTo(*cmd);
  cmd->add_option("--out", *out, "output folder")->required();
  cmd->callback([options, out] {
    const auto params = options->params();
    const auto pair = dor::loadFramePair(options->resolve(), params.align);
    const auto result = dor::runPipeline(pair, params);
    dor::writeRunOutputs(*out, pair, result, params);
    for (const auto& w : result.warnings) std::cerr << "dor: warning: " << w << "\n";
    const auto dynamicA = result.count(result.a, dor::PointLabel::Dynamic);
    int dynamicClusters = 0;
    for (const auto& c : result.clusters) dynamicClusters += c.dynamic;
    double total = 0;
    std::cout << std::fixed << std::setprecision(1);
    for (const auto& s : result.stages) {
      std::cout << s.name << " " << s.ms << " ms, ";
      total += s.ms;
    }
    std::cout << "total " << total << " ms\n"
              << "A: " << pair.a.size() << " points, " << dynamicA << " removed; " << dynamicClusters
              << " of " << result.clusters.size() << " clusters dynamic; wrote " << *out << "\n";
  });
}
