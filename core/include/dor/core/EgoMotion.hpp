#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dor/core/Frame.hpp"

// Ego motion between two frames: from an IMU stream, or by registering the frames.
namespace dor {

// One IMU reading. Both vectors are in the sensor (LiDAR) frame, as core/sim generates and
// writes them: the velocity is the sensor's own velocity expressed in its body frame.
struct ImuSample {
  double t = 0.0;                                      // s
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();      // rad/s, sensor frame
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, sensor frame
};

// CSV with the header `time,wx,wy,wz,vx,vy,vz` (s, rad/s, m/s), one sample a line, times strictly
// increasing. Throws std::runtime_error "<path>:<line>: <problem>".
std::vector<ImuSample> readImuCsv(const std::string& path);

// The B-to-A transform (maps points of the frame at timeB into the frame at timeA) from the
// angular rate and body-frame velocity, linearly interpolated between samples and integrated on
// SO(3) with the midpoint rule (position by Simpson's rule). timeB < timeA is allowed. Throws
// std::invalid_argument when the samples are unsorted or do not cover [timeA, timeB].
Eigen::Matrix4d integrateImu(const std::vector<ImuSample>& samples, double timeA, double timeB);

// Registration parameters. Every field in its unit, range in brackets; validate() checks them.
struct AlignParams {
  // Coarse-to-fine schedule: level l (0 = coarsest) uses voxel * 2^(levels-1-l) and
  // max_correspondence * 2^(levels-1-l).
  double voxel = 0.5;               // m, finest voxel size, [0.05, 10]
  int levels = 3;                   // coarse-to-fine levels, [1, 5]
  int max_iterations = 30;          // Gauss-Newton iterations per level, [1, 1000]
  double max_correspondence = 1.0;  // m, finest-level correspondence distance, (0, 50]
  double kernel_share = 0.3;        // Geman-McClure scale as a share of the correspondence distance, (0, 1]
  double convergence_rotation = 1e-5;     // rad, an update below this and ...
  double convergence_translation = 1e-4;  // m, ... this ends a level, > 0

  // Ground: one near-horizontal RANSAC plane, removed from both clouds before registering.
  bool remove_ground = true;
  double ground_threshold = 0.25;   // m, inlier distance to the plane, [0.01, 2]
  double ground_max_tilt_deg = 10;  // deg, between the plane normal and the sensor's z axis, [0, 90]

  // Quality: a result below min_fitness or above max_rmse carries a warning.
  double min_fitness = 0.5;  // share of B points with a correspondence, [0, 1]
  double max_rmse = 0.2;     // m, point-to-plane residual, > 0

  int threads = 2;  // worker threads, [1, 64]

  std::vector<std::string> validate() const;  // one message per bad field, empty when valid
};

struct AlignmentResult {
  Eigen::Matrix4d b_to_a = Eigen::Matrix4d::Identity();
  double fitness = 0.0;    // share of (downsampled, non-ground) B points with a correspondence within
                           // max_correspondence at the finest level
  double rmse = 0.0;       // m, point-to-plane residual of those correspondences
  bool converged = false;  // the finest level converged before max_iterations
  int iterations = 0;      // over all levels
  std::vector<std::string> warnings;
};

// Registers B to A with robust point-to-plane ICP on voxel-downsampled non-ground points,
// starting from `initial` (B to A). The masks, one entry per ORIGINAL point (1 = don't use),
// leave out points known to move. Throws std::invalid_argument on invalid parameters or a mask
// of the wrong size; too few usable points return `initial` with a warning.
AlignmentResult alignFrames(const Cloud& a, const Cloud& b, const Eigen::Matrix4d& initial,
                            const AlignParams& params, const std::vector<char>* excludeA = nullptr,
                            const std::vector<char>* excludeB = nullptr);

}  // namespace dor
