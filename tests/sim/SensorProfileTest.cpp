#include "dor/sim/SensorProfile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dor/sim/Labels.hpp"
#include "dor/sim/Scenarios.hpp"

namespace dor::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<double> degrees(const LidarConfig& c) {
  std::vector<double> out;
  for (const double e : beamElevations(c)) out.push_back(e / kDeg);
  return out;
}

TEST(SensorProfile, PublishedBeamTables) {
  EXPECT_EQ(sensorProfiles().size(), 5u);
  // HDL-64E: the 64-beam preset the demo and KITTI-like tests use.
  const auto& hdl = sensorProfile("hdl-64e");
  EXPECT_EQ(beamElevations(hdl.lidar), beamElevations(LidarConfig{}));
  EXPECT_EQ(azimuthColumns(hdl.lidar), 2083);

  const auto vlp16 = degrees(sensorProfile("vlp-16").lidar);
  ASSERT_EQ(vlp16.size(), 16u);
  for (std::size_t i = 0; i < vlp16.size(); ++i) EXPECT_NEAR(vlp16[i], 15.0 - 2.0 * i, 1e-9);
  EXPECT_EQ(azimuthColumns(sensorProfile("vlp-16").lidar), 1800);

  // VLP-32C: -25..+15, a third of a degree apart from -4 to +1.67, wide apart at the ends.
  const auto vlp32 = degrees(sensorProfile("vlp-32c").lidar);
  ASSERT_EQ(vlp32.size(), 32u);
  EXPECT_NEAR(vlp32.front(), 15.0, 1e-9);
  EXPECT_NEAR(vlp32.back(), -25.0, 1e-9);
  double widest = 0.0;
  for (std::size_t i = 1; i < vlp32.size(); ++i) {
    const double gap = vlp32[i - 1] - vlp32[i];
    widest = std::max(widest, gap);
    if (vlp32[i] >= -4.01 && vlp32[i - 1] <= 1.67) {
      EXPECT_NEAR(gap, 1.0 / 3.0, 0.002) << vlp32[i];
    }
  }
  EXPECT_GT(widest, 9.0);  // -15.64 to -25

  const auto& os1 = sensorProfile("os1-128");
  const auto ouster = degrees(os1.lidar);
  ASSERT_EQ(ouster.size(), 128u);
  EXPECT_NEAR(ouster.front(), 22.5, 1e-9);
  EXPECT_NEAR(ouster.back(), -22.5, 1e-9);
  for (std::size_t i = 1; i < ouster.size(); ++i) EXPECT_NEAR(ouster[i - 1] - ouster[i], 45.0 / 127, 1e-9);
  EXPECT_EQ(azimuthColumns(os1.lidar), 2048);

  const auto& dual = sensorProfile("vlp-32c-dual");
  ASSERT_EQ(dual.rig.size(), 1u);
  EXPECT_EQ(beamElevations(dual.rig[0].lidar).size(), 32u);
  EXPECT_NEAR((dual.rig[0].pose.linear() * Eigen::Vector3d::UnitZ()).z(), -1.0, 1e-12);  // upside down
  EXPECT_LT(dual.rig[0].pose.translation().z(), -0.3);

  for (const auto& p : sensorProfiles()) {
    EXPECT_GT(p.lidar.range_noise, 0.0) << p.name;
    EXPECT_GT(p.lidar.dropout, 0.0) << p.name;
    EXPECT_GT(p.lidar.mount_height, 1.5) << p.name;
  }
  EXPECT_THROW(sensorProfile("hdl-32"), std::invalid_argument);
}

TEST(SensorProfile, LineSpacingNearTheHorizon) {
  EXPECT_NEAR(lineSpacingDeg(sensorProfile("vlp-16")), 2.0, 1e-9);
  EXPECT_NEAR(lineSpacingDeg(sensorProfile("hdl-64e")), 10.33 / 31, 0.01);
  EXPECT_NEAR(lineSpacingDeg(sensorProfile("vlp-32c")), 1.0 / 3.0, 0.01);
  EXPECT_NEAR(lineSpacingDeg(sensorProfile("vlp-32c-dual")), 1.0 / 3.0, 0.01);
  EXPECT_NEAR(lineSpacingDeg(sensorProfile("os1-128")), 45.0 / 127, 1e-6);
}

// Both sensors of the rig are cast from their own origins and merged into the upper one's frame;
// the inverted lower one sees the ground too.
TEST(SensorProfile, DualRigMergesBothSensorsIntoOneCloud) {
  const auto& dual = sensorProfile("vlp-32c-dual");
  const auto seq = generateScenario("ego-standing", 1, dual, {0.0});
  const auto& f = seq.frames[0];
  ASSERT_EQ(f.sensor_points.size(), 2u);
  EXPECT_EQ(f.sensor_points[0] + f.sensor_points[1], f.frame.size());
  EXPECT_GT(f.sensor_points[0], 20000u);
  EXPECT_GT(f.sensor_points[1], 20000u);
  EXPECT_TRUE(f.frame.sensor_origin.isApprox(Eigen::Vector3f(0.05f, 0.0f, -0.25f)));
  // Each point keeps its sensor, each sensor its origin: visibility is judged from them.
  ASSERT_EQ(f.frame.sensor_origins.size(), 2u);
  EXPECT_TRUE(f.frame.sensor_origins[0].isZero());
  EXPECT_TRUE(f.frame.sensor_origins[1].isApprox(Eigen::Vector3f(0.1f, 0.0f, -0.5f)));
  ASSERT_EQ(f.frame.point_sensor.size(), f.frame.size());
  EXPECT_EQ(static_cast<std::size_t>(std::count(f.frame.point_sensor.begin(), f.frame.point_sensor.end(), 1)),
            f.sensor_points[1]);
  EXPECT_EQ(f.frame.point_sensor[f.sensor_points[0] - 1], 0);
  EXPECT_EQ(f.frame.point_sensor[f.sensor_points[0]], 1);

  const Eigen::Isometry3d lower_from_upper = dual.rig[0].pose.inverse();
  const auto table = beamElevations(dual.rig[0].lidar);
  int ground = 0, off_table = 0;
  for (std::size_t k = f.sensor_points[0]; k < f.frame.size(); ++k) {
    const auto& p = (*f.frame.cloud)[k];
    const Eigen::Vector3d local = lower_from_upper * Eigen::Vector3d(p.x, p.y, p.z);
    const double elevation = std::atan2(local.z(), std::hypot(local.x(), local.y()));
    const bool on_table =
        std::any_of(table.begin(), table.end(), [&](double e) { return std::abs(e - elevation) < 1e-4; });
    off_table += on_table ? 0 : 1;
    const uint16_t cls = label::semanticOf(f.labels[k]);
    ground += cls == label::kRoad || cls == label::kLaneMarking || cls == label::kSidewalk ? 1 : 0;
  }
  EXPECT_EQ(off_table, 0) << "a point of the lower sensor is not on its beams as seen from its origin";
  EXPECT_GT(ground, 2000);
  // Seen upside down, its beams reach higher than the upper sensor's +15 deg.
  int high = 0;
  for (std::size_t k = f.sensor_points[0]; k < f.frame.size(); ++k) {
    const auto& p = (*f.frame.cloud)[k];
    high += std::atan2(p.z + 0.5, std::hypot(p.x - 0.1, p.y)) > 16.0 * kDeg ? 1 : 0;
  }
  EXPECT_GT(high, 100);
}

}  // namespace
}  // namespace dor::sim
