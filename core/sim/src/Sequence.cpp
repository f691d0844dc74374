#include "dor/sim/Sequence.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "dor/sim/EgoMotion.hpp"
#include "dor/sim/Random.hpp"
#include "dor/sim/RayCaster.hpp"
#include "dor/sim/StreetScene.hpp"

namespace dor::sim {
namespace {

constexpr double kStreetMargin = 140.0;  // m of street beyond the ego path, > max range

ObjectInfo describe(const SceneObject& object) {
  ObjectInfo info;
  info.name = object.name;
  info.instance = object.instance;
  info.semantic = object.semantic;
  info.moving = object.moving;
  info.pose = object.pose.matrix();
  info.velocity = object.velocity;
  const Aabb box = object.localBounds();
  info.box_min = box.lo;
  info.box_max = box.hi;
  return info;
}

double frameTime(const SceneConfig& config, int i) {
  return i * config.gap;
}

}  // namespace

void validate(const SceneConfig& config) {
  validate(config.lidar);
  if (config.frames < 1 || config.frames > 100000)
    throw std::invalid_argument("frames must be in [1, 100000]");
  if (!(config.gap > 0.0 && config.gap <= 2.0)) throw std::invalid_argument("gap must be in (0, 2] s");
  if (!(config.ego_speed >= 0.0 && config.ego_speed <= 40.0))
    throw std::invalid_argument("ego_speed must be in [0, 40] m/s");
  if (!(std::abs(config.yaw_rate) <= 1.0)) throw std::invalid_argument("yaw_rate must be in [-1, 1] rad/s");
  if (!(config.imu_rate > 0.0 && config.imu_rate <= 10000.0))
    throw std::invalid_argument("imu_rate must be in (0, 10000] Hz");
  if (config.gyro_noise < 0.0 || config.velocity_noise < 0.0)
    throw std::invalid_argument("IMU noise must be >= 0");
  const double duration = (config.frames - 1) * config.gap;
  if (config.ego_speed + config.ego_accel * duration < 0.0)
    throw std::invalid_argument("ego_accel would reverse the ego before the last frame");
}

Eigen::Matrix4d ObjectInfo::poseAt(double t) const {
  Eigen::Matrix4d p = pose;
  p.block<3, 1>(0, 3) += velocity * t;
  return p;
}

bool ObjectInfo::contains(const Eigen::Vector3d& point, double t, double margin) const {
  const Eigen::Matrix4d p = poseAt(t);
  const Eigen::Vector3d local = p.block<3, 3>(0, 0).transpose() * (point - p.block<3, 1>(0, 3));
  return (local.array() >= box_min.array() - margin).all() &&
         (local.array() <= box_max.array() + margin).all();
}

Eigen::Matrix4d GeneratedSequence::transformBToA(int a, int b) const {
  const int n = static_cast<int>(frames.size());
  if (a < 0 || b < 0 || a >= n || b >= n)
    throw std::out_of_range("frame index out of range (" + std::to_string(n) + " frames)");
  return frames[a].pose.inverse() * frames[b].pose;
}

std::size_t GeneratedSequence::movingObjectCount() const {
  std::size_t n = 0;
  for (const auto& o : objects) n += o.moving ? 1 : 0;
  return n;
}

RayCaster casterForFrame(const GeneratedSequence& sequence, int i) {
  const auto& f = sequence.frames.at(static_cast<std::size_t>(i));
  return RayCaster(sequence.scene->partsAt(f.time), f.pose.block<3, 1>(0, 3));
}

GeneratedSequence generateSequence(const SceneConfig& config) {
  validate(config);
  const EgoMotion ego(config);
  const Eigen::Isometry3d sequence_from_street = ego.poseAt(0.0).inverse();
  const double travel =
      config.ego_speed * ego.duration() + 0.5 * config.ego_accel * ego.duration() * ego.duration();

  auto scene = std::make_shared<Scene>(buildStreetScene(config, -kStreetMargin, travel + kStreetMargin));
  scene->transform(sequence_from_street);

  GeneratedSequence out;
  out.config = config;
  out.scene = scene;
  for (const auto& object : scene->objects)
    if (object.instance != 0) out.objects.push_back(describe(object));

  for (int i = 0; i < config.frames; ++i) {
    GeneratedFrame g;
    g.time = frameTime(config, i);
    const Eigen::Isometry3d pose = sequence_from_street * ego.poseAt(g.time);
    g.pose = pose.matrix();
    const RayCaster caster(scene->partsAt(g.time), pose.translation());
    LidarScan s = scan(caster, pose, config.lidar, hashKeys(config.seed, 0x11DA2, i));
    g.frame.cloud = s.cloud;
    g.frame.has_intensity = true;
    g.frame.sensor_origin = Eigen::Vector3f::Zero();
    g.frame.timestamp = g.time;
    g.frame.source = "demo seed " + std::to_string(config.seed) + " frame " + std::to_string(i);
    g.labels = std::move(s.labels);
    out.frames.push_back(std::move(g));
  }

  const int samples = static_cast<int>(std::lround(ego.duration() * config.imu_rate));
  for (int k = 0; k <= samples; ++k) {
    Rng rng(hashKeys(config.seed, 0x1A7, k));
    ImuSample s;
    s.time = k / config.imu_rate;
    s.angular_velocity = Eigen::Vector3d(0.0, 0.0, ego.yawRate());
    s.linear_velocity = Eigen::Vector3d(ego.speedAt(s.time), 0.0, 0.0);
    for (int a = 0; a < 3; ++a) s.angular_velocity[a] += config.gyro_noise * rng.normal();
    for (int a = 0; a < 3; ++a) s.linear_velocity[a] += config.velocity_noise * rng.normal();
    out.imu.push_back(s);
  }
  return out;
}

}  // namespace dor::sim
