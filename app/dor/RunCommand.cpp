#include <iomanip>
#include <iostream>
#include <memory>

#include "Commands.hpp"
#include "InputOptions.hpp"
#include "Interrupt.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/Report.hpp"

void addRunCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "remove dynamic objects from a frame pair");
  auto options = std::make_shared<InputOptions>();
  auto out = std::make_shared<std::string>();
  auto progress = std::make_shared<bool>(false);
  options->addTo(*cmd);
  cmd->add_option("--out", *out, "output folder")->required();
  cmd->add_flag("--progress", *progress, "print each stage on stderr as it starts");
  cmd->callback([options, out, progress] {
    InterruptObserver observer(*progress);
    const auto spec = options->resolve();
    dor::refuseOutputsOverInputs(*out, {spec.a, spec.b, spec.pose_b_to_a, spec.imu, options->paramsFile});
    const auto params = options->params();
    observer.stageStarted("reading");
    const auto pair = dor::loadFramePair(spec, params.align);
    const auto result = dor::runPipeline(pair, params, &observer);
    dor::writeRunOutputs(*out, pair, result, params, &observer);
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
