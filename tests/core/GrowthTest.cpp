// The rules that remove a kept cluster for what another one showed, on hand-made clusters.
#include <gtest/gtest.h>

#include "dor/core/Growth.hpp"

using namespace dor;

namespace {

Cue cue(const std::string& name, double vote, double weight) {
  Cue c;
  c.name = name;
  c.vote = vote;
  c.weight = weight;
  return c;
}

// A car following the ego, in both frames. In B the place in front of it, where A saw it, is
// seen empty, and its registration onto A's cluster found the motion; in A the places it left are
// hidden behind it in B (nothing vacated, nothing seen), and its own registration is not trusted.
struct Follower {
  std::vector<Cluster> clusters;
  FrameLabels a, b;
  Follower() {
    Cluster inA;
    inA.id = 0;
    inA.frame = 0;
    inA.indices = {0, 1, 2};
    inA.match = 1;
    inA.cues = {cue("vacated", -1, 0), cue("motion", 1, 0), cue("swept", -0.66, 0.96)};
    inA.reason = "kept: evidence -0.63";
    Cluster inB;
    inB.id = 1;
    inB.frame = 1;
    inB.indices = {0, 1, 2, 3};
    inB.match = 0;
    inB.dynamic = true;
    inB.aligned_share = 1.0;
    inB.cues = {cue("vacated", 1, 1), cue("motion", 1, 0), cue("swept", 1, 0.98)};
    clusters = {inA, inB};
    a.labels.assign(3, static_cast<std::uint8_t>(PointLabel::Static));
    a.cluster.assign(3, 0);
    b.labels.assign(4, static_cast<std::uint8_t>(PointLabel::Dynamic));
    b.cluster.assign(4, 1);
  }
};

}  // namespace

// How many of the match's observed points the other frame matched with a point it kept.
StayedPoints matchedByOthers(int count) {
  return [count](const Cluster&) { return count; };
}

TEST(Growth, WhereAMoverOfTheOtherFrameRegisteredGoesTooAndSaysSo) {
  Follower f;
  removeWhereMoversWere(f.clusters, f.a, f.b, {}, matchedByOthers(0), 0, 0.3);
  EXPECT_TRUE(f.clusters[0].dynamic);
  EXPECT_NE(f.clusters[0].reason.find("where cluster 1 of the other frame, removed as moving"),
            std::string::npos)
      << f.clusters[0].reason;
  EXPECT_NE(f.clusters[0].reason.find("kept: evidence -0.63"), std::string::npos);  // its own evidence too
  for (std::uint8_t label : f.a.labels) EXPECT_EQ(label, static_cast<std::uint8_t>(PointLabel::Dynamic));
}

// The follower's points in A that B matched, B matched with the follower itself (arrived over its
// own length where A saw it) and the ground under it. That is no sign it stayed.
TEST(Growth, PointsOnlyAMoverOrTheGroundMatchedAreNoSignItStayed) {
  Follower f;
  f.clusters[0].observed = 3;  // all matched in B, none vacated
  f.clusters[0].cues[0] = cue("vacated", -1, 1);
  removeWhereMoversWere(f.clusters, f.a, f.b, {}, matchedByOthers(0), 0, 0.3);
  EXPECT_TRUE(f.clusters[0].dynamic);
  EXPECT_NE(f.clusters[0].reason.find("counting what the other frame kept, vacated 0% of the 0% observed"),
            std::string::npos)
      << f.clusters[0].reason;
}

