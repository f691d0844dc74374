#include "dor/core/FastStages.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <random>
#include <string>
#include <tuple>

#include "TestScenes.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Stages.hpp"
#include "dor/sim/Sequence.hpp"

using namespace dor;

namespace {

// Ground, boxes of random size and spacing (grid samples: many tied distances), points scattered
// uniformly in a volume at a density where the tolerance matters, far outliers, and NaNs.
Cloud randomScene(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Cloud cloud;
  test::addPlane(cloud, 12, 0.15f, -1.7f, 0.02f, rng);
  for (int b = 0; b < 12; ++b) {
    const Eigen::Vector3f center(u(rng) * 20 - 10, u(rng) * 20 - 10, u(rng) * 2 - 1);
    const Eigen::Vector3f size(0.3f + 3 * u(rng), 0.3f + 3 * u(rng), 0.3f + 2 * u(rng));
    test::addBox(cloud, center, size, 0.05f + 0.3f * u(rng));
  }
  for (int i = 0; i < 4000; ++i)
    cloud.push_back(Point{u(rng) * 16 - 8, u(rng) * 16 - 8, u(rng) * 3 + 2, 0.f});
  test::addOutliers(cloud, 200, 15, rng);
  for (int i = 0; i < 20; ++i)
    cloud.insert(cloud.begin() + static_cast<long>(u(rng) * static_cast<float>(cloud.size())),
                 Point{NAN, 0, 0, 0});
  return cloud;
}

// Finite indices, and a shuffled subset of them with repeats; for outlier removal (PCL's
// clustering aborts on NaNs) also all indices, NaNs included.
std::vector<Indices> indexSets(const Cloud& cloud, unsigned seed, bool withNaN) {
  const Indices finite = finiteIndices(cloud);
  Indices subset;
  for (std::size_t i = 0; i < finite.size(); i += 3) subset.push_back(finite[i]);
  std::shuffle(subset.begin(), subset.end(), std::mt19937(seed));
  subset.insert(subset.end(), subset.begin(), subset.begin() + 10);
  if (!withNaN) return {finite, subset};
  Indices all(cloud.size());
  std::iota(all.begin(), all.end(), 0);
  return {finite, subset, all};
}

// Share of `indices` that both results label alike.
double agreement(const Cloud& cloud, const Indices& indices, const OutlierResult& a, const OutlierResult& b) {
  std::vector<int> label(cloud.size(), 0);
  for (int i : a.outliers) label[static_cast<std::size_t>(i)] |= 1;
  for (int i : b.outliers) label[static_cast<std::size_t>(i)] |= 2;
  std::size_t same = 0;
  for (int i : indices)
    same += label[static_cast<std::size_t>(i)] == 0 || label[static_cast<std::size_t>(i)] == 3;
  return static_cast<double>(same) / static_cast<double>(indices.size());
}

void expectSameOutliers(const Cloud& cloud, const Indices& indices, const OutlierParams& params) {
  const auto reference = removeOutliers(cloud, indices, params);
  const auto fast = removeOutliersFast(cloud, indices, params);
  EXPECT_EQ(fast.inliers.size() + fast.outliers.size(), indices.size());
  const double same = agreement(cloud, indices, reference, fast);
  if (same < 1)
    std::cout << "[   INFO   ] k " << params.k << " mul " << params.stddev_mul << ": "
              << std::lround((1 - same) * static_cast<double>(indices.size())) << " labels differ from PCL\n";
  EXPECT_GE(same, 0.999) << "k " << params.k << " mul " << params.stddev_mul << ": pcl "
                         << reference.outliers.size() << " outliers, fast " << fast.outliers.size();
  // Input order: each list is `indices` filtered.
  std::vector<char> out(cloud.size(), 0);
  for (int i : fast.outliers) out[static_cast<std::size_t>(i)] = 1;
  OutlierResult expected;
  for (int i : indices)
    (out[static_cast<std::size_t>(i)] ? expected.outliers : expected.inliers).push_back(i);
  EXPECT_EQ(fast.inliers, expected.inliers);
  EXPECT_EQ(fast.outliers, expected.outliers);
}

std::vector<Indices> canonical(std::vector<Indices> clusters) {
  for (auto& c : clusters) std::sort(c.begin(), c.end());
  std::sort(clusters.begin(), clusters.end());
  return clusters;
}

void expectDocumentedOrder(const std::vector<Indices>& clusters) {
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    ASSERT_FALSE(clusters[c].empty());
    EXPECT_TRUE(std::is_sorted(clusters[c].begin(), clusters[c].end()));
    if (c == 0) continue;
    const auto &a = clusters[c - 1], &b = clusters[c];
    EXPECT_TRUE(a.size() > b.size() || (a.size() == b.size() && a.front() < b.front())) << "cluster " << c;
  }
}

// The sets of sets must be equal.
void expectSameClusters(const Cloud& cloud, const Indices& indices, const ClusterParams& params) {
  const auto fast = extractClustersFast(cloud, indices, params);
  expectDocumentedOrder(fast);
  const auto reference = canonical(extractClusters(cloud, indices, params));
  const auto mine = canonical(fast);
  EXPECT_EQ(mine.size(), reference.size()) << "tolerance " << params.tolerance;
  EXPECT_TRUE(mine == reference) << "tolerance " << params.tolerance << " sizes " << params.min_size << ".."
                                 << params.max_size;
}

std::string kittiScan() {
  return std::string(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00/velodyne/000000.bin";
}

}  // namespace

