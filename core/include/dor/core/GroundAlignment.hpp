#pragma once

#include <Eigen/Core>
#include <vector>

#include "dor/core/Frame.hpp"

// The height and tilt of the B-to-A transform, corrected from the ground both frames saw.
namespace dor {

// The rigid motion (as a 4x4 transform of B's points in A's frame) that lays B's ground onto A's
// where both saw it: the heights of both frames' ground points above A's ground plane `plane`
// (ax + by + cz + d = 0, its normal pointing up), averaged in square cells of `cell` m on that
// plane, and a robust plane fitted to their differences cell by cell. Comparing the same places
// leaves out the shape of the road (slopes, camber), which a comparison of the two frames' fitted
// planes would take for a transform error. Rotates about the plane's point under `pivot` (A's
// sensor) and moves along the plane's normal only: the motion within the plane is the tracked
// clusters' to find. Identity when fewer than `min_cells` cells hold points of both; the height
// alone when those cells lie along a line (no tilt can be told from them). `scale` (m) is the
// difference beyond which a cell counts less (a kerb, a low object taken for ground).
struct GroundAlignment {
  Eigen::Matrix4d correction = Eigen::Matrix4d::Identity();
  int cells = 0;  // compared
};
GroundAlignment alignGround(const Cloud& a, const Indices& aGround, const Cloud& b, const Indices& bGround,
                            const Eigen::Vector4f& plane, const Eigen::Vector3f& pivot, double cell,
                            double scale);

}  // namespace dor
