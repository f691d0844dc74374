// Per-stage pipeline times on the real KITTI pair (when present) and on generated frames of
// growing size. Prints medians; asserts nothing.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "dor/core/Inputs.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/sim/Sequence.hpp"

namespace {

void measure(const std::string& name, const dor::FramePair& pair, int repetitions) {
  std::map<std::string, std::vector<double>> times;
  std::vector<double> totals;
  for (int r = 0; r < repetitions; ++r) {
    const auto result = dor::runPipeline(pair, dor::PipelineParams{});
    double total = 0;
    for (const auto& s : result.stages) times[s.name].push_back(s.ms), total += s.ms;
    totals.push_back(total);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("%-24s %8zu pts  total %8.1f ms |", name.c_str(), pair.a.size(), median(totals));
  for (const char* stage : dor::IncrementalPipeline::kStages)
    std::printf(" %s %.1f", stage, median(times[stage]));
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const std::string kitti = std::string(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00";
  if (std::filesystem::exists(kitti)) {
    dor::InputSpec spec;
    spec.kitti = kitti;
    measure("kitti 00 pair 0-1", dor::loadFramePair(spec), repetitions);
  } else {
    std::printf("kitti: skipped, no data at %s\n", kitti.c_str());
  }
  for (double scale : {0.25, 1.0, 4.0}) {
    dor::sim::SceneConfig config;
    config.lidar.points_scale = scale;
    const auto sequence = dor::sim::generateSequence(config);
    dor::FramePair pair;
    pair.a = sequence.frames[0].frame;
    pair.b = sequence.frames[1].frame;
    pair.b_to_a = sequence.transformBToA(0, 1);
    measure("demo scale " + std::to_string(scale).substr(0, 4), pair, repetitions);
  }
}
