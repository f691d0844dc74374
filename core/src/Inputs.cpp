#include "dor/core/Inputs.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dor/core/EgoMotion.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/SensorRig.hpp"
#include "dor/core/Transforms.hpp"

namespace dor {
namespace {

// Drivers of organised clouds (Ouster, Velodyne) write "no return" as a point at exactly
// (0, 0, 0). Those become NaN, so that every stage skips them as it skips non-finite points, and
// the run warns how many of each it dropped. A frame with no usable point is an error.
void dropInvalidPoints(Frame& frame, std::vector<std::string>& warnings) {
  if (frame.size() == 0) throw std::runtime_error(frame.source + ": no points (an empty frame)");
  std::size_t noReturn = 0, nonFinite = 0;
  for (auto& p : *frame.cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++nonFinite;
    } else if (p.x == 0 && p.y == 0 && p.z == 0) {
      p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
      ++noReturn;
    }
  }
  if (noReturn + nonFinite == 0) return;
  frame.cloud->is_dense = false;
  const std::string counts = std::to_string(noReturn) + " at (0, 0, 0) (no return) and " +
                             std::to_string(nonFinite) + " with NaN or infinite coordinates";
  if (noReturn + nonFinite == frame.size())
    throw std::runtime_error(frame.source + ": no usable points (" + counts + ")");
  warnings.push_back(frame.source + ": " + counts + " dropped of " + std::to_string(frame.size()) +
                     " points (labelled noise)");
}

}  // namespace

FramePair loadFramePair(const InputSpec& spec, const AlignParams& align) {
  FramePair pair;
  auto& how = pair.transform;
  auto sequence = spec.sequence;
  if (!spec.kitti.empty() && !sequence) sequence = openKittiScans(spec.kitti);
  std::optional<Eigen::Matrix4d> poseA, poseB;
  if (sequence) {
    if (!spec.a.empty() || !spec.b.empty())
      throw std::runtime_error("give either a sequence folder or two files, not both");
    pair.a = sequence->readScan(spec.index_a, spec.max_points);
    pair.b = sequence->readScan(spec.index_b, spec.max_points);
    poseA = sequence->pose(spec.index_a);
    poseB = sequence->pose(spec.index_b);
  } else {
    if (spec.a.empty() || spec.b.empty()) throw std::runtime_error("two input frames are needed (A and B)");
    pair.a = readFrame(spec.a, spec.max_points);
    pair.b = readFrame(spec.b, spec.max_points);
  }
  for (Frame* f : {&pair.a, &pair.b}) dropInvalidPoints(*f, pair.warnings);
  if (spec.viewpoint == InputSpec::Viewpoint::Origin)
    for (Frame* f : {&pair.a, &pair.b})
      if (f->viewpoint) {
        f->sensor_origin = f->viewpoint->topRightCorner<3, 1>().cast<float>();
        f->viewpoint.reset();
      }
  if (spec.sensor_origin) {
    if (!spec.rig.empty())
      throw std::runtime_error(spec.rig + ": a rig gives each sensor's origin; drop the sensor origin");
    pair.a.sensor_origin = pair.b.sensor_origin = *spec.sensor_origin;
  }
  if (!spec.rig.empty()) {
    const SensorRig rig = readSensorRig(spec.rig);
    for (Frame* f : {&pair.a, &pair.b}) applySensorRig(rig, *f);
  } else {
    for (const Frame* f : {&pair.a, &pair.b})
      if (!f->sensor_field.empty())
        pair.warnings.push_back(f->source +
                                ": has a 'sensor' field, but no rig file gives the sensors' origins (--rig): "
                                "judged as one sensor");
  }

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
  } else if (poseA && poseB) {
    pair.b_to_a = poseA->inverse() * *poseB;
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
