// Neighbour searches on many identical or collinear points: results as the reference's, and a
// whole run that ends (the search used to visit every copy of a point tied with the nearest,
// which made it quadratic in the copies). The times are printed; bench/ measures speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numeric>

#include "dor/core/FastStages.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/PointIndex.hpp"
#include "dor/core/Stages.hpp"
#include "dor/sim/Sequence.hpp"

using namespace dor;

namespace {

const Eigen::Vector3f kCopy(6.f, 4.f, -0.5f);

sim::GeneratedSequence street() {
  sim::SceneConfig config;
  config.lidar.points_scale = 0.25;
  return sim::generateSequence(config);
}

// Frame `frame` of a generated street, with `copies` copies of one point and as many points along
// a line 1 mm apart, both fixed in the street (given in frame 0's coordinates) plus `shift`.
Cloud degenerateFrame(const sim::GeneratedSequence& street, int frame, int copies,
                      const Eigen::Vector3f& shift = Eigen::Vector3f::Zero()) {
  Cloud cloud = *street.frames[static_cast<std::size_t>(frame)].frame.cloud;
  const Eigen::Affine3f toFrame(street.transformBToA(0, frame).inverse().cast<float>());
  const auto add = [&](const Eigen::Vector3f& inFirst) {
    const Eigen::Vector3f p = toFrame * (inFirst + shift);
    cloud.push_back(Point{p.x(), p.y(), p.z(), 0.5f});
  };
  for (int i = 0; i < copies; ++i) add(kCopy);
  for (int i = 0; i < copies; ++i) add(Eigen::Vector3f(-3.f + 0.001f * static_cast<float>(i), -6.f, 0.f));
  return cloud;
}

template <class F>
double millisecondsOf(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

TEST(DegenerateClouds, OutliersAndClustersOnCopiesOfAPointMatchPcl) {
  const Cloud cloud = degenerateFrame(street(), 0, 2000);  // PCL's own search is quadratic in the copies
  const Indices all = finiteIndices(cloud);
  for (int k : {4, 16, 80}) {
    OutlierParams params;
    params.k = k;
    const auto fast = removeOutliersFast(cloud, all, params);
    const auto pcl = removeOutliers(cloud, all, params);
    EXPECT_EQ(fast.inliers, pcl.inliers) << "k " << k;
    EXPECT_EQ(fast.outliers, pcl.outliers) << "k " << k;
  }
  ClusterParams cluster;
  auto reference = extractClusters(cloud, all, cluster);
  for (auto& c : reference) std::sort(c.begin(), c.end());
  std::sort(reference.begin(), reference.end());
  auto fast = extractClustersFast(cloud, all, cluster);
  std::sort(fast.begin(), fast.end());
  EXPECT_EQ(fast, reference);
}

TEST(DegenerateClouds, NearestWithinAmongFiftyThousandCopies) {
  Cloud cloud;
  for (int i = 0; i < 50000; ++i) cloud.push_back(Point{kCopy.x(), kCopy.y(), kCopy.z(), 0.f});
  cloud.push_back(Point{kCopy.x() + 0.2f, kCopy.y(), kCopy.z(), 0.f});
  Indices all(cloud.size());
  std::iota(all.begin(), all.end(), 0);
  const PointIndex index(cloud, all);
  const double ms = millisecondsOf([&] {
    for (int q = 0; q < 50000; ++q) {
      // On the copies, just beside them, and nearer the single point than the copies.
      const float dx = q % 3 == 0 ? 0.f : q % 3 == 1 ? 0.01f : 0.15f;
      const auto n = index.nearestWithin(kCopy + Eigen::Vector3f(dx, 0, 0), 0.5f);
      ASSERT_GE(n.index, 0);
      const float expected = q % 3 == 2 ? 0.05f : dx;
      ASSERT_NEAR(std::sqrt(n.distance2), expected, 1e-5f) << q;
      ASSERT_EQ(n.index == 50000, q % 3 == 2) << q;
    }
  });
  std::cout << "50,000 queries among 50,000 copies: " << ms << " ms\n";
}

TEST(DegenerateClouds, ARunWithFiftyThousandCopiesOfAPointEnds) {
  // B's copies 1 cm off A's: each of A's copies finds all of B's at one distance.
  const auto generated = street();
  FramePair pair;
  *pair.a.cloud = degenerateFrame(generated, 0, 50000);
  *pair.b.cloud = degenerateFrame(generated, 1, 50000, Eigen::Vector3f(0.01f, 0.f, 0.f));
  pair.a.source = "frame 0";
  pair.b.source = "frame 1";
  pair.b_to_a = generated.transformBToA(0, 1);
  // RANSAC would take the copies for the ground plane; without it they reach every search.
  PipelineParams params;
  params.ground.enabled = false;
  PipelineResult result;
  const double ms = millisecondsOf([&] { result = runPipeline(pair, params); });
  for (const auto& s : result.stages) std::cout << s.name << " " << s.ms << " ms, ";
  std::cout << "total " << ms << " ms\n";
  ASSERT_EQ(result.a.labels.size(), pair.a.size());

  // The copies and the line are in both frames, in place: none of them is removed.
  const std::size_t first = pair.a.size() - 100000;
  for (std::size_t i = first; i < pair.a.size(); ++i)
    ASSERT_NE(result.a.labels[i], static_cast<std::uint8_t>(PointLabel::Dynamic)) << i;
}
