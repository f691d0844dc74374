#include "dor/sim/EgoMotion.hpp"

#include <algorithm>
#include <cmath>

namespace dor::sim {
namespace {
constexpr double kLaneY = -1.75;       // m, right inner lane centre
constexpr double kMaxExcursion = 3.0;  // m sideways from the chord
}  // namespace

EgoMotion::EgoMotion(const SceneConfig& config, double duration)
    : v0_(config.ego_speed),
      accel_(config.ego_accel),
      yaw_rate_(0.0),
      heading0_(0.0),
      y0_(kLaneY),
      height_(config.lidar.mount_height),
      duration_(duration) {
  if (config.motion == SceneConfig::Motion::Curve && duration_ > 0.0) {
    const double mean_speed = std::max(0.1, v0_ + 0.5 * accel_ * duration_);
    // Sagitta of the arc over the chord: v w T^2 / 8.
    const double w_max = 8.0 * kMaxExcursion / (mean_speed * duration_ * duration_);
    yaw_rate_ = std::clamp(config.yaw_rate, -w_max, w_max);
    heading0_ = -0.5 * yaw_rate_ * duration_;
    y0_ = kLaneY +
          (yaw_rate_ >= 0 ? 0.5 : -0.5) * std::abs(mean_speed * yaw_rate_ * duration_ * duration_ / 8.0);
  } else if (config.motion != SceneConfig::Motion::Straight) {
    yaw_rate_ = config.yaw_rate;
  }
}

double EgoMotion::speedAt(double t) const {
  return v0_ + accel_ * t;
}

Eigen::Isometry3d EgoMotion::poseAt(double t) const {
  // Simpson's rule on 1 ms steps; heading and speed are explicit in t.
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(t) / 1e-3)));
  const double h = t / steps;
  auto vx = [&](double s) { return std::cos(heading0_ + yaw_rate_ * s) * speedAt(s); };
  auto vy = [&](double s) { return std::sin(heading0_ + yaw_rate_ * s) * speedAt(s); };
  double x = 0.0, y = y0_;
  for (int i = 0; i < steps; ++i) {
    const double s = i * h, m = s + 0.5 * h, e = s + h;
    x += h / 6.0 * (vx(s) + 4.0 * vx(m) + vx(e));
    y += h / 6.0 * (vy(s) + 4.0 * vy(m) + vy(e));
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(heading0_ + yaw_rate_ * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, y, height_);
  return pose;
}

}  // namespace dor::sim