TEST(Growth, NotWhereTheOtherFrameSawItStayOrItsOwnRegistrationHoldsIt) {
  Follower seen;
  seen.clusters[0].observed = 3;  // B saw its points in place: matched by something else
  removeWhereMoversWere(seen.clusters, seen.a, seen.b, {}, matchedByOthers(3), 0, 0.3);
  EXPECT_FALSE(seen.clusters[0].dynamic);

  Follower held;
  held.clusters[0].cues[1] = cue("motion", -1, 1);  // registered in place
  removeWhereMoversWere(held.clusters, held.a, held.b, {}, matchedByOthers(0), 0, 0.3);
  EXPECT_FALSE(held.clusters[0].dynamic);

  Follower untracked;
  untracked.clusters[0].cues.erase(untracked.clusters[0].cues.begin() + 1);  // a facade: not tracked
  removeWhereMoversWere(untracked.clusters, untracked.a, untracked.b, {}, matchedByOthers(0), 0, 0.3);
  EXPECT_FALSE(untracked.clusters[0].dynamic);

  Follower notGone;  // B's view registered as moved, but neither frame saw it leave: a slid facade
  notGone.clusters[1].cues = {cue("vacated", 0, 1), cue("motion", 1, 0.64), cue("swept", 0, 0)};
  removeWhereMoversWere(notGone.clusters, notGone.a, notGone.b, {}, matchedByOthers(0), 0, 0.3);
  EXPECT_FALSE(notGone.clusters[0].dynamic);

  Follower loose;
  loose.clusters[1].aligned_share = 0.6;  // the mover's registration aligned too little
  removeWhereMoversWere(loose.clusters, loose.a, loose.b, {}, matchedByOthers(0), 0, 0.3);
  EXPECT_FALSE(loose.clusters[0].dynamic);
  for (std::uint8_t label : loose.a.labels) EXPECT_EQ(label, static_cast<std::uint8_t>(PointLabel::Static));
}

// A cyclist riding past a parked truck, within the cluster tolerance of it in A: one cluster
// there. In B the cyclist, 1.5 m on, is a cluster of its own, removed as moving; its registration
// onto A's cluster (which holds the truck too) is 0.3 m short. B saw through the cyclist's place
// in A and one point at the truck's far end (a stray return); the rest of the truck it matched.
struct PastATruck {
  std::vector<Cluster> clusters;
  FrameLabels a, b;
  Cloud cloudA, cloudB;
  std::vector<Evidence> evidenceA, evidenceB;
  Indices truck, cyclist;
  PastATruck() {
    for (float x = 0; x <= 4; x += 0.1f) {
      truck.push_back(static_cast<int>(cloudA.size()));
      cloudA.push_back(Point{x, 0, 0.5f, 0});
      evidenceA.push_back(x == 0 ? Evidence::Vacated : Evidence::Matched);
    }
    for (float x = 4.15f; x <= 5.2f; x += 0.1f) {
      cyclist.push_back(static_cast<int>(cloudA.size()));
      cloudA.push_back(Point{x, 0.15f, 0.5f, 0});
      evidenceA.push_back(Evidence::Vacated);
      cloudB.push_back(Point{x + 1.5f, 0.15f, 0.5f, 0});
      evidenceB.push_back(Evidence::Vacated);
    }
    Cluster inA;
    inA.id = 0;
    inA.indices = truck;
    inA.indices.insert(inA.indices.end(), cyclist.begin(), cyclist.end());
    inA.observed = static_cast<int>(inA.indices.size());
    inA.vacated = static_cast<int>(cyclist.size()) + 1;
    inA.reason = "kept: evidence -1.00";
    Cluster inB;
    inB.id = 1;
    inB.frame = 1;
    for (std::size_t i = 0; i < cloudB.size(); ++i) inB.indices.push_back(static_cast<int>(i));
    inB.match = 0;
    inB.dynamic = true;
    inB.aligned_share = 1.0;
    inB.speed = 12;
    inB.displacement = {1.2f, 0, 0};
    inB.cues = {cue("vacated", 1, 1), cue("motion", 1, 0.9), cue("swept", 1, 0.9)};
    clusters = {inA, inB};
    a.labels.assign(cloudA.size(), static_cast<std::uint8_t>(PointLabel::Static));
    a.cluster.assign(cloudA.size(), 0);
    b.labels.assign(cloudB.size(), static_cast<std::uint8_t>(PointLabel::Dynamic));
    b.cluster.assign(cloudB.size(), 1);
  }
  void cut() {
    cutOutMovers(clusters, a, b, {cloudA, evidenceA}, {cloudB, evidenceB}, {}, Eigen::Vector2f::Zero(),
                 Eigen::Vector3f::Zero(), 0.3f, 0.2f, 5);
  }
};

