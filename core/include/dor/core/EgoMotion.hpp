#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/core/Params.hpp"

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
