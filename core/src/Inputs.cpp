#include "dor/core/Inputs.hpp"

#include <Eigen/LU>
#include <stdexcept>

#include "dor/core/EgoMotion.hpp"
#include "dor/core/Kitti.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Transforms.hpp"

namespace dor {

FramePair loadFramePair(const InputSpec& spec, const AlignParams& align) {
  FramePair pair;
  auto& how = pair.transform;
  std::optional<KittiSequence> sequence;
  if (!spec.kitti.empty()) {
    if (!spec.a.empty() || !spec.b.empty())
      throw std::runtime_error("give either a sequence folder or two files, not both");
    sequence = openKittiSequence(spec.kitti);
    pair.a = readKittiBin(sequence->scanPath(spec.index_a));
    pair.b = readKittiBin(sequence->scanPath(spec.index_b));
    if (sequence->times.size() > std::max(spec.index_a, spec.index_b)) {
      pair.a.timestamp = sequence->times[spec.index_a];
      pair.b.timestamp = sequence->times[spec.index_b];
    }
  } else {
    if (spec.a.empty() || spec.b.empty()) throw std::runtime_error("two input frames are needed (A and B)");
    pair.a = readFrame(spec.a);
    pair.b = readFrame(spec.b);
  }
  // A frame without points cannot be judged, nor judge the other: an input error.
  for (const Frame* f : {&pair.a, &pair.b})
    if (f->size() == 0) throw std::runtime_error(f->source + ": no points (an empty frame)");
  if (spec.viewpoint == InputSpec::Viewpoint::Origin)
    for (Frame* f : {&pair.a, &pair.b})
      if (f->viewpoint) {
        f->sensor_origin = f->viewpoint->topRightCorner<3, 1>().cast<float>();
        f->viewpoint.reset();
      }
  if (spec.sensor_origin) pair.a.sensor_origin = pair.b.sensor_origin = *spec.sensor_origin;

  if (!spec.pose_b_to_a.empty()) {
    pair.b_to_a = readMatrixFile(spec.pose_b_to_a);
    how.source = "pose file";
  } else if (!spec.imu.empty()) {
    const auto ta = spec.time_a ? spec.time_a : pair.a.timestamp;
    const auto tb = spec.time_b ? spec.time_b : pair.b.timestamp;
    if (!ta || !tb)
      throw std::runtime_error(spec.imu + ": frame times are needed (--time-a/--time-b or times.txt)");
    try {
      pair.b_to_a = integrateImu(readImuCsv(spec.imu), *ta, *tb);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(spec.imu + ": " + e.what());
    }
    pair.a.timestamp = ta;
    pair.b.timestamp = tb;
    how.source = "IMU";
  } else if (sequence && sequence->hasPoses()) {
    pair.b_to_a = sequence->transform(spec.index_a, spec.index_b);
    how.source = "sequence poses";
  } else if (pair.a.viewpoint && pair.b.viewpoint) {
    pair.b_to_a = pair.a.viewpoint->inverse() * *pair.b.viewpoint;
    how.source = "PCD viewpoints";
  }
  if (spec.align == InputSpec::Align::Register || spec.align == InputSpec::Align::Identity) {
    pair.b_to_a = Eigen::Matrix4d::Identity();
    how.source = spec.align == InputSpec::Align::Identity ? "identity (chosen)" : "";
  }
  const bool given = !how.source.empty();
  if ((!given && spec.align == InputSpec::Align::Auto) || spec.align == InputSpec::Align::Refine ||
      spec.align == InputSpec::Align::Register) {
    const auto aligned = alignFrames(*pair.a.cloud, *pair.b.cloud, pair.b_to_a, align);
    pair.b_to_a = aligned.b_to_a;
    how.registered = true;
    how.fitness = aligned.fitness;
    how.rmse = aligned.rmse;
    how.source = given ? how.source + ", refined by registration" : "registration";
    for (const auto& w : aligned.warnings) pair.warnings.push_back("registration: " + w);
  } else if (!given) {
    how.source = "identity";
    pair.warnings.push_back(
        "no transform given (pose file, sequence poses, IMU or PCD VIEWPOINTs) and registration off: "
        "identity "
        "used, as for a stationary sensor");
  }
  return pair;
}

}  // namespace dor
