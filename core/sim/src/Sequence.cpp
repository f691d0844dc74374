#include "dor/sim/Sequence.hpp"

#include <algorithm>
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
  info.acceleration = object.acceleration;
  const Aabb box = object.localBounds();
  info.box_min = box.lo;
  info.box_max = box.hi;
  return info;
}

// Checks everything but the frame count and gap; `duration`: s, the last frame's time.
void validateSensorsAndEgo(const SceneConfig& config, double duration) {
  validate(config.lidar);
  for (const auto& sensor : config.rig) validate(sensor.lidar);
  if (!(config.ego_speed >= 0.0 && config.ego_speed <= 40.0))
    throw std::invalid_argument("ego_speed must be in [0, 40] m/s");
  if (!(std::abs(config.yaw_rate) <= 1.0)) throw std::invalid_argument("yaw_rate must be in [-1, 1] rad/s");
  if (!(config.imu_rate > 0.0 && config.imu_rate <= 10000.0))
    throw std::invalid_argument("imu_rate must be in (0, 10000] Hz");
  if (config.gyro_noise < 0.0 || config.velocity_noise < 0.0)
    throw std::invalid_argument("IMU noise must be >= 0");
  if (config.ego_speed + config.ego_accel * duration < 0.0)
    throw std::invalid_argument("ego_accel would reverse the ego before the last frame");
}

// One frame: every sensor of the rig cast from its own origin, merged into the primary's frame.
GeneratedFrame castFrame(const SceneConfig& config, const Scene& scene, const Eigen::Isometry3d& pose,
                         double time, int index, const std::string& source) {
  GeneratedFrame g;
  g.time = time;
  g.pose = pose.matrix();
  const auto parts = scene.partsAt(time);
  LidarScan merged =
      scan(RayCaster(parts, pose.translation()), pose, config.lidar, hashKeys(config.seed, 0x11DA2, index));
  g.sensor_points.push_back(merged.cloud->size());
  for (std::size_t k = 0; k < config.rig.size(); ++k) {
    const auto& sensor = config.rig[k];
    const Eigen::Isometry3d sensor_pose = pose * sensor.pose;
    const LidarScan s = scan(RayCaster(parts, sensor_pose.translation()), sensor_pose, sensor.lidar,
                             hashKeys(config.seed, 0x11DA2, index, k + 1));
    const Eigen::Isometry3f to_primary = sensor.pose.cast<float>();
    for (const auto& p : *s.cloud) {
      Point q = p;
      q.getVector3fMap() = to_primary * p.getVector3fMap();
      merged.cloud->push_back(q);
    }
    merged.labels.insert(merged.labels.end(), s.labels.begin(), s.labels.end());
    g.sensor_points.push_back(s.cloud->size());
  }
  g.frame.cloud = merged.cloud;
  g.frame.has_intensity = true;
  g.frame.sensor_origin = rigOrigin(config.rig).cast<float>();
  if (!config.rig.empty()) {
    // Each point judged from its own sensor.
    g.frame.sensor_origins.push_back(Eigen::Vector3f::Zero());
    for (const auto& sensor : config.rig)
      g.frame.sensor_origins.push_back(sensor.pose.translation().cast<float>());
    for (std::size_t k = 0; k < g.sensor_points.size(); ++k)
      g.frame.point_sensor.insert(g.frame.point_sensor.end(), g.sensor_points[k],
                                  static_cast<std::uint8_t>(k));
  }
  g.frame.timestamp = time;
  g.frame.source = source + " frame " + std::to_string(index);
  g.labels = std::move(merged.labels);
  return g;
}

}  // namespace

void validate(const SceneConfig& config) {
  if (config.frames < 1 || config.frames > 100000)
    throw std::invalid_argument("frames must be in [1, 100000]");
  if (!(config.gap > 0.0 && config.gap <= 2.0)) throw std::invalid_argument("gap must be in (0, 2] s");
  validateSensorsAndEgo(config, (config.frames - 1) * config.gap);
}

const char* motionName(SceneConfig::Motion motion) {
  switch (motion) {
    case SceneConfig::Motion::Curve:
      return "curve";
    case SceneConfig::Motion::Turn:
      return "turn";
    default:
      return "straight";
  }
}

Eigen::Matrix4d ObjectInfo::poseAt(double t) const {
  Eigen::Matrix4d p = pose;
  p.block<3, 1>(0, 3) += velocity * t + 0.5 * t * t * acceleration;
  return p;
}

Eigen::Vector3d ObjectInfo::velocityAt(double t) const {
  return velocity + t * acceleration;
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
  std::vector<double> times;
  for (int i = 0; i < config.frames; ++i) times.push_back(i * config.gap);
  const double duration = times.back();
  const EgoMotion ego(config, duration);
  const double travel = config.ego_speed * duration + 0.5 * config.ego_accel * duration * duration;
  GeneratedSequence out =
      generateSequence(config, buildStreetScene(config, -kStreetMargin, travel + kStreetMargin), times,
                       "demo seed " + std::to_string(config.seed));
  out.config.frames = config.frames;
  out.config.gap = config.gap;
  return out;
}

GeneratedSequence generateSequence(const SceneConfig& config, Scene street, const std::vector<double>& times,
                                   const std::string& source) {
  const auto not_ascending = [](double a, double b) { return !(b > a); };
  if (times.empty() || !(times.front() >= 0.0) || !(times.back() <= 1000.0) ||
      std::adjacent_find(times.begin(), times.end(), not_ascending) != times.end())
    throw std::invalid_argument("frame times must ascend strictly from >= 0 to <= 1000 s");
  validateSensorsAndEgo(config, times.back());
  const EgoMotion ego(config, times.back());
  const Eigen::Isometry3d sequence_from_street = ego.poseAt(0.0).inverse();
  auto scene = std::make_shared<Scene>(std::move(street));
  scene->transform(sequence_from_street);

  GeneratedSequence out;
  out.config = config;
  out.config.frames = static_cast<int>(times.size());
  out.scene = scene;
  for (const auto& object : scene->objects)
    if (object.instance != 0) out.objects.push_back(describe(object));
  for (std::size_t i = 0; i < times.size(); ++i)
    out.frames.push_back(castFrame(config, *scene, sequence_from_street * ego.poseAt(times[i]), times[i],
                                   static_cast<int>(i), source));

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
