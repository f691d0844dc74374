#include "dor/core/Kitti.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dor/core/Transforms.hpp"

namespace dor {
namespace fs = std::filesystem;

std::vector<Eigen::Matrix4d> readKittiPoses(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<Eigen::Matrix4d> poses;
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(lineNo);
    const auto values = parseNumbers(line, where);
    if (values.size() != 12) throw std::runtime_error(where + ": expected 12 numbers (3x4 pose)");
    poses.push_back(matrixFromRowMajor(values, where));  // finite, a rotation
  }
  return poses;
}

Eigen::Matrix4d readKittiCalibTr(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("Tr:", 0) == 0)
      return matrixFromRowMajor(parseNumbers(line.substr(3), path), path + " (Tr)");
  }
  throw std::runtime_error(path + ": no 'Tr:' line (velodyne to camera calibration)");
}

KittiSequence openKittiSequence(const std::string& dir) {
  KittiSequence seq;
  seq.dir = dir;
  const fs::path velodyne = fs::path(dir) / "velodyne";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(dir + ": no such folder");
  if (!fs::is_directory(velodyne, ec))
    throw std::runtime_error(dir + ": no velodyne/ folder (not a KITTI sequence)");
  for (const auto& entry : fs::directory_iterator(velodyne))
    if (entry.path().extension() == ".bin") seq.scans.push_back(entry.path().string());
  std::sort(seq.scans.begin(), seq.scans.end());
  if (seq.scans.empty()) throw std::runtime_error(velodyne.string() + ": no .bin scans");

  const fs::path poses = fs::path(dir) / "poses.txt";
  const fs::path calib = fs::path(dir) / "calib.txt";
  if (fs::exists(poses)) {
    if (!fs::exists(calib)) throw std::runtime_error(calib.string() + ": missing (needed with poses.txt)");
    seq.tr = readKittiCalibTr(calib.string());
    const Eigen::Matrix4d trInv = seq.tr.inverse();
    for (const auto& p : readKittiPoses(poses.string())) seq.lidarPoses.push_back(trInv * p * seq.tr);
    if (seq.lidarPoses.size() < seq.scans.size())
      throw std::runtime_error(poses.string() + ": " + std::to_string(seq.lidarPoses.size()) + " poses for " +
                               std::to_string(seq.scans.size()) + " scans");
  }
  const fs::path times = fs::path(dir) / "times.txt";
  if (fs::exists(times)) {
    std::ifstream in(times);
    std::stringstream buffer;
    buffer << in.rdbuf();
    seq.times = parseNumbers(buffer.str(), times.string());
  }
  return seq;
}

Eigen::Matrix4d KittiSequence::transform(std::size_t i, std::size_t j) const {
  if (!hasPoses()) throw std::runtime_error(dir + ": no poses.txt");
  if (i >= lidarPoses.size() || j >= lidarPoses.size())
    throw std::out_of_range(dir + ": scan index out of range");
  return lidarPoses[i].inverse() * lidarPoses[j];
}

std::string KittiSequence::scanPath(std::size_t i) const {
  if (i >= scans.size())
    throw std::runtime_error(dir + ": scan " + std::to_string(i) + " does not exist (" +
                             std::to_string(scans.size()) + " scans)");
  return scans[i];
}

std::optional<std::string> KittiSequence::labelPath(std::size_t i) const {
  const fs::path scan(scanPath(i));
  const fs::path label = fs::path(dir) / "labels" / (scan.stem().string() + ".label");
  if (fs::exists(label)) return label.string();
  return std::nullopt;
}

}  // namespace dor
