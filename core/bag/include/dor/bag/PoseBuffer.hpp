#pragma once

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dor::bag {

// A tree of coordinate frames as ROS tf describes it: each frame has one parent, and the
// transform from it to its parent is fixed (/tf_static) or sampled over time (/tf, odometry).
class PoseBuffer {
 public:
  // `childToParent` maps points of `child` into `parent`. Throws std::runtime_error when the
  // child already has another parent.
  void addStatic(const std::string& parent, const std::string& child, const Eigen::Isometry3d& childToParent);
  void addSample(const std::string& parent, const std::string& child, double time,
                 const Eigen::Isometry3d& childToParent);

  bool has(const std::string& frame) const { return edges_.count(frame) > 0; }
  // The pose of `frame` in the root of its tree at `time` (s), sampled edges interpolated
  // (linear translation, slerp rotation); none when the frame is unknown or `time` lies outside
  // a sampled edge's samples.
  std::optional<Eigen::Isometry3d> poseOf(const std::string& frame, double time) const;

 private:
  struct Sample {
    double time;
    Eigen::Vector3d translation;
    Eigen::Quaterniond rotation;
  };
  struct Edge {
    std::string parent;
    std::optional<Eigen::Isometry3d> fixed;
    std::vector<Sample> samples;  // by time
  };
  Edge& edge(const std::string& parent, const std::string& child);
  static std::optional<Eigen::Isometry3d> interpolate(const std::vector<Sample>& samples, double time);

  std::map<std::string, Edge> edges_;  // by child frame
};

}  // namespace dor::bag
