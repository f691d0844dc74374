// Ego-motion accuracy and registration time: generated straight and curve pairs (IMU and
// registration) and, when given, a KITTI sequence folder (registration of scan 1 to scan 0).
//   dor_ego_motion_bench [kitti-sequence-dir] [repetitions]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "dor/core/EgoMotion.hpp"
#include "dor/core/Kitti.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Transforms.hpp"
#include "dor/sim/Sequence.hpp"

namespace {

struct Timing {
  double wall_ms, cpu_ms;  // medians; CPU time over all threads
};

Timing time(const dor::Cloud& a, const dor::Cloud& b, int repetitions, dor::AlignmentResult& last) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t startCpu = std::clock();
    last = dor::alignFrames(a, b, Eigen::Matrix4d::Identity(), dor::AlignParams{});
    cpu.push_back(1000.0 * static_cast<double>(std::clock() - startCpu) / CLOCKS_PER_SEC);
    wall.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

void report(const char* name, std::size_t pointsA, std::size_t pointsB, const Eigen::Matrix4d& truth,
            const dor::AlignmentResult& r, const Timing& t) {
  std::printf(
      "%-22s %zu/%zu pts  rot %.4f deg  trans %.4f m  fitness %.3f  rmse %.3f m  it %d  %s  %.1f ms (cpu "
      "%.1f ms)\n",
      name, pointsA, pointsB, dor::rotationErrorDeg(truth, r.b_to_a), dor::translationError(truth, r.b_to_a),
      r.fitness, r.rmse, r.iterations, r.converged ? "converged" : "NOT converged", t.wall_ms, t.cpu_ms);
  for (const auto& w : r.warnings) std::printf("    warning: %s\n", w.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string kitti = argc > 1 ? argv[1] : "";
  const int repetitions = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;

  for (const auto motion : {dor::sim::SceneConfig::Motion::Straight, dor::sim::SceneConfig::Motion::Curve}) {
    dor::sim::SceneConfig config;
    config.motion = motion;
    const auto seq = dor::sim::generateSequence(config);
    const char* name = motion == dor::sim::SceneConfig::Motion::Straight ? "straight" : "curve";
    const Eigen::Matrix4d truth = seq.transformBToA(0, 1);

    std::vector<dor::ImuSample> imu;
    for (const auto& s : seq.imu) imu.push_back({s.time, s.angular_velocity, s.linear_velocity});
    const Eigen::Matrix4d fromImu = dor::integrateImu(imu, seq.frames[0].time, seq.frames[1].time);
    std::printf("%-22s IMU: rot %.4f deg  trans %.4f m\n", name, dor::rotationErrorDeg(truth, fromImu),
                dor::translationError(truth, fromImu));

    dor::AlignmentResult r;
    const auto& a = *seq.frames[0].frame.cloud;
    const auto& b = *seq.frames[1].frame.cloud;
    const Timing t = time(a, b, repetitions, r);
    report((std::string(name) + " registration").c_str(), a.size(), b.size(), truth, r, t);
  }

  if (!kitti.empty() && std::filesystem::exists(kitti)) {
    const auto seq = dor::openKittiSequence(kitti);
    const auto a = dor::readFrame(seq.scanPath(0));
    const auto b = dor::readFrame(seq.scanPath(1));
    dor::AlignmentResult r;
    const Timing t = time(*a.cloud, *b.cloud, repetitions, r);
    report("KITTI 00 scan 1 -> 0", a.size(), b.size(), seq.transform(0, 1), r, t);
  }
  return 0;
}
