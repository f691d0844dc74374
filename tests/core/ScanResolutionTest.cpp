// The sensor's resolution read off its own points.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "dor/core/PointCloudIO.hpp"
#include "dor/core/ScanResolution.hpp"
#include "dor/core/Stages.hpp"
#include "dor/sim/Sequence.hpp"

using namespace dor;

namespace {

constexpr double kDeg = M_PI / 180;

ScanResolution estimated(int beams) {
  sim::SceneConfig config;
  config.lidar.beams = beams;
  const auto seq = sim::generateSequence(config);
  const Cloud& cloud = *seq.frames[0].frame.cloud;
  return estimateResolution(cloud, finiteIndices(cloud), Eigen::Vector3f::Zero());
}

}  // namespace

TEST(ScanResolution, A16BeamSensorShowsItsTwoDegreeBeams) {
  const ScanResolution r = estimated(16);
  EXPECT_EQ(r.source, "estimated from the data");
  EXPECT_NEAR(r.elevation_rad / kDeg, 2.0, 0.05);
  EXPECT_NEAR(r.azimuth_rad / kDeg, sim::LidarConfig{}.azimuth_res_deg, 0.01);
  EXPECT_GE(r.beams.size(), 12u);  // the beams that hit something beyond 5 m
  EXPECT_NEAR(r.lineSpacingAt(0.0) / kDeg, 2.0, 0.05);
}

TEST(ScanResolution, A64BeamSensorsDenseAndSparseBlocks) {
  const ScanResolution r = estimated(64);
  EXPECT_NEAR(r.elevation_rad / kDeg, 1.0 / 3, 0.03);
  ASSERT_GE(r.beams.size(), 40u);
  EXPECT_NEAR(r.lineSpacingAt(-2 * kDeg) / kDeg, 1.0 / 3, 0.03);  // upper block
  EXPECT_NEAR(r.lineSpacingAt(-15 * kDeg) / kDeg, 0.515, 0.03);   // lower block
}

TEST(ScanResolution, ParametersWin) {
  VisibilityParams p;
  p.image_elevation_deg = 1.5;
  const ScanResolution r = resolutionFor(estimated(64), p);
  EXPECT_NEAR(r.elevation_rad / kDeg, 1.5, 1e-9);
  EXPECT_TRUE(r.beams.empty());
  EXPECT_EQ(r.source, "parameters");
}

TEST(ScanResolution, TooFewPointsFallBackToTheDefaults) {
  Cloud c;
  for (int i = 0; i < 10; ++i) c.push_back(Point{static_cast<float>(i + 10), 0.f, 0.f, 0.f});
  const ScanResolution r = estimateResolution(c, finiteIndices(c), Eigen::Vector3f::Zero());
  EXPECT_NE(r.source.find("default"), std::string::npos);
  EXPECT_NEAR(r.elevation_rad / kDeg, 0.4, 1e-9);
}

TEST(ScanResolution, KittisHdl64eThroughItsBlurredBeams) {
  const std::string scan = std::string(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00/velodyne/000000.bin";
  if (!std::filesystem::exists(scan)) GTEST_SKIP() << "no KITTI data at " << scan;
  const Frame f = readKittiBin(scan);
  const ScanResolution r = estimateResolution(*f.cloud, finiteIndices(*f.cloud), Eigen::Vector3f::Zero());
  EXPECT_NEAR(r.azimuth_rad / kDeg, 0.176, 0.01);
  EXPECT_NEAR(r.elevation_rad / kDeg, 0.39, 0.04);
  EXPECT_TRUE(r.beams.empty());  // the lasers' offsets blur each beam over tenths of a degree
}
