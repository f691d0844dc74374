#pragma once

#include <cstdint>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace dor {

using Point = pcl::PointXYZI;
using Cloud = pcl::PointCloud<Point>;
using Indices = std::vector<int>;  // point indices into a cloud

// One LiDAR frame as read from disk. Points keep the file's order (labels are indexed by it),
// non-finite points included; the pipeline skips those itself.
struct Frame {
  Cloud::Ptr cloud = std::make_shared<Cloud>();
  bool has_intensity = false;
  // Where the sensor sat, in the frame's own coordinates (m). Needed for visibility reasoning.
  // For a rig, the frame's reference point (reported ranges, the GUI's view).
  Eigen::Vector3f sensor_origin = Eigen::Vector3f::Zero();
  // A frame merged from several sensors (a rig, see SensorRig.hpp): each sensor's origin in the
  // frame's own coordinates (m) and, per point, the index of the sensor that measured it. Every
  // visibility judgement is then made along the ray from the point's own sensor. Empty: one
  // sensor, at sensor_origin.
  std::vector<Eigen::Vector3f> sensor_origins;
  std::vector<std::uint8_t> point_sensor;
  // Per point, the file's `ring` (laser) or `sensor` field when it has one; a rig file maps
  // them to sensors. Empty without such a field.
  std::vector<std::uint16_t> ring, sensor_field;
  // Sensor pose in a common world frame when the file carries one (PCD VIEWPOINT).
  std::optional<Eigen::Matrix4d> viewpoint;
  std::optional<double> timestamp;  // s
  std::string source;               // file path or description, used in messages

  std::size_t size() const { return cloud->size(); }
};

}  // namespace dor
