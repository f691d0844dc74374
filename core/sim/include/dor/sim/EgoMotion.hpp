#pragma once

#include <Eigen/Geometry>

#include "dor/sim/SceneConfig.hpp"

namespace dor::sim {

// The ego sensor's planar trajectory in the street frame (x along the street, z up, road at
// z = 0): speed v0 + a t, heading psi0 + w t, starting near the centre of the right inner lane.
class EgoMotion {
 public:
  // `duration`: s, time of the last frame (a curve's chord spans it).
  EgoMotion(const SceneConfig& config, double duration);

  Eigen::Isometry3d poseAt(double t) const;      // sensor -> street frame
  double speedAt(double t) const;                // m/s, along the sensor's x axis
  double yawRate() const { return yaw_rate_; }   // rad/s, about the sensor's z axis
  double duration() const { return duration_; }  // s, last frame time

 private:
  double v0_, accel_, yaw_rate_, heading0_, y0_, height_, duration_;
};

}  // namespace dor::sim
