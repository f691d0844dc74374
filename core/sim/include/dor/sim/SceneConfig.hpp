#pragma once

#include <cstdint>
#include <vector>

#include "dor/sim/Lidar.hpp"

namespace dor::sim {

struct SceneConfig {
  uint32_t seed = 1;  // same seed, same scene and same bytes

  // Sequence: frames at times 0, gap, 2 * gap, ...
  int frames = 2;    // >= 1
  double gap = 0.1;  // s between frames, (0, 2]; 0.1 is KITTI's 10 Hz

  // Ego motion. Curve: constant yaw rate, heading chosen so the path's chord runs along the
  // street; the yaw rate is reduced if the ego would otherwise drift more than 3 m sideways.
  // Turn: constant yaw rate from heading 0 at t = 0 (turning off at a junction), not reduced.
  enum class Motion { Straight, Curve, Turn };
  Motion motion = Motion::Straight;
  double ego_speed = 9.0;  // m/s at t = 0
  double ego_accel = 0.0;  // m/s^2, along the heading
  double yaw_rate = 0.15;  // rad/s, Curve only, positive turns left

  // IMU stream in the sensor frame
  double imu_rate = 100.0;       // Hz
  double gyro_noise = 0.005;     // rad/s, 1 sigma per axis
  double velocity_noise = 0.02;  // m/s, 1 sigma per axis

  LidarConfig lidar;           // the primary sensor; its mount height places the vehicle
  std::vector<RigSensor> rig;  // further sensors merged into each frame (see SensorProfile.hpp)
};

const char* motionName(SceneConfig::Motion motion);  // "straight", "curve", "turn"

// Throws std::invalid_argument naming the bad field.
void validate(const SceneConfig& config);

}  // namespace dor::sim