TEST(FastStages, OutliersMatchPclOnRandomScenes) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Cloud cloud = randomScene(seed);
    for (const auto& indices : indexSets(cloud, seed, true))
      for (const auto& [k, mul] : {std::pair{16, 3.0}, {1, 1.0}, {5, 0.5}, {30, 2.0}}) {
        OutlierParams params;
        params.k = k;
        params.stddev_mul = mul;
        expectSameOutliers(cloud, indices, params);
      }
  }
}

TEST(FastStages, OutliersKeepNonFinitePointsAndEverythingWhenOff) {
  std::mt19937 rng(3);
  Cloud cloud;
  test::addPlane(cloud, 2, 0.1f, 0, 0.01f, rng);
  test::addOutliers(cloud, 10, 20, rng);
  cloud.push_back(Point{NAN, NAN, NAN, 0});
  Indices all(cloud.size());
  std::iota(all.begin(), all.end(), 0);
  const auto r = removeOutliersFast(cloud, all, OutlierParams{});
  EXPECT_EQ(r.inliers.back(), static_cast<int>(cloud.size()) - 1);
  EXPECT_GE(r.outliers.size(), 8u);

  OutlierParams off;
  off.enabled = false;
  EXPECT_EQ(removeOutliersFast(cloud, all, off).inliers, all);
  const Indices few{0, 1, 2};
  EXPECT_EQ(removeOutliersFast(cloud, few, OutlierParams{}).inliers, few);
  EXPECT_TRUE(removeOutliersFast(cloud, {}, OutlierParams{}).inliers.empty());
}

TEST(FastStages, ClustersMatchPclOnRandomScenes) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Cloud cloud = randomScene(seed);
    for (const auto& indices : indexSets(cloud, seed, false))
      for (const auto& [tolerance, minSize, maxSize] :
           {std::tuple{0.5, 10, 50000}, {0.3, 1, 10000000}, {0.15, 3, 400}, {1.0, 20, 2000}}) {
        ClusterParams params;
        params.tolerance = tolerance;
        params.min_size = minSize;
        params.max_size = maxSize;
        expectSameClusters(cloud, indices, params);
      }
  }
}

TEST(FastStages, ClustersSplitAtTheToleranceAndDropOversizedOnes) {
  Cloud cloud;
  for (int i = 0; i < 20; ++i) cloud.push_back(Point{0.25f * static_cast<float>(i), 0, 0, 0});  // one chain
  for (int i = 0; i < 12; ++i)
    cloud.push_back(Point{0.5f * static_cast<float>(i), 10, 0, 0});  // at 0.5: apart
  for (int i = 0; i < 15; ++i) cloud.push_back(Point{0.1f * static_cast<float>(i), 20, 0, 0});
  ClusterParams params;
  params.tolerance = 0.5;
  params.min_size = 1;
  params.max_size = 19;
  const auto clusters = extractClustersFast(cloud, finiteIndices(cloud), params);
  ASSERT_EQ(clusters.size(), 13u);  // the 20-point chain is dropped, each spaced point stands alone
  EXPECT_EQ(clusters[0].size(), 15u);
  EXPECT_EQ(clusters[0].front(), 32);
  for (std::size_t c = 1; c < clusters.size(); ++c)
    EXPECT_EQ(clusters[c], (Indices{19 + static_cast<int>(c)}));
  expectSameClusters(cloud, finiteIndices(cloud), params);
  EXPECT_TRUE(extractClustersFast(cloud, {}, params).empty());
  cloud.push_back(Point{NAN, 0, 0, 0});
  EXPECT_EQ(extractClustersFast(cloud, {static_cast<int>(cloud.size()) - 1}, params).size(), 0u);
}

TEST(FastStages, ClustersOfAHugeExtentStillMatch) {
  Cloud cloud;  // too many cells for the grid's keys: handed to PCL
  for (int i = 0; i < 30; ++i) cloud.push_back(Point{0.004f * static_cast<float>(i), 0, 0, 0});
  for (int i = 0; i < 30; ++i) cloud.push_back(Point{1e18f, 0.004f * static_cast<float>(i), 0, 0});
  ClusterParams params;
  params.tolerance = 0.01;
  const auto clusters = extractClustersFast(cloud, finiteIndices(cloud), params);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].front(), 0);
  expectSameClusters(cloud, finiteIndices(cloud), params);
}

TEST(FastStages, MatchPclOnGeneratedFrame) {
  sim::SceneConfig config;
  config.frames = 1;
  config.lidar.points_scale = 0.25;
  const auto sequence = sim::generateSequence(config);
  const Cloud& cloud = *sequence.frames[0].frame.cloud;
  const Indices all = finiteIndices(cloud);
  expectSameOutliers(cloud, all, OutlierParams{});
  const auto rest =
      removeGround(cloud, removeOutliers(cloud, all, OutlierParams{}).inliers, GroundParams{}).rest;
  expectSameClusters(cloud, rest, ClusterParams{});
}

TEST(FastStages, MatchPclOnKittiScan) {
  if (!std::filesystem::exists(kittiScan())) GTEST_SKIP() << "no KITTI scan at " << kittiScan();
  const Frame frame = readKittiBin(kittiScan());
  const Cloud& cloud = *frame.cloud;
  const Indices all = finiteIndices(cloud);
  expectSameOutliers(cloud, all, OutlierParams{});
  const auto rest =
      removeGround(cloud, removeOutliers(cloud, all, OutlierParams{}).inliers, GroundParams{}).rest;
  ASSERT_GT(rest.size(), 10000u);
  expectSameClusters(cloud, rest, ClusterParams{});
}
