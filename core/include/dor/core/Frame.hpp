#pragma once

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
  Eigen::Vector3f sensor_origin = Eigen::Vector3f::Zero();
  // Sensor pose in a common world frame when the file carries one (PCD VIEWPOINT).
  std::optional<Eigen::Matrix4d> viewpoint;
  std::optional<double> timestamp;  // s
  std::string source;               // file path or description, used in messages

  std::size_t size() const { return cloud->size(); }
};

}  // namespace dor
