#include <iomanip>
#include <iostream>
#include <memory>

#include "Commands.hpp"
#include "InputOptions.hpp"
#include "Interrupt.hpp"
#include "dor/core/HandDecisions.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/Report.hpp"

void addRunCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "remove dynamic objects from a frame pair");
  auto options = std::make_shared<InputOptions>();
  auto out = std::make_shared<std::string>();
  auto progress = std::make_shared<bool>(false);
  auto overrides = std::make_shared<std::string>();
  options->addTo(*cmd);
  cmd->add_option("--out", *out, "output folder")->required();
  cmd->add_option("--overrides", *overrides,
                  "hand decisions (JSON, as dor-gui saves and exports them) applied to the result");
  cmd->add_flag("--progress", *progress, "print each stage on stderr as it starts");
  cmd->callback([options, out, overrides, progress] {
    InterruptObserver observer(*progress);
    const auto spec = options->resolve();
    dor::refuseOutputsOverInputs(
        *out, {spec.a, spec.b, spec.pose_b_to_a, spec.imu, options->parameters.paramsFile, *overrides});
    const auto params = options->params();
    const auto decisions =
        overrides->empty() ? dor::HandDecisionFile{} : dor::loadHandDecisionsFile(*overrides);
    observer.stageStarted("reading");
    const auto pair = dor::loadFramePair(spec, params.align);
    auto result = dor::runPipeline(pair, params, &observer);
    const auto found = dor::applyHandDecisions(result, decisions.decisions);
    for (std::size_t k = 0; k < found.size(); ++k)
      if (found[k] < 0)
        result.warnings.push_back(*overrides + ": hand decision " + std::to_string(k) + " (" +
                                  std::to_string(decisions.decisions[k].indices.size()) + " points of " +
                                  (decisions.decisions[k].frame == 0 ? "A" : "B") + ") matches no cluster");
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
