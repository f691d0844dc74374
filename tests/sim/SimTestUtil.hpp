#pragma once

#include <unistd.h>

#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "dor/sim/Sequence.hpp"

namespace dor::sim::test {

// Generated once per test binary; generation is deterministic, so sharing is safe.
inline const GeneratedSequence& defaultSequence() {
  static const GeneratedSequence seq = generateSequence(SceneConfig{});
  return seq;
}

inline SceneConfig curveConfig(double gap = 0.1, int frames = 2) {
  SceneConfig c;
  c.motion = SceneConfig::Motion::Curve;
  c.gap = gap;
  c.frames = frames;
  return c;
}

// A fresh directory under the system temp folder, removed afterwards.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("dor_sim_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// The points' coordinates and intensities, in order (a point's padding bytes are unset, so
// memcmp of two clouds compares garbage).
inline std::vector<std::array<float, 4>> xyzi(const Cloud& cloud) {
  std::vector<std::array<float, 4>> values;
  for (const auto& p : cloud) values.push_back({p.x, p.y, p.z, p.intensity});
  return values;
}

inline std::string readBytes(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace dor::sim::test
