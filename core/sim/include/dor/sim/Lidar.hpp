#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/sim/RayCaster.hpp"

namespace dor::sim {

// A spinning multi-beam LiDAR.
struct LidarConfig {
  // Beam elevations (deg, any order), e.g. a sensor's published table (see SensorProfile.hpp).
  // When empty, the preset for `beams` (elevations, top to bottom):
  //   16: VLP-16-like, +15..-15 deg, 2 deg apart
  //   64: HDL-64E-like, +2..-8.33 deg (32 beams) and -8.83..-24.8 deg (32 beams)
  //   128: VLS-128-like, +15..-25 deg, densest (0.16 deg) between +5 and -8 deg
  std::vector<double> elevations_deg;
  int beams = 64;                   // preset, when elevations_deg is empty
  double azimuth_res_deg = 0.1728;  // deg between columns; 2083 columns a turn
  // Density multiplier, > 0: beams times sqrt(s) (resampled within the table's elevation
  // range), columns times the rest. 0.25 -> ~30 k points, 16 -> ~2 M points with 64 beams.
  double points_scale = 1.0;

  double min_range = 1.0;         // m, nearer returns are dropped
  double max_range = 120.0;       // m
  double range_noise = 0.02;      // m, 1 sigma, along the ray
  double dropout = 0.03;          // base probability a return is lost; more at long range, dark or grazing
  double intensity_noise = 0.02;  // 1 sigma, reflectance units
  double mount_height = 1.73;     // m above the road (KITTI)
};

// A further sensor of a rig, cast from its own origin; its points join the primary sensor's in
// one cloud, in the primary sensor's frame.
struct RigSensor {
  LidarConfig lidar;  // its beams, azimuth step, noise and dropout; mount_height is not used
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // this sensor -> primary sensor frame
};

// A merged frame's reference point, in the primary sensor's frame: the mean of the sensors'
// positions (zero without a rig). Visibility is judged from each point's own sensor; this point
// only places the frame (reported ranges, the GUI's view).
Eigen::Vector3d rigOrigin(const std::vector<RigSensor>& rig);

// Throws std::invalid_argument on an unsupported beam count, a table of fewer than 2 distinct
// elevations within +-90 deg, or a non-positive scale or range.
void validate(const LidarConfig& config);
// Beam elevations (rad), top beam first, after points_scale.
std::vector<double> beamElevations(const LidarConfig& config);
// Azimuth columns per turn, after points_scale.
int azimuthColumns(const LidarConfig& config);

struct LidarScan {
  Cloud::Ptr cloud = std::make_shared<Cloud>();  // sensor frame, reflectance in [0, 1]
  std::vector<uint32_t> labels;                  // packed, one per point
};

// One instantaneous turn from `sensor_pose` (sensor -> scene frame; its translation must be the
// caster's origin). Points are ordered like KITTI scans: beam by beam from the top, each beam
// from azimuth 0 (straight ahead) counter-clockwise. `seed` keys the noise, so the beams cast
// in parallel (TBB) give the same bytes as one after another.
LidarScan scan(const RayCaster& caster, const Eigen::Isometry3d& sensor_pose, const LidarConfig& config,
               uint64_t seed);

}  // namespace dor::sim
