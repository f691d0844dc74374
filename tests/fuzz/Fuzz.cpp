// The libFuzzer targets, one per reader or parser; each fuzz_NAME binary runs target NAME (the
// name it is called by), so that this file is compiled once for all of them. The input goes
// through a file, as users' files do. A reader may refuse it only with std::runtime_error (or
// std::invalid_argument) naming the file first, as "<path>: <problem>"; any other exception, a
// message without the path, a crash, a leak, a hang or a non-finite transform read without
// complaint is a bug.
#include <pcl/console/print.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include "FuzzInput.hpp"
#include "dor/core/EgoMotion.hpp"
#include "dor/core/HandDecisions.hpp"
#include "dor/core/Inputs.hpp"
#include "dor/core/Kitti.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/SensorRig.hpp"
#include "dor/core/SequenceCleaner.hpp"
#include "dor/core/Transforms.hpp"
#ifdef DOR_HAVE_BAG
#include "dor/bag/BagSequence.hpp"
#endif

namespace fs = std::filesystem;

namespace {

std::string targetName;

[[noreturn]] void bug(const std::string& what) {
  std::fprintf(stderr, "dor fuzz %s: %s\n", targetName.c_str(), what.c_str());
  std::abort();
}

void requireFinite(const Eigen::Matrix4d& m, const std::string& what) {
  if (!m.allFinite()) bug(what + " is not finite and was not refused");
}

void readFrameOf(const std::string& path, const std::function<dor::Frame(const std::string&)>& read) {
  const dor::Frame frame = read(path);
  if (frame.viewpoint) requireFinite(*frame.viewpoint, "the VIEWPOINT");
}

// A sequence as the CLI reads a pair of it: scans 0 and 1 with their poses, times and labels.
void readSequence(const std::string& dir) {
  dor::InputSpec spec;
  spec.kitti = dir;
  spec.align = dor::InputSpec::Align::Off;  // registration is no reader
  const dor::FramePair pair = dor::loadFramePair(spec);
  requireFinite(pair.b_to_a, "the transform from the poses");
  dor::openKittiScans(dir)->groundTruth(0);
}

#ifdef DOR_HAVE_BAG
// Every point cloud topic of the bag, with each pose topic and without; the first scans of each.
void readBag(const std::string& path) {
  const auto topics = dor::bag::listTopics(path);
  std::vector<std::string> poseTopics = {""};
  for (const auto& t : topics)
    if (t.type == "nav_msgs/Odometry" || t.type == "tf2_msgs/TFMessage") poseTopics.push_back(t.name);
  for (const auto& t : topics) {
    if (t.type != "sensor_msgs/PointCloud2") continue;
    for (const auto& poseTopic : poseTopics) {
      const auto scans = dor::bag::openBagSequence(path, t.name, poseTopic);
      for (std::size_t i = 0; i < std::min<std::size_t>(scans->size(), 3); ++i) {
        scans->readScan(i);
        scans->time(i);
        if (const auto pose = scans->pose(i)) requireFinite(*pose, "a pose from " + poseTopic);
      }
    }
  }
}
#endif

struct Target {
  std::string file;  // the name the input is written under; a path with a '/' makes a folder
  std::function<void(const std::string&)> read;
};

const std::map<std::string, Target>& targets() {
  static const std::map<std::string, Target> all = {
      {"kitti_bin",
       {"scan.bin",
        [](const std::string& p) { readFrameOf(p, [](auto& f) { return dor::readKittiBin(f); }); }}},
      {"pcd",
       {"cloud.pcd", [](const std::string& p) { readFrameOf(p, [](auto& f) { return dor::readPcd(f); }); }}},
      {"ply",
       {"cloud.ply", [](const std::string& p) { readFrameOf(p, [](auto& f) { return dor::readPly(f); }); }}},
      {"labels",
       {"scan.label",
        [](const std::string& p) {
          dor::readSemanticKittiLabels(p);
          dor::readLabels(p);
        }}},
      {"poses",
       {"poses.txt",
        [](const std::string& p) {
          for (const auto& pose : dor::readKittiPoses(p)) requireFinite(pose, "a pose");
        }}},
      {"calib", {"calib.txt", [](const std::string& p) { requireFinite(dor::readKittiCalibTr(p), "Tr"); }}},
      {"transform",
       {"pose.txt", [](const std::string& p) { requireFinite(dor::readMatrixFile(p), "the matrix"); }}},
      {"params", {"params.json", [](const std::string& p) { dor::loadParamsFile(p); }}},
      {"imu",
       {"imu.csv",
        [](const std::string& p) {
          const auto samples = dor::readImuCsv(p);
          try {  // as loadFramePair does
            requireFinite(dor::integrateImu(samples, samples.front().t, samples.back().t),
                          "the IMU's motion");
          } catch (const std::invalid_argument& e) {
            throw std::runtime_error(p + ": " + e.what());
          }
        }}},
      {"hand_decisions", {"overrides.json", [](const std::string& p) { dor::loadHandDecisionsFile(p); }}},
      {"rig", {"rig.json", [](const std::string& p) { dor::readSensorRig(p); }}},
      // dor clean --merge and a resumed run read what the first run stored.
      {"clean_config",
       {"out/clean.json",
        [](const std::string& p) {
          const std::string out = fs::path(p).parent_path().string();
          dor::readCleanOptions(out);
          dor::readCleanParams(out);
        }}},
      {"kitti_sequence", {"seq/", readSequence}},
#ifdef DOR_HAVE_BAG
      {"bag", {"drive.bag", readBag}},
#endif
  };
  return all;
}

const Target* target = nullptr;
fs::path workDir;  // this process's own, in memory-backed storage when there is some

// Writes the input where the target reads it; returns the path it reads.
std::string writeInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const fs::path path = workDir / target->file;
  std::vector<std::pair<fs::path, std::string>> files;
  if (target->file.back() == '/') {
    fs::remove_all(path);
    const auto parts = dor::fuzz::splitParts(bytes);
    for (std::size_t i = 0; i < parts.size(); ++i)
      files.emplace_back(path / dor::fuzz::kSequenceFiles[i], parts[i]);
  } else {
    files.emplace_back(path, bytes);
  }
  for (const auto& [file, content] : files) {
    fs::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << content;
    if (!out) bug("cannot write " + file.string());
  }
  std::string read = path.string();
  if (read.back() == '/') read.pop_back();
  return read;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  const std::string binary = fs::path((*argv)[0]).filename().string();
  targetName = binary.rfind("fuzz_", 0) == 0 ? binary.substr(5) : binary;
  const auto found = targets().find(targetName);
  if (found == targets().end()) {
    std::string names;
    for (const auto& [name, t] : targets()) names += " fuzz_" + name;
    std::fprintf(stderr, "dor fuzz: %s is no target; run one of:%s\n", binary.c_str(), names.c_str());
    std::exit(2);
  }
  target = &found->second;
  const fs::path shm = "/dev/shm";
  workDir = (fs::is_directory(shm) ? shm : fs::temp_directory_path()) /
            ("dor_fuzz_" + targetName + "_" + std::to_string(getpid()));
  fs::create_directories(workDir);
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(workDir, ec);
  });
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  (void)argc;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = writeInput(data, size);
  const auto named = [&](const std::exception& e) {
    // A file inside the input's folder is named as well as the folder itself.
    if (std::string(e.what()).rfind(path, 0) != 0) bug(std::string("message without the file: ") + e.what());
  };
  try {
    target->read(path);
  } catch (const std::runtime_error& e) {
    named(e);
  } catch (const std::invalid_argument& e) {
    named(e);
  } catch (const std::exception& e) {
    bug(std::string("unexpected exception: ") + e.what());
  }
  return 0;
}
