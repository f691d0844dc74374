#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace dor {

// A KITTI odometry sequence folder: velodyne/NNNNNN.bin, poses.txt, calib.txt, times.txt,
// optionally labels/NNNNNN.label and imu.csv.
struct KittiSequence {
  std::string dir;
  std::vector<std::string> scans;                    // velodyne files, sorted
  std::vector<Eigen::Matrix4d> lidarPoses;           // T_i = inv(Tr) * P_i * Tr, empty without poses.txt
  std::vector<double> times;                         // s, empty without times.txt
  Eigen::Matrix4d tr = Eigen::Matrix4d::Identity();  // velodyne -> cam0

  std::size_t size() const { return scans.size(); }
  // Maps points of scan j into the frame of scan i: inv(T_i) * T_j.
  Eigen::Matrix4d transform(std::size_t i, std::size_t j) const;
  bool hasPoses() const { return !lidarPoses.empty(); }
  std::string scanPath(std::size_t i) const;
  std::optional<std::string> labelPath(std::size_t i) const;  // when the file exists
};

// Throws std::runtime_error naming the file on any problem.
KittiSequence openKittiSequence(const std::string& dir);
std::vector<Eigen::Matrix4d> readKittiPoses(const std::string& path);
Eigen::Matrix4d readKittiCalibTr(const std::string& path);

}  // namespace dor
