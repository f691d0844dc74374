// Throughput of dor clean on a generated 40-scan drive: scans per second (wall, all cores and
// with one thread) and the mean time of each stage per scan, then the merge. Asserts nothing.
//   dor_clean_bench [SCANS] [POINTS_SCALE]
#include <tbb/global_control.h>

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "dor/core/SequenceCleaner.hpp"
#include "dor/sim/KittiWriter.hpp"
#include "dor/sim/Sequence.hpp"

namespace fs = std::filesystem;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

void clean(const std::shared_ptr<const dor::ScanSequence>& sequence, const fs::path& out,
           std::size_t threads) {
  fs::remove_all(out);
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  auto start = std::chrono::steady_clock::now();
  const auto summary = dor::cleanSequence(sequence, dor::PipelineParams{}, dor::CleanOptions{}, out.string());
  const double cleaning = seconds(start);
  start = std::chrono::steady_clock::now();
  const auto merged = dor::mergeCleanedSequence(sequence, out.string());
  std::printf(
      "%zu thread(s): %zu scans in %.1f s, %.2f scans/s; merge %.1f s (%zu map points)\n  per scan:", threads,
      summary.cleaned, cleaning, summary.cleaned / cleaning, seconds(start), merged.map_points);
  for (const auto& s : dor::sumStages(summary.records))
    std::printf(" %s %.1f ms", s.name.c_str(), s.ms / static_cast<double>(summary.records.size()));
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  dor::sim::SceneConfig config;
  config.frames = argc > 1 ? std::atoi(argv[1]) : 40;
  config.lidar.points_scale = argc > 2 ? std::atof(argv[2]) : 1.0;
  const fs::path work = fs::temp_directory_path() / ("dor_clean_bench_" + std::to_string(::getpid()));
  dor::sim::writeKittiSequence(dor::sim::generateSequence(config), (work / "seq").string());
  const auto sequence = dor::openKittiScans((work / "seq").string());
  std::printf("generated drive: %zu scans, %zu points in the first\n", sequence->size(),
              sequence->readScan(0).size());
  clean(sequence, work / "out", std::max(1u, std::thread::hardware_concurrency()));
  clean(sequence, work / "out", 1);
  fs::remove_all(work);
}
