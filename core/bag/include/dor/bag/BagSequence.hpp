#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dor/core/ScanSequence.hpp"

namespace dor::bag {

struct TopicInfo {
  std::string name;  // "/velodyne_points"
  std::string type;  // "sensor_msgs/PointCloud2"
  std::size_t messages = 0;
};

// Every topic of a ROS 1 bag, sorted by name. Throws std::runtime_error "<file>: <problem>".
std::vector<TopicInfo> listTopics(const std::string& file);

// The scans of a sensor_msgs/PointCloud2 topic, addressed by their index in the bag (named
// 000000, 000001, ...), read as x, y, z and intensity (any numeric type; other fields are
// ignored). `poseTopic`, when given, is a nav_msgs/Odometry or a tf2_msgs/TFMessage topic (such
// as /tf); with the bag's /tf_static it gives each scan's pose at its header stamp (interpolated):
// the pose of the cloud's frame in the root of the transform tree, or, when that frame is not in
// the tree, the pose of the odometry's child frame. Scans outside the poses' time span have no
// pose. Throws std::runtime_error naming the bag and the problem.
std::shared_ptr<const ScanSequence> openBagSequence(const std::string& file, const std::string& topic,
                                                    const std::string& poseTopic = "");

}  // namespace dor::bag
