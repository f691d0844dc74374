#pragma once

#include <optional>
#include <string>

#include "dor/core/Pipeline.hpp"

namespace dor {

// Where a frame pair comes from, as the front ends (dor, dor-gui) describe it.
struct InputSpec {
  std::string a, b;                              // point cloud files
  std::string kitti;                             // KITTI-style sequence folder (instead of a, b)
  std::size_t index_a = 0, index_b = 1;          // scans of the sequence
  std::string pose_b_to_a;                       // text file with a 3x4 or 4x4 row-major matrix
  std::optional<Eigen::Vector3f> sensor_origin;  // m, overrides the frames' own origin
};

// Reads both frames and works out the B-to-A transform: the pose file, else the sequence's
// poses, else both PCD VIEWPOINTs, else identity (with a warning). Throws std::runtime_error
// naming the file on bad input.
FramePair loadFramePair(const InputSpec& spec);

}  // namespace dor
