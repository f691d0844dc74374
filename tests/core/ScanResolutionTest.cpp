// The sensor's resolution read off its own points.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "dor/core/FastStages.hpp"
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

namespace {

// A vertical face 15 m ahead as a 16-beam sensor sees it: lines 2 deg (0.52 m) apart, columns
// 0.2 deg apart, from `y0` over `width` m.
void addFace(Cloud& cloud, float y0, float width) {
  for (int line = -4; line <= 0; ++line)
    for (float y = y0; y <= y0 + width; y += 15 * 0.2f * static_cast<float>(kDeg)) {
      Point p;
      p.x = 15;
      p.y = y;
      p.z = 15 * std::tan(static_cast<float>(2 * line * kDeg));
      cloud.push_back(p);
    }
}

}  // namespace

TEST(ScanResolution, TheLinesOfASparseScanJoinIntoOneSurfaceAndObjectsSideBySideStayApart) {
  Cloud cloud;
  addFace(cloud, 0, 1.5f);     // a car's side
  addFace(cloud, 1.8f, 2.0f);  // a parked car 0.3 m beyond it
  ScanResolution r;
  r.elevation_rad = 2 * kDeg;
  r.azimuth_rad = 0.2 * kDeg;
  for (int line = -7; line <= 7; ++line) r.beams.push_back(2 * line * kDeg);
  ClusterParams pieces;
  pieces.tolerance = 0.2;
  pieces.min_size = 1;
  const auto lines = extractClustersFast(cloud, finiteIndices(cloud), pieces);
  EXPECT_EQ(lines.size(), 10u);  // one per line and object
  const auto joined = joinAcrossScanLines(cloud, lines, FrameSensors{}, {r}, 0.2);
  ASSERT_EQ(joined.size(), 2u);
  for (const Indices& object : joined) {
    const float y = cloud[static_cast<std::size_t>(object.front())].y;
    for (int i : object) EXPECT_EQ(cloud[static_cast<std::size_t>(i)].y < 1.65f, y < 1.65f);
  }
  EXPECT_EQ(joined[0].size() + joined[1].size(), cloud.size());
}
