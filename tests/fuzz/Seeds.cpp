// Seed corpora for the fuzz targets, from a generated street scene: dor_fuzz_seeds DIR writes
// DIR/<target>/ for each target of Fuzz.cpp. Clouds are cut to a few dozen points, so that the
// fuzzers spend their time on structure rather than on long runs of numbers.
#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dor/core/Params.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/sim/KittiWriter.hpp"
#include "dor/sim/Sequence.hpp"

namespace fs = std::filesystem;

namespace {

void writeText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// The first `lines` lines of a text file.
std::string head(const fs::path& path, int lines) {
  std::ifstream in(path);
  std::string out, line;
  for (int i = 0; i < lines && std::getline(in, line); ++i) out += line + "\n";
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: dor_fuzz_seeds DIR\n";
    return 2;
  }
  const fs::path dir = argv[1];
  dor::sim::SceneConfig config;
  config.lidar.points_scale = 0.05;
  const auto seq = dor::sim::generateSequence(config);
  const auto& frame = seq.frames[0];
  constexpr std::size_t kPoints = 40;
  const std::size_t stride = frame.frame.size() / kPoints;
  dor::Cloud cloud;
  std::vector<std::uint32_t> labels;
  for (std::size_t i = 0; i < kPoints; ++i) {
    cloud.push_back((*frame.frame.cloud)[i * stride]);
    labels.push_back(frame.labels[i * stride]);
  }
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::copyPointCloud(cloud, xyz);

  for (const char* target : {"kitti_bin", "pcd", "ply", "labels"}) fs::create_directories(dir / target);
  dor::writeKittiBin((dir / "kitti_bin/scene.bin").string(), cloud);
  pcl::PCDWriter pcd;
  pcd.writeASCII((dir / "pcd/ascii.pcd").string(), cloud);
  pcd.writeBinary((dir / "pcd/binary.pcd").string(), cloud);
  pcd.writeBinaryCompressed((dir / "pcd/binary_compressed.pcd").string(), cloud);
  pcd.writeBinaryCompressed((dir / "pcd/xyz_compressed.pcd").string(), xyz);
  dor::Cloud posed = cloud;  // a sensor pose in the VIEWPOINT
  posed.sensor_origin_ = Eigen::Vector4f(1, 2, 0.5f, 0);
  posed.sensor_orientation_ = Eigen::Quaternionf(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitZ()));
  pcd.writeASCII((dir / "pcd/viewpoint.pcd").string(), posed);
  pcl::PLYWriter ply;
  ply.write((dir / "ply/ascii.ply").string(), cloud, false);
  ply.write((dir / "ply/binary.ply").string(), cloud, true);
  ply.write((dir / "ply/xyz.ply").string(), xyz, true);
  {
    std::ofstream out(dir / "labels/scene.label", std::ios::binary);
    out.write(reinterpret_cast<const char*>(labels.data()), static_cast<std::streamsize>(labels.size() * 4));
  }

  // Text files as `dor demo` writes them, cut short.
  const fs::path sequence = dir / "sequence";
  dor::sim::writeKittiSequence(seq, sequence.string());
  writeText(dir / "poses/poses.txt", head(sequence / "poses.txt", 2));
  writeText(dir / "calib/calib.txt", head(sequence / "calib.txt", 5));
  writeText(dir / "imu/imu.csv", head(sequence / "imu.csv", 12));
  std::istringstream pose(head(sequence / "poses.txt", 1));
  std::string numbers((std::istreambuf_iterator<char>(pose)), {});
  writeText(dir / "transform/3x4.txt", numbers);
  writeText(dir / "transform/4x4.txt",
            "0.9998, -0.0175, 0, 0.9\n0.0175, 0.9998, 0, 0.01\n0, 0, 1, 0\n0, 0, 0, 1\n");
  writeText(dir / "params/defaults.json", dor::toJson(dor::PipelineParams{}).dump(2));

  // Dictionaries: the formats' keywords, the parameters' keys.
  const auto dictionary = [&](const std::string& target, const std::vector<std::string>& words) {
    std::string text;
    for (const auto& w : words) text += "\"" + w + "\"\n";
    writeText(dir / (target + ".dict"), text);
  };
  dictionary("pcd", {"VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS",
                     "DATA", "ascii", "binary", "binary_compressed", "intensity", "rgb", "nan"});
  dictionary("ply", {"ply", "format", "ascii", "binary_little_endian", "binary_big_endian", "element",
                     "vertex", "face", "property", "list", "float", "double", "uchar", "int", "end_header",
                     "intensity", "comment"});
  std::vector<std::string> keys;
  for (const auto& info : dor::paramInfos())
    for (std::size_t from = 0, dot; from <= info.key.size(); from = dot + 1) {
      dot = std::min(info.key.find('.', from), info.key.size());
      keys.push_back(info.key.substr(from, dot - from));
    }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  dictionary("params", keys);
  fs::remove_all(sequence);
  std::cout << "dor_fuzz_seeds: wrote " << dir.string() << "\n";
  return 0;
}
