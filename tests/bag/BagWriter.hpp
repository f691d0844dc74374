#pragma once

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <Eigen/Geometry>
#include <cstring>
#include <string>

#include "dor/sim/Sequence.hpp"

namespace dor::bag::test {

// Where the generated LiDAR sits on the robot (base_link -> velodyne).
inline Eigen::Isometry3d lidarMount() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0.8, 0.0, 1.2);
  t.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

constexpr double kStartTime = 1000.0;  // s, ROS time of the first scan

inline sensor_msgs::PointCloud2 pointCloud(const Frame& frame, double stamp, std::uint32_t seq) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = ros::Time(stamp);
  msg.header.seq = seq;
  msg.header.frame_id = "velodyne";
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(frame.size());
  // A Velodyne driver's layout: x y z intensity (float32), ring (uint16), time (float32).
  const auto field = [&](const char* name, std::uint32_t offset, std::uint8_t type) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    msg.fields.push_back(f);
  };
  using F = sensor_msgs::PointField;
  field("x", 0, F::FLOAT32);
  field("y", 4, F::FLOAT32);
  field("z", 8, F::FLOAT32);
  field("intensity", 12, F::FLOAT32);
  field("ring", 16, F::UINT16);
  field("time", 18, F::FLOAT32);
  msg.point_step = 22;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = true;
  msg.data.resize(msg.row_step);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const auto& p = (*frame.cloud)[i];
    std::uint8_t* out = msg.data.data() + i * msg.point_step;
    const float xyzi[4] = {p.x, p.y, p.z, p.intensity};
    std::memcpy(out, xyzi, 16);
    const std::uint16_t ring = static_cast<std::uint16_t>(i % 64);
    std::memcpy(out + 16, &ring, 2);
    const float time = 0.1f * static_cast<float>(i) / static_cast<float>(frame.size());
    std::memcpy(out + 18, &time, 4);
  }
  return msg;
}

inline geometry_msgs::Transform transform(const Eigen::Isometry3d& t) {
  geometry_msgs::Transform out;
  out.translation.x = t.translation().x();
  out.translation.y = t.translation().y();
  out.translation.z = t.translation().z();
  const Eigen::Quaterniond q(t.rotation());
  out.rotation.w = q.w(), out.rotation.x = q.x(), out.rotation.y = q.y(), out.rotation.z = q.z();
  return out;
}

// Writes a generated sequence as a robot would record it: the scans on /points, the robot's
// odometry (odom -> base_link) on /odom and on /tf, the LiDAR's mounting on /tf_static.
inline void writeBag(const sim::GeneratedSequence& sequence, const std::string& file,
                     rosbag::compression::CompressionType compression = rosbag::compression::Uncompressed) {
  rosbag::Bag bag(file, rosbag::bagmode::Write);
  bag.setCompression(compression);
  tf2_msgs::TFMessage mount;
  geometry_msgs::TransformStamped fixed;
  fixed.header.stamp = ros::Time(kStartTime);
  fixed.header.frame_id = "base_link";
  fixed.child_frame_id = "velodyne";
  fixed.transform = transform(lidarMount());
  mount.transforms.push_back(fixed);
  bag.write("/tf_static", ros::Time(kStartTime), mount);
  for (std::size_t i = 0; i < sequence.frames.size(); ++i) {
    const auto& f = sequence.frames[i];
    const double stamp = kStartTime + f.time;
    const Eigen::Isometry3d base = Eigen::Isometry3d(f.pose) * lidarMount().inverse();
    nav_msgs::Odometry odometry;
    odometry.header.stamp = ros::Time(stamp);
    odometry.header.frame_id = "odom";
    odometry.child_frame_id = "base_link";
    const auto t = transform(base);
    odometry.pose.pose.position.x = t.translation.x;
    odometry.pose.pose.position.y = t.translation.y;
    odometry.pose.pose.position.z = t.translation.z;
    odometry.pose.pose.orientation = t.rotation;
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped moving;
    moving.header = odometry.header;
    moving.child_frame_id = "/base_link";  // tf1 style, as old bags have it
    moving.transform = t;
    tf.transforms.push_back(moving);
    // Recorded a little after the stamp, as a driver publishes at the end of a sweep.
    const ros::Time recorded(stamp + 0.02);
    bag.write("/points", recorded, pointCloud(f.frame, stamp, static_cast<std::uint32_t>(i)));
    bag.write("/odom", recorded, odometry);
    bag.write("/tf", recorded, tf);
  }
  bag.close();
}

}  // namespace dor::bag::test
