// One libFuzzer target per reader or parser, chosen by DOR_FUZZ_TARGET. The input goes through
// a file, as users' files do. A reader may refuse it only with std::runtime_error (or
// std::invalid_argument) naming the file first, as "<path>: <problem>"; any other exception, a
// message without the path, a crash, a leak or a hang is a bug.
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

#include "dor/core/EgoMotion.hpp"
#include "dor/core/Kitti.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Transforms.hpp"

namespace {

struct Target {
  std::string extension;
  std::function<void(const std::string&)> read;
};

const std::map<std::string, Target>& targets() {
  static const std::map<std::string, Target> all = {
      {"kitti_bin", {".bin", [](const std::string& p) { dor::readKittiBin(p); }}},
      {"pcd", {".pcd", [](const std::string& p) { dor::readPcd(p); }}},
      {"ply", {".ply", [](const std::string& p) { dor::readPly(p); }}},
      {"labels",
       {".label",
        [](const std::string& p) {
          dor::readSemanticKittiLabels(p);
          dor::readLabels(p);
        }}},
      {"poses", {".txt", [](const std::string& p) { dor::readKittiPoses(p); }}},
      {"calib", {".txt", [](const std::string& p) { dor::readKittiCalibTr(p); }}},
      {"transform", {".txt", [](const std::string& p) { dor::readMatrixFile(p); }}},
      {"params", {".json", [](const std::string& p) { dor::loadParamsFile(p); }}},
      {"imu",
       {".csv",
        [](const std::string& p) {
          const auto samples = dor::readImuCsv(p);
          try {  // as loadFramePair does
            dor::integrateImu(samples, samples.front().t, samples.back().t);
          } catch (const std::invalid_argument& e) {
            throw std::runtime_error(p + ": " + e.what());
          }
        }}},
  };
  return all;
}

const Target& target() {
  static const Target& t = targets().at(DOR_FUZZ_TARGET);
  return t;
}

// A file of this process in memory-backed storage when there is some.
const std::string& inputPath() {
  static const std::string path = [] {
    const std::filesystem::path dir =
        std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    return (dir / ("dor_fuzz_" + std::to_string(getpid()) + "_" DOR_FUZZ_TARGET + target().extension))
        .string();
  }();
  return path;
}

[[noreturn]] void bug(const std::string& what) {
  std::fprintf(stderr, "dor fuzz %s: %s\n", DOR_FUZZ_TARGET, what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  std::atexit([] { std::remove(inputPath().c_str()); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = inputPath();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) bug("cannot write " + path);
  }
  try {
    target().read(path);
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind(path, 0) != 0) bug(std::string("message without the file: ") + e.what());
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind(path, 0) != 0) bug(std::string("message without the file: ") + e.what());
  } catch (const std::exception& e) {
    bug(std::string("unexpected exception: ") + e.what());
  }
  return 0;
}
