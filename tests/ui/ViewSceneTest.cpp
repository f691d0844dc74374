// Scene building without rendering: which points a view holds and the map back to the original
// indices (no OpenGL needed).
#include <gtest/gtest.h>

#include <vtkNew.h>
#include <vtkRenderer.h>

#include "TestPairs.hpp"
#include "dor/ui/ViewScene.hpp"

using namespace dor::ui;

namespace {

dor::PipelineResult tinyResult(const dor::FramePair& pair) {
  dor::PipelineResult r;
  r.a.labels.assign(pair.a.size(), static_cast<std::uint8_t>(dor::PointLabel::Ground));
  r.a.cluster.assign(pair.a.size(), -1);
  r.b.labels.assign(pair.b.size(), static_cast<std::uint8_t>(dor::PointLabel::Static));
  r.b.cluster.assign(pair.b.size(), -1);
  dor::Cluster c;
  c.id = 0;
  c.frame = 0;
  c.indices = {4, 5, 7};  // finite points of A
  c.dynamic = true;
  c.min = Eigen::Vector3f(4, 1, 2);
  c.max = Eigen::Vector3f(7, 1, 3.5);
  for (int i : c.indices) {
    r.a.labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(dor::PointLabel::Dynamic);
    r.a.cluster[static_cast<std::size_t>(i)] = 0;
  }
  r.clusters.push_back(c);
  dor::Cluster d;
  d.id = 1;
  d.frame = 1;
  d.indices = {1, 2};
  for (int i : d.indices) r.b.cluster[static_cast<std::size_t>(i)] = 1;
  r.clusters.push_back(d);
  return r;
}

}  // namespace

TEST(ViewScene, CloudViewsSkipNonFinitePointsAndKeepOriginalIndices) {
  const auto pair = test::tinyPair();
  const auto result = tinyResult(pair);
  vtkNew<vtkRenderer> renderer;
  ViewScene a(renderer, ViewKind::A);
  a.update({&pair, &result}, {});
  // Indices 0, 3, 6, 9 have a NaN z.
  ASSERT_EQ(a.shownPoints(), 6);
  const std::vector<int> expected = {1, 2, 4, 5, 7, 8};
  for (long long k = 0; k < a.shownPoints(); ++k) {
    EXPECT_EQ(a.pointRef(k).frame, 0);
    EXPECT_EQ(a.pointRef(k).index, expected[static_cast<std::size_t>(k)]);
  }
  ViewScene b(renderer, ViewKind::B);
  b.update({&pair, &result}, {});
  EXPECT_EQ(b.shownPoints(), 10);
  EXPECT_EQ(b.pointRef(9).frame, 1);
  EXPECT_EQ(b.pointRef(9).index, 9);
  EXPECT_EQ(b.pointRef(99).index, -1);
}

TEST(ViewScene, ClustersViewHoldsBothFramesClustersAndAsGround) {
  const auto pair = test::tinyPair();
  const auto result = tinyResult(pair);
  vtkNew<vtkRenderer> renderer;
  ViewScene clusters(renderer, ViewKind::Clusters);
  clusters.update({&pair, &result}, {});
  // All 6 finite points of A (ground dimmed, cluster coloured) + B's 2 cluster points.
  ASSERT_EQ(clusters.shownPoints(), 8);
  EXPECT_EQ(clusters.pointRef(6).frame, 1);
  EXPECT_EQ(clusters.pointRef(6).index, 1);
  EXPECT_EQ(clusters.pointRef(7).index, 2);
}

TEST(ViewScene, ViewsWithoutAResultShowTheCloudsOnly) {
  const auto pair = test::tinyPair();
  vtkNew<vtkRenderer> renderer;
  ViewScene b(renderer, ViewKind::B);
  b.update({&pair, nullptr}, {});
  EXPECT_EQ(b.shownPoints(), 10);
  ViewScene removed(renderer, ViewKind::Removed);
  removed.update({&pair, nullptr}, {});
  EXPECT_EQ(removed.shownPoints(), 0);
}

TEST(ViewScene, AutoRangesComeFromFrameA) {
  const auto pair = test::tinyPair();
  const AutoRanges r = autoRanges(pair);
  EXPECT_GE(r.height.lo, 0.5);
  EXPECT_LE(r.height.hi, 4.0);
  EXPECT_LT(r.height.lo, r.height.hi);
}

TEST(ViewScene, AnObjectHasOneColourInBothFrames) {
  dor::PipelineResult result;
  auto cluster = [](int id, int frame, int match) {
    dor::Cluster c;
    c.id = id;
    c.frame = frame;
    c.match = match;
    return c;
  };
  result.clusters = {cluster(0, 0, 3), cluster(1, 0, -1), cluster(3, 1, 0), cluster(4, 1, -1)};
  const auto ids = clusterColourIds(result);
  EXPECT_EQ(ids.at(3), 0);  // B's cluster 3 is A's cluster 0
  EXPECT_EQ(ids.at(0), 0);
  EXPECT_EQ(ids.at(1), 1);
  EXPECT_EQ(ids.at(4), 4);  // untracked: its own
}
