#include "dor/bag/PoseBuffer.hpp"

#include <gtest/gtest.h>

namespace dor::bag {
namespace {

Eigen::Isometry3d pose(double x, double y, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, 0);
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

TEST(PoseBuffer, InterpolatesBetweenSamples) {
  PoseBuffer buffer;
  buffer.addSample("odom", "base", 10.0, pose(0, 0, 0));
  buffer.addSample("odom", "base", 11.0, pose(2, 4, 0.4));
  const auto mid = buffer.poseOf("base", 10.25);
  ASSERT_TRUE(mid);
  EXPECT_TRUE(mid->translation().isApprox(Eigen::Vector3d(0.5, 1.0, 0), 1e-12));
  EXPECT_NEAR(Eigen::AngleAxisd(mid->rotation()).angle(), 0.1, 1e-12);
  EXPECT_TRUE(buffer.poseOf("base", 11.0)->isApprox(pose(2, 4, 0.4), 1e-12));
  EXPECT_FALSE(buffer.poseOf("base", 9.99));
  EXPECT_FALSE(buffer.poseOf("base", 11.01));
  EXPECT_FALSE(buffer.poseOf("velodyne", 10.5));
}

TEST(PoseBuffer, SamplesArriveInAnyOrder) {
  PoseBuffer buffer;
  buffer.addSample("odom", "base", 12.0, pose(2, 0, 0));
  buffer.addSample("odom", "base", 10.0, pose(0, 0, 0));
  buffer.addSample("odom", "base", 11.0, pose(1, 0, 0));
  EXPECT_NEAR(buffer.poseOf("base", 11.5)->translation().x(), 1.5, 1e-12);
}

TEST(PoseBuffer, ChainsFixedAndSampledTransformsToTheRoot) {
  PoseBuffer buffer;
  buffer.addStatic("base", "lidar", pose(1, 0, M_PI / 2));
  buffer.addSample("odom", "base", 0.0, pose(10, 0, M_PI / 2));
  buffer.addSample("odom", "base", 1.0, pose(10, 0, M_PI / 2));
  buffer.addStatic("map", "odom", pose(0, 5, 0));
  const auto lidar = buffer.poseOf("lidar", 0.5);
  ASSERT_TRUE(lidar);
  EXPECT_TRUE(lidar->isApprox(pose(0, 5, 0) * pose(10, 0, M_PI / 2) * pose(1, 0, M_PI / 2), 1e-12));
  // The lidar's origin: 1 m ahead of the base, which faces +y from (10, 5).
  EXPECT_TRUE(lidar->translation().isApprox(Eigen::Vector3d(10, 6, 0), 1e-12));
}

TEST(PoseBuffer, AFrameHasOneParent) {
  PoseBuffer buffer;
  buffer.addStatic("base", "lidar", pose(0, 0, 0));
  EXPECT_THROW(buffer.addSample("odom", "lidar", 0.0, pose(0, 0, 0)), std::runtime_error);
}

}  // namespace
}  // namespace dor::bag
