// Assembling a frame pair from files: what the readers and loadFramePair make of inputs that are
// empty, hold invalid points or are too large.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "InputsTestUtil.hpp"
#include "dor/core/Inputs.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/sim/Sequence.hpp"

namespace fs = std::filesystem;
using namespace dor;
using dor::test::loadError;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("dor_inputs_" + std::to_string(std::random_device{}()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

// A generated street scene's two frames, written as a.bin and b.bin.
sim::GeneratedSequence writeScene(const TempDir& dir) {
  sim::SceneConfig config;
  config.lidar.points_scale = 0.25;
  auto seq = sim::generateSequence(config);
  writeKittiBin(dir / "a.bin", *seq.frames[0].frame.cloud);
  writeKittiBin(dir / "b.bin", *seq.frames[1].frame.cloud);
  return seq;
}

InputSpec specOf(const TempDir& dir, const std::string& a = "a.bin") {
  InputSpec spec;
  spec.a = dir / a;
  spec.b = dir / "b.bin";
  spec.align = InputSpec::Align::Off;
  return spec;
}

}  // namespace

TEST(Inputs, AnEmptyFrameIsAnErrorNamingTheFile) {
  TempDir dir;
  writeScene(dir);
  std::ofstream(dir / "empty.bin");
  std::ofstream(dir / "empty.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                      "WIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n";
  for (const char* name : {"empty.bin", "empty.pcd"})
    EXPECT_EQ(loadError(specOf(dir, name)), (dir / name) + ": no points (an empty frame)");
}

TEST(Inputs, NoReturnsAndNonFinitePointsAreDroppedCountedAndLabelledNoise) {
  TempDir dir;
  const auto seq = writeScene(dir);
  // As an organised cloud from an Ouster or Velodyne driver: "no return" is a point at (0, 0, 0).
  Cloud a = *seq.frames[0].frame.cloud;
  const std::size_t real = a.size();
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 3000; ++i) a.push_back(Point{0, 0, 0, 0});
  for (int i = 0; i < 40; ++i) a.push_back(Point{nan, 1, 2, 0});
  for (int i = 0; i < 2; ++i) a.push_back(Point{1, -inf, 2, 0});
  std::shuffle(a.begin(), a.end(), std::mt19937(3));
  writeKittiBin(dir / "a.bin", a);

  const auto pair = loadFramePair(specOf(dir));
  ASSERT_EQ(pair.a.size(), a.size());   // labels still cover every original point
  ASSERT_EQ(pair.warnings.size(), 2u);  // the count, and the identity transform
  EXPECT_EQ(pair.warnings[0], (dir / "a.bin") +
                                  ": 3000 at (0, 0, 0) (no return) and 42 with NaN or infinite "
                                  "coordinates dropped of " +
                                  std::to_string(a.size()) + " points (labelled noise)");

  const auto result = runPipeline(pair, PipelineParams{});
  EXPECT_EQ(result.warnings[0], pair.warnings[0]);
  ASSERT_EQ(result.a.labels.size(), a.size());
  std::size_t invalid = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& p = a[i];
    if (std::isfinite(p.x + p.y + p.z) && (p.x != 0 || p.y != 0 || p.z != 0)) continue;
    ++invalid;
    EXPECT_EQ(result.a.labels[i], static_cast<std::uint8_t>(PointLabel::Noise)) << i;
  }
  EXPECT_EQ(invalid, 3042u);
  // None of them is in the static scene, as a blob at the sensor.
  const auto scene = result.staticScene(pair.a, true);
  EXPECT_LE(scene->size(), real);
  EXPECT_GT(scene->size(), real * 9 / 10);
  for (const auto& p : *scene) EXPECT_TRUE(std::isfinite(p.x) && p.getVector3fMap().norm() > 0.5f);
}

TEST(Inputs, AFrameWithoutUsablePointsIsAnError) {
  TempDir dir;
  writeScene(dir);
  Cloud zeros;
  for (int i = 0; i < 100; ++i) zeros.push_back(Point{0, 0, 0, 0});
  zeros.push_back(Point{std::numeric_limits<float>::quiet_NaN(), 0, 0, 0});
  writeKittiBin(dir / "zeros.bin", zeros);
  EXPECT_EQ(loadError(specOf(dir, "zeros.bin")),
            (dir / "zeros.bin") +
                ": no usable points (100 at (0, 0, 0) (no return) and 1 with NaN or infinite coordinates)");
}

TEST(Inputs, AFrameOverMaxPointsIsRefusedBeforeItIsRead) {
  TempDir dir;
  const auto seq = writeScene(dir);
  const std::size_t n = seq.frames[0].frame.size();
  auto spec = specOf(dir);
  spec.max_points = n - 1;
  const std::string error = loadError(spec);
  EXPECT_EQ(error.rfind((dir / "a.bin") + ": " + std::to_string(n) + " points, more than --max-points " +
                            std::to_string(n - 1) + "; a run on frames this size needs about ",
                        0),
            0u)
      << error;
  EXPECT_NE(error.find(" GB of memory"), std::string::npos) << error;
  spec.max_points = n;
  EXPECT_EQ(loadFramePair(spec).a.size(), n);
}

TEST(Inputs, HeadersClaimingBillionsOfPointsAreRefusedByMaxPoints) {
  TempDir dir;
  const std::string pcd = dir / "huge.pcd";
  std::ofstream(pcd) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                        "WIDTH 3000000000\nHEIGHT 1\nPOINTS 3000000000\nDATA ascii\n1 2 3\n";
  const std::string ply = dir / "huge.ply";
  std::ofstream(ply) << "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\n1 2 3\n";
  for (const auto& path : {pcd, ply}) {
    try {
      readFrame(path);
      ADD_FAILURE() << path << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("more than --max-points 10000000"), std::string::npos) << e.what();
    }
  }
  // Below the limit, an ascii PLY must still hold what its header claims.
  std::ofstream(ply) << "ply\nformat ascii 1.0\nelement vertex 5000\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\n1 2 3\n";
  EXPECT_THROW(
      try { readFrame(ply); } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), ply + ": PLY header claims 5000 vertices but the file is too short");
        throw;
      },
      std::runtime_error);
}
