#include "dor/sim/Lidar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <tbb/task_arena.h>

#include "SimTestUtil.hpp"

namespace dor::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

SceneConfig oneFrame(int beams, double scale) {
  SceneConfig c;
  c.frames = 1;
  c.lidar.beams = beams;
  c.lidar.points_scale = scale;
  return c;
}

TEST(Lidar, PresetsCoverTheirElevationRanges) {
  LidarConfig c;
  auto e = beamElevations(c);
  ASSERT_EQ(e.size(), 64u);
  EXPECT_NEAR(e.front(), 2.0 * kDeg, 1e-12);
  EXPECT_NEAR(e.back(), -24.8 * kDeg, 1e-12);
  EXPECT_EQ(azimuthColumns(c), 2083);
  c.beams = 16;
  e = beamElevations(c);
  ASSERT_EQ(e.size(), 16u);
  EXPECT_NEAR(e.front(), 15.0 * kDeg, 1e-12);
  EXPECT_NEAR(e.back(), -15.0 * kDeg, 1e-12);
  c.beams = 128;
  ASSERT_EQ(beamElevations(c).size(), 128u);
  c.beams = 32;
  EXPECT_THROW(beamElevations(c), std::invalid_argument);
  c.beams = 64;
  c.points_scale = 4.0;
  EXPECT_EQ(beamElevations(c).size(), 128u);
  EXPECT_EQ(azimuthColumns(c), 4167);  // 2 x 2083.3
}

// An acceptance item: a default frame is as dense as a real KITTI HDL-64E scan (~120 k).
TEST(Lidar, DefaultFrameHasKittiLikePointCount) {
  for (const auto& f : test::defaultSequence().frames) {
    EXPECT_GE(f.frame.size(), 100000u);
    EXPECT_LE(f.frame.size(), 130000u);
  }
}

TEST(Lidar, OtherPresetsScaleWithBeams) {
  const auto vlp = generateSequence(oneFrame(16, 1.0));
  EXPECT_GT(vlp.frames[0].frame.size(), 20000u);
  EXPECT_LT(vlp.frames[0].frame.size(), 40000u);
  const auto vls = generateSequence(oneFrame(128, 1.0));
  EXPECT_GT(vls.frames[0].frame.size(), 200000u);
  EXPECT_LT(vls.frames[0].frame.size(), 300000u);
}

TEST(Lidar, PointsScaleReachesThirtyThousandAndTwoMillion) {
  const auto sparse = generateSequence(oneFrame(64, 0.25));
  EXPECT_GT(sparse.frames[0].frame.size(), 25000u);
  EXPECT_LT(sparse.frames[0].frame.size(), 40000u);
  const auto dense = generateSequence(oneFrame(64, 16.0));
  EXPECT_GT(dense.frames[0].frame.size(), 1700000u);
  EXPECT_LT(dense.frames[0].frame.size(), 2400000u);
}

TEST(Lidar, ThreadCountDoesNotChangeTheScan) {
  const auto& seq = test::defaultSequence();
  const RayCaster caster = casterForFrame(seq, 1);
  const Eigen::Isometry3d pose(seq.frames[1].pose);
  const auto ref = scan(caster, pose, LidarConfig{}, 12345);
  for (const int threads : {1, 2, 3}) {
    LidarScan s;
    tbb::task_arena(threads).execute([&] { s = scan(caster, pose, LidarConfig{}, 12345); });
    EXPECT_EQ(s.labels, ref.labels);
    ASSERT_EQ(s.cloud->size(), ref.cloud->size());
    EXPECT_EQ(test::xyzi(*s.cloud), test::xyzi(*ref.cloud));
  }
}

// KITTI's .bin order: beam by beam from the top, each beam from azimuth 0 counter-clockwise.
TEST(Lidar, PointsAreOrderedLikeKittiScans) {
  const auto& f = test::defaultSequence().frames[0];
  const auto elevations = beamElevations(LidarConfig{});
  int beam = 0;
  double last_azimuth = -1.0;
  for (const auto& p : *f.frame.cloud) {
    const double e = std::atan2(p.z, std::hypot(p.x, p.y));
    double az = std::atan2(p.y, p.x);
    if (az < 0) az += 2 * M_PI;
    if (std::abs(e - elevations[beam]) > 1e-4) {
      const int previous = beam;
      while (beam + 1 < static_cast<int>(elevations.size()) && std::abs(e - elevations[beam]) > 1e-4) ++beam;
      ASSERT_GT(beam, previous);
      ASSERT_NEAR(e, elevations[beam], 1e-4);
      last_azimuth = -1.0;
    }
    ASSERT_GT(az, last_azimuth - 1e-6);
    last_azimuth = az;
  }
  EXPECT_EQ(beam, 63);
}

TEST(Lidar, FrameFieldsAndReflectance) {
  const auto& seq = test::defaultSequence();
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    const auto& f = seq.frames[i];
    EXPECT_TRUE(f.frame.has_intensity);
    EXPECT_EQ(f.frame.sensor_origin, Eigen::Vector3f::Zero());
    EXPECT_TRUE(f.frame.sensor_origins.empty());  // one sensor: no per-point sensor
    EXPECT_TRUE(f.frame.point_sensor.empty());
    ASSERT_TRUE(f.frame.timestamp);
    EXPECT_DOUBLE_EQ(*f.frame.timestamp, f.time);
    EXPECT_EQ(f.frame.source, "demo seed 1 frame " + std::to_string(i));
    EXPECT_EQ(f.labels.size(), f.frame.size());
    EXPECT_EQ(f.frame.cloud->width, f.frame.size());
    for (const auto& p : *f.frame.cloud) {
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
      ASSERT_GE(p.intensity, 0.0f);
      ASSERT_LE(p.intensity, 1.0f);
      ASSERT_NEAR(p.intensity * 100.0f, std::round(p.intensity * 100.0f), 1e-3);
      const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      ASSERT_LT(r, 120.2);
      ASSERT_GT(r, 0.9);
    }
  }
}

}  // namespace
}  // namespace dor::sim
