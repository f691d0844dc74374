// Seed corpora for the fuzz targets, from a generated street scene: dor_fuzz_seeds DIR writes
// DIR/<target>/ for each target of Fuzz.cpp. Clouds are cut to a few dozen points, so that the
// fuzzers spend their time on structure rather than on long runs of numbers.
#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "FuzzInput.hpp"
#include "dor/core/HandDecisions.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/SequenceCleaner.hpp"
#include "dor/sim/KittiWriter.hpp"
#include "dor/sim/Sequence.hpp"
#ifdef DOR_HAVE_BAG
#include "../bag/BagWriter.hpp"
#endif

namespace fs = std::filesystem;

namespace {

void writeText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

std::string contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first `lines` lines of a text file.
std::string head(const fs::path& path, int lines) {
  std::ifstream in(path);
  std::string out, line;
  for (int i = 0; i < lines && std::getline(in, line); ++i) out += line + "\n";
  return out;
}

// Every `stride`-th point of each frame, kPoints of them.
constexpr std::size_t kPoints = 40;
dor::sim::GeneratedSequence cut(dor::sim::GeneratedSequence seq) {
  for (auto& f : seq.frames) {
    const std::size_t stride = f.frame.size() / kPoints;
    auto cloud = std::make_shared<dor::Cloud>();
    std::vector<std::uint32_t> labels;
    for (std::size_t i = 0; i < kPoints; ++i) {
      cloud->push_back((*f.frame.cloud)[i * stride]);
      labels.push_back(f.labels[i * stride]);
    }
    f.frame.cloud = cloud;
    f.labels = labels;
    f.sensor_points = {kPoints};
  }
  return seq;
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
  const auto full = dor::sim::generateSequence(config);
  const auto seq = cut(full);
  const auto& frame = seq.frames[0].frame;
  const dor::Cloud& cloud = *frame.cloud;
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::copyPointCloud(cloud, xyz);

  for (const char* target : {"kitti_bin", "pcd", "ply", "labels", "hand_decisions", "clean_config", "bag"})
    fs::create_directories(dir / target);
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
    const auto& labels = seq.frames[0].labels;
    std::ofstream out(dir / "labels/scene.label", std::ios::binary);
    out.write(reinterpret_cast<const char*>(labels.data()), static_cast<std::streamsize>(labels.size() * 4));
  }

  // Text files as `dor demo` writes them, cut short.
  const fs::path work = dir / "work";
  const fs::path sequence = work / "sequence";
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

  // The sequence folder as one input (FuzzInput.hpp), with and without its optional files.
  std::vector<std::string> parts;
  for (const auto& file : dor::fuzz::kSequenceFiles) parts.push_back(contents(sequence / file));
  writeText(dir / "kitti_sequence/full", dor::fuzz::joinParts(parts));
  writeText(dir / "kitti_sequence/scans_only", dor::fuzz::joinParts({"", "", "", parts[3], parts[4]}));

  // Hand decisions on the first clusters' worth of points, as the GUI saves them.
  std::vector<dor::HandDecision> decisions = {{0, {1, 2, 3, 5, 8}, true}, {1, {13, 21}, false}};
  dor::writeHandDecisionsFile((dir / "hand_decisions/overrides.json").string(), decisions, "a.bin", "b.bin");

  // Rigs as the README's --rig example gives them: two sensors by ring range, and one.
  writeText(dir / "rig/two_by_rings.json",
            R"({"sensors": [{"name": "upper", "origin": [0, 0, 0], "rings": [0, 31]},)"
            R"( {"name": "lower", "origin": [0.1, 0, -0.5], "rings": [32, 63]}]})");
  writeText(dir / "rig/one.json", R"({"sensors": [{"name": "roof", "origin": [0, 0, 1.73]}]})");

  // clean.json as `dor clean` leaves it, from cleaning the first scan of the uncut drive.
  const fs::path drive = work / "drive", out = work / "out";
  dor::sim::writeKittiSequence(full, drive.string());
  dor::CleanOptions clean;
  clean.last = 0;
  clean.input = {{"kitti", drive.string()}};
  dor::cleanSequence(dor::openKittiScans(drive.string()), dor::PipelineParams{}, clean, out.string());
  fs::copy_file(out / "clean.json", dir / "clean_config/clean.json", fs::copy_options::overwrite_existing);

#ifdef DOR_HAVE_BAG
  // A bag as a robot records one: the scans, odometry, /tf and /tf_static; and compressed.
  dor::bag::test::writeBag(seq, (dir / "bag/drive.bag").string());
  dor::bag::test::writeBag(seq, (dir / "bag/bz2.bag").string(), rosbag::compression::BZ2);
  dor::bag::test::writeBag(seq, (dir / "bag/lz4.bag").string(), rosbag::compression::LZ4);
#endif

  // Dictionaries: the formats' keywords, the parameters' keys.
  const auto dictionary = [&](const std::string& target, const std::vector<std::string>& words) {
    std::string text;
    for (const auto& w : words) {
      text += '"';
      for (unsigned char c : w) {
        char escaped[5];
        std::snprintf(escaped, sizeof escaped, "\\x%02X", c);
        text += c == '"' || c == '\\' || c < 32 || c > 126 ? std::string(escaped) : std::string(1, char(c));
      }
      text += "\"\n";
    }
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
  dictionary("kitti_sequence", {dor::fuzz::kSeparator, "Tr:", "P0:", "nan", "inf", "1e308"});
  dictionary("rig", {"sensors", "name", "origin", "rings"});
  dictionary("hand_decisions", {"format", "dor-hand-decisions", "version", "inputs", "decisions", "frame",
                                "decision", "points", "dynamic", "static"});
  dictionary(
      "bag",
      {"#ROSBAG V2.0\n", "op=",          "conn=", "topic=", "chunk_pos=", "index_pos=", "conn_count=",
       "chunk_count=",   "compression=", "size=", "ver=",   "count=",     "time=",      "start_time=",
       "end_time=",      "none",         "bz2",   "lz4",    "md5sum=",    "type=",      "message_definition=",
       "callerid=",      "latching="});
  fs::remove_all(work);
  std::cout << "dor_fuzz_seeds: wrote " << dir.string() << "\n";
  return 0;
}
