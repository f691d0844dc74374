#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/sim/RayCaster.hpp"
#include "dor/sim/Scene.hpp"
#include "dor/sim/SceneConfig.hpp"

namespace dor::sim {

// All poses, boxes and velocities below are in the sequence frame: the LiDAR frame of scan 0
// (x forward, y left, z up, road at z = -mount_height).

struct ImuSample {
  double time = 0.0;                                           // s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s, sensor frame
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   // m/s, sensor frame
};

// Ground truth for one object: an oriented box moving at constant acceleration.
struct ObjectInfo {
  std::string name;
  uint16_t instance = 0;  // upper 16 bits of its points' labels
  uint16_t semantic = 0;  // SemanticKITTI class (moving classes for moving objects)
  bool moving = false;
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();      // box frame at t = 0
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s, at t = 0
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();       // m, box frame
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();       // m, box frame

  Eigen::Matrix4d poseAt(double t) const;      // t in s
  Eigen::Vector3d velocityAt(double t) const;  // m/s
  // Point in the sequence frame inside the box at time t, grown by margin (m).
  bool contains(const Eigen::Vector3d& point, double t, double margin = 0.0) const;
};

struct GeneratedFrame {
  // Points in the (primary) sensor frame, source "demo seed N frame I"; a rig's sensors one
  // after another, each point's sensor and each sensor's origin given (Frame::point_sensor,
  // sensor_origins), sensor_origin between them (rigOrigin).
  dor::Frame frame;
  std::vector<uint32_t> labels;                        // SemanticKITTI packed, one per point
  std::vector<std::size_t> sensor_points;              // points of each sensor, primary first
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();  // LiDAR pose in the sequence frame
  double time = 0.0;                                   // s
};

struct GeneratedSequence {
  SceneConfig config;
  std::vector<GeneratedFrame> frames;
  std::vector<ImuSample> imu;          // imu_rate samples from time 0 to the last frame, inclusive
  std::vector<ObjectInfo> objects;     // every object with an instance id
  std::shared_ptr<const Scene> scene;  // the geometry (sequence frame), for re-casting

  // Maps points of frame b into frame a: inv(pose_a) * pose_b. Throws std::out_of_range.
  Eigen::Matrix4d transformBToA(int a, int b) const;
  std::size_t movingObjectCount() const;
};

// The demo street (StreetScene.hpp), config.frames frames config.gap apart. Throws
// std::invalid_argument on a bad config.
GeneratedSequence generateSequence(const SceneConfig& config);
// Any scene given in the street frame (StreetScene.hpp), seen by config's sensors at `times`
// (s, ascending from >= 0; config.frames and gap are not used). `source` names the frames
// ("<source> frame I"). Throws std::invalid_argument on a bad config or times.
GeneratedSequence generateSequence(const SceneConfig& config, Scene street, const std::vector<double>& times,
                                   const std::string& source);

// Ray caster for the scene as frame i's sensor sees it (origin at that sensor).
RayCaster casterForFrame(const GeneratedSequence& sequence, int i);

}  // namespace dor::sim