TEST(Growth, TheMoversPlaceIsCutOutOfTheClusterItTouchedAndSaysSo) {
  PastATruck scene;
  scene.cut();
  ASSERT_EQ(scene.clusters.size(), 3u);
  const Cluster& part = scene.clusters[2];
  EXPECT_TRUE(part.dynamic);
  EXPECT_EQ(part.frame, 0);
  EXPECT_EQ(part.indices, scene.cyclist);
  EXPECT_NE(part.reason.find("cut out of cluster 0, where cluster 1 of the other frame, removed as moving"),
            std::string::npos)
      << part.reason;
  EXPECT_EQ(scene.clusters[0].indices, scene.truck);
  EXPECT_FALSE(scene.clusters[0].dynamic);
  EXPECT_NE(scene.clusters[0].reason.find("points cut out as cluster 2"), std::string::npos);
  for (int i : scene.cyclist)
    EXPECT_EQ(scene.a.labels[static_cast<std::size_t>(i)], static_cast<std::uint8_t>(PointLabel::Dynamic));
  for (int i : scene.truck)
    EXPECT_EQ(scene.a.labels[static_cast<std::size_t>(i)], static_cast<std::uint8_t>(PointLabel::Static));
}

TEST(Growth, NothingIsCutWhereNoMoverSeenMovingWas) {
  PastATruck untracked;
  untracked.clusters[1].cues[1] = cue("motion", 0, 0);  // its registration found no motion
  untracked.cut();
  EXPECT_EQ(untracked.clusters.size(), 2u);
  PastATruck loose;
  loose.clusters[1].aligned_share = 0.6;  // its registration aligned too little
  loose.cut();
  EXPECT_EQ(loose.clusters.size(), 2u);
  for (std::uint8_t label : loose.a.labels) EXPECT_EQ(label, static_cast<std::uint8_t>(PointLabel::Static));
}

// Coming towards the sensor, the cyclist of B hides its own place in A: B saw none of those
// points empty. They are cut out all the same where the mover's motion carries them onto it,
// when the decision gave that motion weight (mutual, consistent both ways); a registration
// with none (onto what it chose alone) does not speak for points nobody saw.
TEST(Growth, TheMoversPlaceItHidesItselfIsCutOutWhenItsMotionIsWeighed) {
  PastATruck oncoming;
  for (int i : oncoming.cyclist) oncoming.evidenceA[static_cast<std::size_t>(i)] = Evidence::Occluded;
  oncoming.cut();
  ASSERT_EQ(oncoming.clusters.size(), 3u);
  EXPECT_EQ(oncoming.clusters[2].indices, oncoming.cyclist);
  EXPECT_NE(oncoming.clusters[2].reason.find("0 points the other frame saw through, " +
                                             std::to_string(oncoming.cyclist.size()) +
                                             " it could not see that the mover's motion carries onto it"),
            std::string::npos)
      << oncoming.clusters[2].reason;
  EXPECT_EQ(oncoming.clusters[0].indices, oncoming.truck);

  PastATruck alone;
  for (int i : alone.cyclist) alone.evidenceA[static_cast<std::size_t>(i)] = Evidence::Occluded;
  alone.clusters[1].cues[1] = cue("motion", 1, 0);  // tracked, not weighed
  alone.cut();
  EXPECT_EQ(alone.clusters.size(), 2u);
  for (std::uint8_t label : alone.a.labels) EXPECT_EQ(label, static_cast<std::uint8_t>(PointLabel::Static));
}

