// Outlier removal and clustering per frame: PCL's versions (the reference) against the fast
// ones, on the real KITTI scan (when present) and on generated frames of growing size. Prints
// medians (wall and CPU) and whether the results agree; asserts nothing. Usage: dor_stages_bench
// [repetitions]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "dor/core/FastStages.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Stages.hpp"
#include "dor/sim/Sequence.hpp"

namespace {

struct Times {
  double wall, cpu;  // ms, medians; cpu summed over the process's threads
};

// Medians of `repetitions` runs; a run slower than 5 s is not repeated. CPU time shows the work
// done when other processes compete for the cores.
template <typename Run>
Times median(int repetitions, const Run& run) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t startCpu = std::clock();
    run();
    cpu.push_back(1000.0 * static_cast<double>(std::clock() - startCpu) / CLOCKS_PER_SEC);
    wall.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    if (wall.back() > 5000) break;
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

std::vector<dor::Indices> canonical(std::vector<dor::Indices> clusters) {
  for (auto& c : clusters) std::sort(c.begin(), c.end());
  std::sort(clusters.begin(), clusters.end());
  return clusters;
}

void measure(const std::string& name, const dor::Cloud& cloud, int repetitions) {
  const dor::Indices all = dor::finiteIndices(cloud);
  dor::OutlierResult pclOutliers, fastOutliers;
  const Times pclOutlier =
      median(repetitions, [&] { pclOutliers = dor::removeOutliers(cloud, all, dor::OutlierParams{}); });
  const Times fastOutlier =
      median(repetitions, [&] { fastOutliers = dor::removeOutliersFast(cloud, all, dor::OutlierParams{}); });
  const auto rest = dor::removeGround(cloud, pclOutliers.inliers, dor::GroundParams{}).rest;
  std::vector<dor::Indices> pclClusters, fastClusters;
  const Times pclCluster =
      median(repetitions, [&] { pclClusters = dor::extractClusters(cloud, rest, dor::ClusterParams{}); });
  const Times fastCluster = median(
      repetitions, [&] { fastClusters = dor::extractClustersFast(cloud, rest, dor::ClusterParams{}); });
  std::printf("%-16s %7zu pts  outliers: pcl %7.1f ms (cpu %7.1f)  fast %6.1f ms (cpu %6.1f)  %s\n",
              name.c_str(), all.size(), pclOutlier.wall, pclOutlier.cpu, fastOutlier.wall, fastOutlier.cpu,
              pclOutliers.outliers == fastOutliers.outliers ? "same" : "DIFFERENT");
  std::printf(
      "%-16s %7zu pts  clusters: pcl %7.1f ms (cpu %7.1f)  fast %6.1f ms (cpu %6.1f)  %s, %zu clusters\n", "",
      rest.size(), pclCluster.wall, pclCluster.cpu, fastCluster.wall, fastCluster.cpu,
      canonical(pclClusters) == canonical(fastClusters) ? "same" : "DIFFERENT", fastClusters.size());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::string kitti = std::string(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00/velodyne/000000.bin";
  if (std::filesystem::exists(kitti))
    measure("kitti 00 000000", *dor::readKittiBin(kitti).cloud, repetitions);
  else
    std::printf("kitti: skipped, no scan at %s\n", kitti.c_str());
  for (const double scale : {0.25, 1.0, 4.0}) {
    dor::sim::SceneConfig config;
    config.frames = 1;
    config.lidar.points_scale = scale;
    const auto sequence = dor::sim::generateSequence(config);
    measure("demo scale " + std::to_string(scale).substr(0, 4), *sequence.frames[0].frame.cloud, repetitions);
  }
}
