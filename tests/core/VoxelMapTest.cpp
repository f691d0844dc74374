#include "dor/core/VoxelMap.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <set>
#include <tuple>

namespace dor {
namespace {

Point point(float x, float y, float z, float intensity = 0) {
  Point p;
  p.x = x, p.y = y, p.z = z, p.intensity = intensity;
  return p;
}

TEST(VoxelMap, AveragesEachVoxelAndOrdersThem) {
  VoxelMap map(0.5);
  Cloud cloud;
  cloud.push_back(point(0.1f, 0.1f, 0.1f, 10));
  cloud.push_back(point(0.3f, 0.2f, 0.4f, 20));
  cloud.push_back(point(-0.1f, 0.f, 0.f, 5));
  cloud.push_back(point(std::nanf(""), 0.f, 0.f));
  map.add(cloud, Eigen::Matrix4d::Identity());
  const auto out = map.cloud();
  ASSERT_EQ(out->size(), 2u);
  EXPECT_FLOAT_EQ((*out)[0].x, -0.1f);  // voxel x = -1 comes first
  EXPECT_FLOAT_EQ((*out)[1].x, 0.2f);
  EXPECT_FLOAT_EQ((*out)[1].z, 0.25f);
  EXPECT_FLOAT_EQ((*out)[1].intensity, 15.f);
}

TEST(VoxelMap, CountsPointsAndLeavesOutTheVoxelsItIsTold) {
  VoxelMap map(1.0);
  Cloud cloud;
  for (float x : {0.1f, 0.2f, 0.3f, 1.5f}) cloud.push_back(point(x, 0.f, 0.f));
  map.add(cloud, Eigen::Matrix4d::Identity());
  EXPECT_EQ(map.count({0, 0, 0}), 3u);
  EXPECT_EQ(map.count({1, 0, 0}), 1u);
  EXPECT_EQ(map.count({2, 0, 0}), 0u);
  const auto crowded = map.cloud([](const VoxelKey&, std::uint32_t count) { return count > 1; });
  ASSERT_EQ(crowded->size(), 1u);
  EXPECT_FLOAT_EQ((*crowded)[0].x, 0.2f);
}

TEST(VoxelMap, MapsPointsThroughTheTransform) {
  VoxelMap map(0.1);
  Cloud cloud;
  cloud.push_back(point(1.f, 0.f, 0.f));
  Eigen::Matrix4d toMap = Eigen::Matrix4d::Identity();
  toMap.topLeftCorner<3, 3>() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  toMap(2, 3) = 5;
  map.add(cloud, toMap);
  const auto out = map.cloud();
  ASSERT_EQ(out->size(), 1u);
  EXPECT_NEAR((*out)[0].x, 0.f, 1e-6);
  EXPECT_NEAR((*out)[0].y, 1.f, 1e-6);
  EXPECT_NEAR((*out)[0].z, 5.f, 1e-6);
}

TEST(VoxelMap, EveryMapPointFallsInTheVoxelItStandsFor) {
  // Points crowded onto voxel faces, where rounding the mean could cross them.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> cell(9997, 10003);  // near 1 km, where floats are 61 um apart
  std::uniform_real_distribution<float> offset(-1e-4f, 1e-4f);
  const double edge = 0.1;
  VoxelMap map(edge);
  Cloud cloud;
  for (int i = 0; i < 20000; ++i) {
    const auto face = [&] { return static_cast<float>(cell(rng) * edge) + offset(rng); };
    cloud.push_back(point(face(), face(), face()));
  }
  map.add(cloud, Eigen::Matrix4d::Identity());
  const auto out = map.cloud();
  std::set<std::tuple<int, int, int>> voxels;
  for (const auto& p : cloud) {
    const auto k = map.keyOf(p.getVector3fMap());
    voxels.emplace(k.x, k.y, k.z);
  }
  ASSERT_EQ(out->size(), voxels.size());
  std::set<std::tuple<int, int, int>> fromMap;
  for (const auto& p : *out) {
    const auto k = map.keyOf(p.getVector3fMap());
    fromMap.emplace(k.x, k.y, k.z);
  }
  EXPECT_EQ(fromMap, voxels);
}

TEST(VoxelMap, RejectsABadVoxelSize) {
  EXPECT_THROW(VoxelMap(0), std::invalid_argument);
  EXPECT_THROW(VoxelMap(-1), std::invalid_argument);
  EXPECT_THROW(VoxelMap(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace dor