// A car driving away from the sensor at 11 m/s, seen as two faces 1.4 m apart: its rear bumper,
// removed as moving (registered 1.1 m on, a motion the decision weighed), and its rear window
// behind it, larger, registered in place onto whatever B holds there. B holds `windowInB`.
struct BehindABumper {
  Cloud a, b;
  std::vector<Cluster> clusters;
  FrameLabels labels;
  Indices finite;
  FrameSensors sensors;
  std::vector<ScanResolution> resolution{ScanResolution{}};
  explicit BehindABumper(float windowInB) {
    Cluster bumper, window;
    bumper.id = 0, window.id = 1;
    for (float y = -0.8f; y <= 0.8f; y += 0.1f) {
      for (float z = 0.2f; z <= 0.5f; z += 0.1f) {
        bumper.indices.push_back(static_cast<int>(a.size()));
        a.push_back(Point{10, y, z, 0});
      }
      for (float z = 0.6f; z <= 1.1f; z += 0.1f) {
        window.indices.push_back(static_cast<int>(a.size()));
        a.push_back(Point{11.4f, y, z, 0});
        b.push_back(Point{windowInB, y, z, 0});
      }
    }
    const std::vector<Evidence> occluded(a.size(), Evidence::Occluded);
    for (Cluster* c : {&bumper, &window}) describePoints(*c, a, occluded);
    bumper.dynamic = true;
    bumper.displacement = {1.1f, 0, 0};
    bumper.cues = {cue("vacated", 1, 1), cue("motion", 1, 0.96)};
    bumper.reason = "removed: evidence +1.92";
    window.cues = {cue("vacated", -1, 1), cue("motion", -1, 1)};
    window.reason = "kept: evidence -2.00";
    clusters = {bumper, window};
    labels.labels.assign(a.size(), static_cast<std::uint8_t>(PointLabel::Static));
    labels.cluster.assign(a.size(), -1);
    for (int i : bumper.indices)
      labels.labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(PointLabel::Dynamic);
    for (std::size_t i = 0; i < a.size(); ++i) finite.push_back(static_cast<int>(i));
  }
  void grow() {
    Indices all;
    for (std::size_t i = 0; i < b.size(); ++i) all.push_back(static_cast<int>(i));
    const PointIndex other(b, all);
    const Indices ground;
    const std::vector<Eigen::Vector4f> planes;
    growDynamicClusters(
        clusters, 0, clusters.size(),
        {a, sensors, ground, planes, finite, resolution, other, Eigen::Vector2f::Zero(), 0.3f, 0.1}, labels,
        0.5f, GrowthParams{});
  }
};

TEST(Growth, APartHeldInPlaceInAMoversShadowGoesWithItWhereItsMotionCarriesThePart) {
  BehindABumper carried(12.5f);  // B's window 1.1 m on: the bumper's motion carries it there
  carried.grow();
  const Cluster& window = carried.clusters[1];
  EXPECT_TRUE(window.dynamic);
  EXPECT_EQ(window.part_of, 0);
  EXPECT_NE(window.reason.find("part of the same object, carried by its motion (100% of its points on the "
                               "other frame's moved with it, 0% in place) (its own evidence: kept"),
            std::string::npos)
      << window.reason;
  for (int i : window.indices)
    EXPECT_EQ(carried.labels.labels[static_cast<std::size_t>(i)],
              static_cast<std::uint8_t>(PointLabel::Dynamic));

  BehindABumper stayed(11.4f);  // B holds it where A saw it: an object of its own behind the bumper
  stayed.grow();
  EXPECT_FALSE(stayed.clusters[1].dynamic);
  EXPECT_NE(
      stayed.clusters[1].reason.find("but not part of it: its own registration holds it in place, and its "
                                     "motion does not carry it (0% of its points on the other frame's moved "
                                     "with it, 100% in place)"),
      std::string::npos)
      << stayed.clusters[1].reason;

  BehindABumper unweighed(12.5f);  // the bumper's motion was given no weight: it carries nothing
  unweighed.clusters[0].cues[1] = cue("motion", 1, 0);
  unweighed.grow();
  EXPECT_FALSE(unweighed.clusters[1].dynamic);
  EXPECT_NE(unweighed.clusters[1].reason.find("its own registration holds it in place"), std::string::npos);
}
