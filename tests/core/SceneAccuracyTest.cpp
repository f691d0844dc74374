// The pipeline with default parameters, scored against ground truth on generated street
// scenes and on the real KITTI pair.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <vector>

#include "dor/core/Evaluation.hpp"
#include "dor/core/Inputs.hpp"
#include "dor/core/Kitti.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Report.hpp"
#include "dor/sim/Scenarios.hpp"
#include "dor/sim/SensorProfile.hpp"
#include "dor/sim/Sequence.hpp"

using namespace dor;

namespace {

const std::string kSequence = std::string(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00";

// A generated sequence's first two frames as a pair, B brought into A's frame by its poses.
FramePair firstPairOf(const sim::GeneratedSequence& seq) {
  FramePair pair;
  pair.a = seq.frames[0].frame;
  pair.b = seq.frames[1].frame;
  pair.b_to_a = seq.transformBToA(0, 1);
  return pair;
}

struct Scored {
  sim::GeneratedSequence sequence;
  FramePair pair;
  PipelineResult result;
  Evaluation eval;
};

Scored runScene(sim::SceneConfig::Motion motion, double gap, const PipelineParams& params = {},
                std::uint32_t seed = sim::SceneConfig{}.seed, int beams = 64) {
  sim::SceneConfig config;
  config.seed = seed;
  config.lidar.beams = beams;
  config.motion = motion;
  config.gap = gap;
  Scored s;
  s.sequence = sim::generateSequence(config);
  s.pair = firstPairOf(s.sequence);
  s.result = runPipeline(s.pair, params);
  s.eval = evaluate(s.result.a.labels, s.sequence.frames[0].labels, s.pair.a.cloud.get());
  return s;
}

// Share of an instance's points in A that the result keeps.
double keptShare(const Scored& s, std::uint32_t instance) {
  int total = 0, kept = 0;
  const auto& truth = s.sequence.frames[0].labels;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if ((truth[i] >> 16) != instance) continue;
    ++total;
    kept += s.result.a.labels[i] != static_cast<std::uint8_t>(PointLabel::Dynamic);
  }
  return total ? static_cast<double>(kept) / total : 1.0;
}

const sim::ObjectInfo& objectNamed(const sim::GeneratedSequence& seq, const std::string& name) {
  for (const auto& o : seq.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no object " + name);
}

// A matrix case's pair (A at 0, B `gap` later) run with the defaults: the share of the named
// object's points in A removed, and their number.
std::pair<double, int> removedInScenario(const std::string& scenario, std::uint32_t seed,
                                         const std::string& sensor, double gap, const std::string& object) {
  const auto seq = sim::generateScenario(scenario, seed, sim::sensorProfile(sensor), {0.0, gap});
  const FramePair pair = firstPairOf(seq);
  const auto result = runPipeline(pair, PipelineParams{});
  const std::uint32_t instance = objectNamed(seq, object).instance;
  int removed = 0, points = 0;
  for (std::size_t i = 0; i < seq.frames[0].labels.size(); ++i) {
    if (seq.frames[0].labels[i] >> 16 != instance) continue;
    removed += result.a.labels[i] == static_cast<std::uint8_t>(PointLabel::Dynamic);
    ++points;
  }
  return {points ? static_cast<double>(removed) / points : 0.0, points};
}

struct ObjectInScenario {
  const char* scenario;
  std::uint32_t seed;
  const char* object;
};

// Each object, of more than `minPoints` points in frame A, more than 90 % removed on a VLP-16 at
// a gap of 0.1 s.
void expectRemovedOnAVlp16AtATenthOfASecond(const std::vector<ObjectInScenario>& cases, int minPoints) {
  for (const ObjectInScenario& c : cases) {
    const auto [removed, points] = removedInScenario(c.scenario, c.seed, "vlp-16", 0.1, c.object);
    ASSERT_GT(points, minPoints) << c.scenario;
    EXPECT_GT(removed, 0.9) << c.scenario << " seed " << c.seed;
  }
}

}  // namespace

class GeneratedScenes : public ::testing::TestWithParam<std::tuple<sim::SceneConfig::Motion, double>> {};

TEST_P(GeneratedScenes, DefaultsKeepTheStaticSceneAndRemoveMovers) {
  const auto [motion, gap] = GetParam();
  const Scored s = runScene(motion, gap);
  std::cout << "SA " << s.eval.sa << " DA " << s.eval.da << " IoU " << s.eval.iou << "\n";
  EXPECT_GE(s.eval.sa, 99.8);
  EXPECT_GE(s.eval.da, 97.0);
  // The parked car that the truck hides in B stays.
  EXPECT_GE(keptShare(s, objectNamed(s.sequence, "parked-car-occluded").instance), 0.95);
}

INSTANTIATE_TEST_SUITE_P(StraightAndCurve, GeneratedScenes,
                         ::testing::Combine(::testing::Values(sim::SceneConfig::Motion::Straight,
                                                              sim::SceneConfig::Motion::Curve),
                                            ::testing::Values(0.1, 0.3)));

// The defaults are not tuned to one noise draw: other seeds of the same street score alike.
TEST(GeneratedScenes, OtherSeedsScoreAlike) {
  for (std::uint32_t seed : {2u, 3u, 4u})
    for (auto motion : {sim::SceneConfig::Motion::Straight, sim::SceneConfig::Motion::Curve}) {
      const Scored s = runScene(motion, 0.1, {}, seed);
      // 99.88 on seed 2 curved: a 25-point pole registered 20 cm off, and two clusters in its shadow.
      EXPECT_GE(s.eval.sa, 99.85) << "seed " << seed;
      EXPECT_GE(s.eval.da, 95.0) << "seed " << seed;
    }
}

// Another sensor needs only its resolution told: a 16-beam LiDAR has 2 degrees between lines.
TEST(GeneratedScenes, A16BeamSensorWithItsLineSpacingKeepsTheStaticScene) {
  PipelineParams p;
  p.change.visibility.image_elevation_deg = 2.0;
  const Scored s = runScene(sim::SceneConfig::Motion::Straight, 0.1, p, sim::SceneConfig{}.seed, 16);
  std::cout << "16 beams: SA " << s.eval.sa << " DA " << s.eval.da << "\n";
  // 99.77 (99.93 before) since a held cluster is cut along each line where the lines are farther
  // apart than cluster.tolerance: a parked car's top line 12 m away, which B's rays pass just over,
  // looks vacated, and 43 of its points are cut out and removed.
  EXPECT_GE(s.eval.sa, 99.75);
  // 81 (85 before) since a cluster in a removed one's shadow that its own registration holds in
  // place, three scan lines tall or more, is no longer taken along: on 16 beams some parts cut
  // off a mover look still.
  EXPECT_GE(s.eval.da, 80.0);
}

TEST(GeneratedScenes, VisibilityAndTrackingBeatThePaperFaithfulSetting) {
  PipelineParams paper;
  paper.change.visibility.enabled = false;
  paper.decision.motion.enabled = false;
  paper.decision.growth.enabled = false;
  const Scored faithful = runScene(sim::SceneConfig::Motion::Straight, 0.1, paper);
  const Scored ours = runScene(sim::SceneConfig::Motion::Straight, 0.1);
  EXPECT_GT(ours.eval.da, faithful.eval.da + 30);
  EXPECT_GE(ours.eval.sa, faithful.eval.sa - 0.1);
}

// A car passing 0.1-0.3 m from parked cars, and one 0.3-0.7 m from a hedge: one cluster each with
// what they pass at cluster.tolerance, cut apart where the parts disagree.
TEST(GeneratedScenes, MoversTouchingParkedCarsOrAHedgeAreCutOutOfTheirCluster) {
  for (const char* scenario : {"parked-beside-movers", "mover-beside-hedge"}) {
    const auto seq = sim::generateScenario(scenario, 1, sim::sensorProfile("hdl-64e"), {0.0, 0.1});
    const FramePair pair = firstPairOf(seq);
    PipelineParams whole;
    whole.cluster.split_tolerance = 0;
    const auto unsplit = runPipeline(pair, whole);
    const auto split = runPipeline(pair, PipelineParams{});
    const auto before = evaluate(unsplit.a.labels, seq.frames[0].labels, pair.a.cloud.get());
    const auto after = evaluate(split.a.labels, seq.frames[0].labels, pair.a.cloud.get());
    EXPECT_LT(before.da, 50) << scenario;
    EXPECT_GT(after.da, 80) << scenario;
    EXPECT_GT(after.sa, 99.5) << scenario;
    // The cut names itself in the reasons of the parts.
    const bool named = std::any_of(split.clusters.begin(), split.clusters.end(), [](const Cluster& c) {
      return c.dynamic && c.reason.rfind("split from a cluster of", 0) == 0;
    });
    EXPECT_TRUE(named) << scenario;
  }
}

// A truck overtaking 2.3 m to the right of a VLP-32C fills a wide band of its dense horizontal
// beams (taken for the ground plane once), its side slides along itself (one way registers no
// shift), and it hides parked cars (once taken along in its shadow).
TEST(GeneratedScenes, ATruckAlongsideIsRemovedAndTheParkedCarsItHidesAreKept) {
  // At 0.5 s the truck of B stands beside the parked car it hid in A, whose centroid is the
  // nearest: the two chose each other, and the truck of A, 5.5 m back, was left without its
  // partner (the truck 0 % removed and the car 100 % before).
  for (const auto& [sensor, gap] : {std::pair{"vlp-32c", 0.1}, std::pair{"hdl-64e", 0.5}}) {
    SCOPED_TRACE(std::string(sensor) + ", " + std::to_string(gap) + " s");
    const auto seq = sim::generateScenario("truck-hiding-parked", 2, sim::sensorProfile(sensor), {0.0, gap});
    const FramePair pair = firstPairOf(seq);
    const auto result = runPipeline(pair, PipelineParams{});
    std::map<std::string, std::pair<int, int>> removed;  // name -> (removed, points)
    for (std::size_t i = 0; i < seq.frames[0].labels.size(); ++i)
      for (const auto& o : seq.objects)
        if (o.instance == seq.frames[0].labels[i] >> 16) {
          auto& [gone, points] = removed[o.name];
          gone += result.a.labels[i] == static_cast<std::uint8_t>(PointLabel::Dynamic);
          ++points;
        }
    const auto share = [&](const std::string& name) {
      const auto [gone, points] = removed.at(name);
      return static_cast<double>(gone) / points;
    };
    EXPECT_GT(share("truck-overtaking"), 0.95);  // 0 before
    for (const auto& [name, counts] : removed) {
      if (name.rfind("parked-", 0) != 0) continue;
      EXPECT_LT(share(name), 0.02) << name;
    }
    const auto eval = evaluate(result.a.labels, seq.frames[0].labels, pair.a.cloud.get());
    EXPECT_GT(eval.sa, 99.5);
  }
}

// At 0.5 s the truck overtaking a parked car stands beside where the car is in A: the car's part
// registered onto it, 6 m/s, and where it arrived nothing stood in A, but none of the 818 places
// it left was seen empty in B, where the car still stands (all its 5,900 points removed before).
TEST(GeneratedScenes, AParkedCarPairedWithTheTruckPassingItIsKeptByThePlacesItLeft) {
  const auto [removed, points] =
      removedInScenario("truck-hiding-parked", 3, "hdl-64e", 0.5, "parked-right-1");
  ASSERT_GT(points, 5000);
  EXPECT_LT(removed, 0.02);
}

// On a VLP-16 (rows 2 deg apart) a cyclist 10 m away moves 0.4 to 0.5 m in 0.1 s, little more
// than the visibility margin: the other frame's return on the ray through the strip it left is
// the cyclist itself. That strip, matched along the ray with no point within the match tolerance,
// no longer counts as seen still.
TEST(GeneratedScenes, ASparseSensorsCyclistIsRemovedAtATenthOfASecond) {
  // 0 removed while the strip counted as still.
  expectRemovedOnAVlp16AtATenthOfASecond(
      {{"ego-standing", 2, "cyclist"}, {"ego-slow", 1, "cyclist"}, {"cyclists", 3, "cyclist-ahead"}}, 40);
}

// On a VLP-16 a car 23 m ahead, driving away at 10 m/s, shows two lines 0.9 m apart (bumper and
// rear window). In the other frame the beam below a line of A's lands on the car's new place,
// about as far from the sensor as A's line: counted, it made A's line "seen there" from a ray
// 0.8 m below it. Only returns whose rays pass within the match tolerance count, and A's place
// is seen through.
TEST(GeneratedScenes, ASparseSensorsCarAheadIsSeenGoneFromItsPlace) {
  // 0 removed with the next beam counted.
  expectRemovedOnAVlp16AtATenthOfASecond(
      {{"ego-slow", 3, "car-ahead"}, {"ego-standing", 2, "car-ahead"}, {"ego-turning", 3, "car-leaving"}},
      30);
}

// A cyclist crossing 27 m ahead, seen from its side, rides 0.35 m along itself in 0.1 s: its own
// points cannot show that motion (aperture), only the places it left and where it arrived. At
// the match tolerance (0.3 m) it left one place, too few to count; beyond two samples (8 cm
// there) it left a strip the other frame sees through.
TEST(GeneratedScenes, ACrossingCyclistSeenFromItsSideIsConfirmedByTheStripItLeftAtATenthOfASecond) {
  for (const auto& [sensor, seed] :
       {std::pair<const char*, std::uint32_t>{"hdl-64e", 2}, {"hdl-64e", 3}, {"os1-128", 2}}) {
    const auto [removed, points] = removedInScenario("cyclists", seed, sensor, 0.1, "cyclist-crossing");
    ASSERT_GT(points, 50) << sensor << " seed " << seed;
    EXPECT_GT(removed, 0.9) << sensor << " seed " << seed;  // 0 with the places left at the tolerance
  }
}

// Walkers two abreast 1.2 m apart move 0.36 m in 0.3 s, little more than the match tolerance:
// of the places a pair left and where it arrived, 24 of 54 hold in the other frame a point of
// the same pair a little short of where the registration put it. Such a point, nearer the moved
// pair than the place, is the walker itself and no sign it stayed; counted as seen still, it kept
// the pair.
TEST(GeneratedScenes, AWalkersPlaceSeenFilledByTheWalkerItselfIsNoSignItStayed) {
  for (const char* walker : {"walker-3", "walker-5"}) {
    const auto [removed, points] = removedInScenario("pedestrian-group", 3, "vlp-32c-dual", 0.3, walker);
    ASSERT_GT(points, 50) << walker;
    EXPECT_GT(removed, 0.9) << walker;  // 0 while those places counted as seen still
  }
}

// On an OS1-128, 0.5 s apart, a lamp post 43 m away and a building 62 m away are sparse in B:
// the outlier filter drops all 29 of the post's points there and 277 of the building's. An image
// of B's inliers alone had nothing on their rays, so A's post and building looked seen through and
// were removed; the rays stopped there all the same.
TEST(GeneratedScenes, WhatTheOutlierFilterDroppedInOneFrameIsNotSeenThroughFromTheOther) {
  for (const char* object : {"lamp-post-4", "building-19"}) {
    const auto [removed, points] = removedInScenario("leading-slower", 3, "os1-128", 0.5, object);
    ASSERT_GT(points, 40) << object;
    EXPECT_LT(removed, 0.05) << object;  // 0.96 and 0.32 while B's outliers were left out of its image
  }
}

// A VLP-32C passing a building 0.5 s apart: one line hits its canopy, 15 m away. Seen from B, 4 m
// on, the nearest beams pass 10-20 cm above and below that line and see the wall behind it. Seen
// through, 245 of A's canopy points looked vacated, and the canopy line, registered 4.4 m along
// itself, was removed. Beside a surface narrower than a row, those rays passed it by.
TEST(GeneratedScenes, ACanopyThatOneLineHitsIsNotSeenThroughByTheOtherFramesBeamsBesideIt) {
  const auto [removed, points] = removedInScenario("mover-beside-wall", 1, "vlp-32c", 0.5, "building-26");
  ASSERT_GT(points, 5000);
  EXPECT_LT(removed * points, 10);  // 245 points while those rays counted as seen through
}

// A car squeezing 0.3 m past a parked car 12 m from a VLP-16, 0.5 s apart: its lines are 0.42 m
// apart there, no nearer than cluster.tolerance, so that no cut across them could part the two;
// none of the car was removed in A. Cut along each line at 1.5 azimuth samples, it is.
TEST(GeneratedScenes, OnASparseScannerAMoverIsCutOutOfAHeldClusterAlongEachLine) {
  for (const std::uint32_t seed : {1u, 3u}) {
    const auto [removed, points] =
        removedInScenario("parked-beside-movers", seed, "vlp-16", 0.5, "car-squeezing");
    ASSERT_GT(points, 100) << seed;
    EXPECT_GT(removed, 0.8) << seed;  // 0 without the cut
    const auto [parkedRemoved, parkedPoints] =
        removedInScenario("parked-beside-movers", seed, "vlp-16", 0.5, "parked-right-2");
    ASSERT_GT(parkedPoints, 100) << seed;
    EXPECT_LT(parkedRemoved, 0.05) << seed;
  }
}

// A car 11 m ahead of the dual rig, 0.55 m farther on in B: its bumper and its rear window are two
// clusters 0.6 m apart (the top of its body between them too grazing for the rig's lines), each
// tracked with the car's motion. B's bumper fills the places low on A's rear window; counted as
// seen still, they halved the window's swept places seen empty and kept it. They are filled by a
// part that moves with it.
TEST(GeneratedScenes, APlaceFilledByAnotherPartOfTheSameCarIsNoSignItStayed) {
  const auto [removed, points] = removedInScenario("leading-slower", 1, "vlp-32c-dual", 0.1, "leader");
  ASSERT_GT(points, 500);
  EXPECT_GT(removed, 0.9);  // 0.38 while those places counted as seen still
}

// A car passing a parked one, 3.8 m on in 0.5 s, chose the parked car of A for its partner; the
// parked car, tracked in place onto what B shows of it past the passing car, registered onto the
// passing car with a shift aligning 75 % of it and took that partner. A shift onto another
// cluster must beat staying put by tracking.min_gain as a shift onto the same one must.
TEST(GeneratedScenes, AParkedCarIsNotPairedWithTheCarPassingItForASlightlyBetterFit) {
  for (const char* sensor : {"vlp-32c", "vlp-32c-dual"}) {
    const auto [removed, points] = removedInScenario("passing", 2, sensor, 0.5, "parked-car-13");
    ASSERT_GT(points, 500) << sensor;
    EXPECT_LT(removed, 0.05) << sensor;  // 1 while it took the passing car for its partner
  }
}

// A cyclist riding 0.16 m from a parked truck is one cluster with it in both frames (6,500
// points, 297 the cyclist's): the whole registers in place, and its parts cut at 0.2 m do not
// separate the two. Cut at the sample spacing, the pieces holding places the other frame saw
// through are the cyclist's; registered on their own, they are seen moving and are removed,
// saying why, while the truck is kept.
// A mover one cluster in A with a still object: at least `minShare` of the mover's points in A
// are removed, every cluster holding them cut out by `rule` and saying `said`, and of the still
// object's no more than a tenth of that (points along the seam). By default, the whole registered
// in place (one cluster in both frames), the cut is the split by vacated places. With
// `asTheMatrixDraws`, B is drawn among frames at the matrix's gaps, as `dor matrix` runs it (each
// frame's noise and dropout differ from a pair drawn alone).
void expectCutOut(const std::string& sensor, const std::string& scenario, std::uint32_t seed, double gap,
                  const std::string& mover, const std::string& still, double minShare,
                  const std::string& rule = "split by vacated places",
                  const std::string& said = "held in place", bool asTheMatrixDraws = false) {
  std::vector<double> times = {0.0, gap};
  if (asTheMatrixDraws) times = {0.0, 0.1, 0.3, 0.5};
  const auto seq = sim::generateScenario(scenario, seed, sim::sensorProfile(sensor), times);
  const auto b = static_cast<int>(std::find(times.begin(), times.end(), gap) - times.begin());
  ASSERT_LT(b, static_cast<int>(times.size()));
  FramePair pair;
  pair.a = seq.frames[0].frame;
  pair.b = seq.frames[static_cast<std::size_t>(b)].frame;
  pair.b_to_a = seq.transformBToA(0, b);
  const auto result = runPipeline(pair, PipelineParams{});
  const std::uint32_t moverInstance = objectNamed(seq, mover).instance;
  const std::uint32_t stillInstance = objectNamed(seq, still).instance;
  int moverRemoved = 0, moverPoints = 0, stillRemoved = 0, stillPoints = 0;
  std::set<int> cutOut;
  for (std::size_t i = 0; i < seq.frames[0].labels.size(); ++i) {
    const std::uint32_t instance = seq.frames[0].labels[i] >> 16;
    const bool removed = result.a.labels[i] == static_cast<std::uint8_t>(PointLabel::Dynamic);
    if (instance == moverInstance) {
      moverRemoved += removed;
      ++moverPoints;
      if (removed) cutOut.insert(result.a.cluster[i]);
    } else if (instance == stillInstance) {
      stillRemoved += removed;
      ++stillPoints;
    }
  }
  ASSERT_GT(moverPoints, 200);
  ASSERT_GT(stillPoints, moverPoints / 2);
  EXPECT_GT(static_cast<double>(moverRemoved) / moverPoints, minShare);
  EXPECT_LT(stillRemoved, moverRemoved / 10) << "at the seam";
  ASSERT_FALSE(cutOut.empty());
  for (int id : cutOut) {
    const auto& c = result.clusters[static_cast<std::size_t>(id)];
    EXPECT_NE(c.reason.find(said), std::string::npos) << c.reason;
    EXPECT_NE(c.rule.find(rule), std::string::npos) << c.rule;
  }
}

TEST(GeneratedScenes, AMoverTouchingALargerStillObjectIsCutOutWhereTheOtherFrameSawThroughIt) {
  // A cyclist riding 0.16 m from a parked truck: none of it removed when judged with the truck.
  expectCutOut("hdl-64e", "ego-fast", 2, 0.1, "cyclist", "parked-truck-1", 0.4);
}

TEST(GeneratedScenes, AMoverIsCutOutAtTheSpacingOfARigsLinesTogether) {
  // A cyclist beside a parked car 10 m from the dual rig: none of it removed in A when cut only
  // at the split tolerance, 86 % at 1.5 line spacings of one sensor (0.21 m), 92 % at those of
  // both sensors' lines, which interleave on it (0.11 m); 89 % since 6 points of it narrower than
  // a row, which B's rays pass beside, are not seen through.
  expectCutOut("vlp-32c-dual", "cyclists", 1, 0.5, "cyclist-ahead", "parked-car-14", 0.87);
  // A car squeezing 0.1-0.3 m past a parked car 12 m out: one sensor's 0.22 m cut kept the two in
  // one piece, and none of the car was removed in A.
  expectCutOut("vlp-32c-dual", "parked-beside-movers", 5, 0.3, "car-squeezing", "parked-right-2", 0.75);
}

TEST(GeneratedScenes, AMoverCutOutOfAHeldClusterTakesItsSmallMostlyVacatedPieces) {
  // A car squeezing past a parked car, cut at 0.11 m into two large pieces and many small ones:
  // 77 % removed in A when only pieces holding tracking.min_points vacated places were cut out.
  expectCutOut("hdl-64e", "parked-beside-movers", 5, 0.3, "car-squeezing", "parked-right-2", 0.8);
}

TEST(GeneratedScenes, AMoverCutOutOfAHeldClusterIsRegisteredOntoItselfWhereTheOtherFrameClusteredItApart) {
  // The cyclist beside the parked truck 0.5 s on: in B it rode 1.3 m on, clear of the truck, and
  // is a cluster of its own. Registered onto the truck, A's partner, its vacated pieces showed no
  // motion: none of it was removed in A.
  expectCutOut("hdl-64e", "ego-fast", 2, 0.5, "cyclist", "parked-truck-1", 0.85, "split by vacated places",
               "the other frame's mover clustered apart", /*asTheMatrixDraws=*/true);
}

TEST(GeneratedScenes, AnOncomingCarIsCutOutOfAParkedCarWhereItsMotionCarriesItUnseen) {
  // A car coming towards the dual rig at 6.9 m/s, 0.1-0.3 m past a parked car: one cluster with it
  // in A. What it left, B saw mostly behind the car itself, 0.7 m nearer: 18 of its points in A
  // vacated, and none of it removed there. B's car, split from the parked car and removed,
  // registered onto it both ways.
  expectCutOut("vlp-32c-dual", "parked-beside-movers", 3, 0.1, "car-oncoming-squeezing", "parked-left-2", 0.5,
               "the place a mover left", "could not see that the mover's motion carries onto it");
}

TEST(GeneratedScenes, AMoverIsCutOutOfAHeldClusterEvenWhereItIsMostOfIt) {
  // The same car 0.5 s on: its vacated pieces hold more than half the cluster (49 % of its points
  // vacated, kept as a whole); 77 % removed when a cut had to leave the larger part behind.
  expectCutOut("hdl-64e", "parked-beside-movers", 5, 0.5, "car-squeezing", "parked-right-2", 0.85);
}

TEST(GeneratedScenes, ASliceRegisteredOntoAnotherObjectDoesNotCutAVehicleApart) {
  // An oncoming truck clustered in parts: a 24-point slice of it, registered onto a lamp post at
  // 33 m/s (a motion given no weight), was the mover by whose motion the truck's side stayed
  // behind: 5 % of the truck removed in A.
  const auto [removed, points] =
      removedInScenario("truck-hiding-parked", 5, "hdl-64e", 0.3, "truck-oncoming");
  ASSERT_GT(points, 1500);
  EXPECT_GT(removed, 0.9);
}

TEST(GeneratedScenes, APartStaysBehindAVehicleOnlyWhereNoneOfItsMovingPartsCarriesIt) {
  // A car passing 3 m from a VLP-32C, its side sliding along itself, clustered in parts whose
  // registrations differ by 20 cm across its side: by one of them the rest of the side stayed
  // behind, though another carried it as well as staying put: 58 % of the car removed in A.
  const auto [removed, points] = removedInScenario("passing", 3, "vlp-32c", 0.1, "car-passed");
  ASSERT_GT(points, 1000);
  EXPECT_GT(removed, 0.95);
}

// A mover in one cluster with a parked car in the parked-beside-movers scene: more than
// `minShare` of its points in A are removed, and the cluster is split by motion into a removed
// part and a kept one.
void expectSplitByMotion(std::uint32_t seed, double gap, const std::string& mover, int minPoints,
                         double minShare) {
  const auto seq =
      sim::generateScenario("parked-beside-movers", seed, sim::sensorProfile("hdl-64e"), {0.0, gap});
  const FramePair pair = firstPairOf(seq);
  const auto result = runPipeline(pair, PipelineParams{});
  const std::uint32_t car = objectNamed(seq, mover).instance;
  int removed = 0, points = 0;
  for (std::size_t i = 0; i < seq.frames[0].labels.size(); ++i) {
    if (seq.frames[0].labels[i] >> 16 != car) continue;
    removed += result.a.labels[i] == static_cast<std::uint8_t>(PointLabel::Dynamic);
    ++points;
  }
  ASSERT_GT(points, minPoints);
  EXPECT_GT(static_cast<double>(removed) / points, minShare);
  int splitRemoved = 0, splitKept = 0;
  for (const auto& c : result.clusters) {
    if (c.reason.find("its registration carries onto its partner") == std::string::npos) continue;
    (c.dynamic ? splitRemoved : splitKept)++;
    EXPECT_EQ(c.rule.rfind("split by motion", 0), 0u) << c.rule;
  }
  EXPECT_GE(splitRemoved, 1);
  EXPECT_GE(splitKept, 1);
}

TEST(GeneratedScenes, AMoverTouchingAParkedCarIsSplitFromItByItsMotion) {
  expectSplitByMotion(102, 0.5, "car-squeezing", 500, 0.7);  // 0 when judged with the parked car
}

TEST(GeneratedScenes, AMoverMergedWithTheSameParkedCarInBothFramesIsSplitByItsMotion) {
  // The oncoming car's partner holds the parked car too: 0 removed when what stays was looked for
  // only outside the partner. 0 as well when parts are tracked from 16 points (as clusters are,
  // change.tracking.min_points): a 17-point part of the parked car registers onto the moving car
  // beside it, and the cluster is judged in its parts, none of the car's seen moving.
  expectSplitByMotion(4, 0.3, "car-oncoming-squeezing", 200, 0.8);
}

// A car following a dual VLP-32C rig shows two faces 1.4 m apart (bumper and windscreen), each a
// cluster; it gains 3.3 m in 0.3 s, so the nearest face of the other frame is the other one.
TEST(GeneratedScenes, AFollowersFacesAreEachTrackedOntoThemselves) {
  const auto [removed, points] = removedInScenario("following", 2, "vlp-32c-dual", 0.3, "follower");
  ASSERT_GT(points, 100);
  EXPECT_GT(removed, 0.95);  // 0.475 when faces could rise onto each other
}

// The same car 0.1 s on: it gains 1.1 m, as far as its windscreen is from the rear of its roof,
// so the windscreen's cluster of A registers in place onto that rear piece of B. It lies in the
// shadow of the removed bumper, as large as it, and the bumper's motion carries it onto B's
// points where staying put does not.
TEST(GeneratedScenes, APartInAMoversShadowIsCarriedByItsMotionThoughItsOwnHoldsItInPlace) {
  const auto seq = sim::generateScenario("following", 2, sim::sensorProfile("vlp-32c-dual"), {0.0, 0.1});
  const FramePair pair = firstPairOf(seq);
  const auto result = runPipeline(pair, PipelineParams{});
  const std::uint32_t follower = objectNamed(seq, "follower").instance;
  int removed = 0, points = 0;
  for (std::size_t i = 0; i < seq.frames[0].labels.size(); ++i) {
    if (seq.frames[0].labels[i] >> 16 != follower) continue;
    removed += result.a.labels[i] == static_cast<std::uint8_t>(PointLabel::Dynamic);
    ++points;
  }
  ASSERT_GT(points, 500);
  EXPECT_GT(static_cast<double>(removed) / points, 0.95);  // 0.475 when held in place
  const auto carried = std::find_if(result.clusters.begin(), result.clusters.end(), [](const Cluster& c) {
    return c.frame == 0 && c.reason.find("carried by its motion") != std::string::npos;
  });
  ASSERT_NE(carried, result.clusters.end());
  EXPECT_TRUE(carried->dynamic);
  EXPECT_EQ(carried->rule, "in the shadow of a removed cluster");
  EXPECT_NE(carried->reason.find("tracked 0.0 m/s"), std::string::npos) << carried->reason;
}

TEST(GeneratedScenes, ClustersCarryEvidenceAndSpeed) {
  const Scored s = runScene(sim::SceneConfig::Motion::Straight, 0.1);
  int fast = 0, stationary = 0;
  for (const auto& c : s.result.clusters) {
    EXPECT_EQ(c.observed + c.occluded + c.unobserved <= static_cast<int>(c.indices.size()), true);
    fast += c.dynamic && c.motion == MotionClass::FastMoving;
    stationary += !c.dynamic && c.motion == MotionClass::Stationary;
  }
  EXPECT_GE(fast, 1);         // the 15 m/s cars
  EXPECT_GE(stationary, 20);  // parked cars, poles, trees
}

TEST(GeneratedScenes, PedestriansAreTrackedAsSlowMovers) {
  const Scored s = runScene(sim::SceneConfig::Motion::Straight, 0.1);
  for (const char* name : {"pedestrian-sidewalk", "pedestrian-crossing"}) {
    const std::uint32_t instance = objectNamed(s.sequence, name).instance;
    EXPECT_LE(keptShare(s, instance), 0.1) << name;
    // Its cluster in A: the one holding most of its points.
    std::map<int, int> votes;
    const auto& truth = s.sequence.frames[0].labels;
    for (std::size_t i = 0; i < truth.size(); ++i)
      if ((truth[i] >> 16) == instance && s.result.a.cluster[i] >= 0) ++votes[s.result.a.cluster[i]];
    ASSERT_FALSE(votes.empty()) << name;
    const int id = std::max_element(votes.begin(), votes.end(), [](auto& x, auto& y) {
                     return x.second < y.second;
                   })->first;
    const auto& c = *std::find_if(s.result.clusters.begin(), s.result.clusters.end(),
                                  [&](const Cluster& k) { return k.id == id; });
    EXPECT_EQ(c.motion, MotionClass::SlowMoving) << name << ": " << c.reason;
    EXPECT_NEAR(c.speed, 1.35, 0.4) << name;  // they walk at 1.4 and 1.3 m/s
  }
}

TEST(GeneratedScenes, AnOffTransformIsCorrectedFromTheStaticBackground) {
  Scored s = runScene(sim::SceneConfig::Motion::Straight, 0.1);
  EXPECT_LT(s.result.background_shift.norm(), 0.03);
  EXPECT_TRUE(s.result.transform_correction.isIdentity());
  for (const auto& w : s.result.warnings) EXPECT_EQ(w.find("off"), std::string::npos) << w;
  // 30 cm of error in the B-to-A transform: every static cluster appears to move by it.
  s.pair.b_to_a(0, 3) += 0.3;
  const PipelineResult corrected = runPipeline(s.pair, {});
  EXPECT_NEAR(corrected.transform_correction(0, 3), -0.3, 0.05);  // B is brought 30 cm back along x
  EXPECT_NEAR(corrected.transform_correction(1, 3), 0, 0.05);
  EXPECT_LT(corrected.background_shift.norm(), 0.05);
  EXPECT_TRUE(std::any_of(corrected.warnings.begin(), corrected.warnings.end(),
                          [](const std::string& w) { return w.find("corrected") != std::string::npos; }));
  const Evaluation e = evaluate(corrected.a.labels, s.sequence.frames[0].labels, s.pair.a.cloud.get());
  std::cout << "30 cm off, corrected: SA " << e.sa << " DA " << e.da << "\n";
  EXPECT_GE(e.sa, 99.8);
  EXPECT_GE(e.da, 95.0);

  // Without the correction the error is measured and warned about, and the static scene survives
  // (the vacated evidence, taken through the erring transform, counts less).
  PipelineParams uncorrected;
  uncorrected.change.tracking.correct_transform = false;
  const PipelineResult off = runPipeline(s.pair, uncorrected);
  EXPECT_NEAR(off.background_shift.x(), 0.3, 0.05);  // B lands 30 cm further along x
  EXPECT_NEAR(off.background_shift.y(), 0, 0.05);
  const Evaluation o = evaluate(off.a.labels, s.sequence.frames[0].labels, s.pair.a.cloud.get());
  std::cout << "30 cm off, uncorrected: SA " << o.sa << " DA " << o.da << "\n";
  EXPECT_GE(o.sa, 99.5);
  EXPECT_TRUE(std::any_of(off.warnings.begin(), off.warnings.end(),
                          [](const std::string& w) { return w.find("looks off") != std::string::npos; }));
}

// An error of the transform in height and tilt (a pose's z and pitch drift most), which the
// tracked clusters' motion in the ground plane cannot show: the ground both frames saw does.
TEST(GeneratedScenes, ATransformOffInHeightAndTiltIsCorrectedFromTheGround) {
  Scored s = runScene(sim::SceneConfig::Motion::Straight, 0.1);
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  error.translation() = Eigen::Vector3d(0, 0, 0.2);
  error.linear() = Eigen::AngleAxisd(0.3 * M_PI / 180, Eigen::Vector3d(0.8, 0.6, 0)).matrix();
  const Eigen::Matrix4d truth = s.pair.b_to_a;
  s.pair.b_to_a = error.matrix() * truth;
  const PipelineResult corrected = runPipeline(s.pair, {});
  // What is left of the error at a point on the road 20 m away, in every direction.
  for (const Eigen::Vector4d& p : {Eigen::Vector4d(20, 0, -1.7, 1), Eigen::Vector4d(0, 20, -1.7, 1),
                                   Eigen::Vector4d(-20, 0, -1.7, 1), Eigen::Vector4d(0, -20, -1.7, 1)}) {
    EXPECT_GT((error.matrix() * p - p).norm(), 0.1);
    EXPECT_LT((corrected.b_to_a * truth.inverse() * p - p).norm(), 0.03) << p.transpose();
  }
  EXPECT_TRUE(std::any_of(corrected.warnings.begin(), corrected.warnings.end(),
                          [](const std::string& w) { return w.find("cm up") != std::string::npos; }));
  const Evaluation e = evaluate(corrected.a.labels, s.sequence.frames[0].labels, s.pair.a.cloud.get());
  std::cout << "20 cm up and 0.3 deg tilted, corrected: SA " << e.sa << " DA " << e.da << "\n";
  EXPECT_GE(e.sa, 99.8);
  EXPECT_GE(e.da, 95.0);
}

TEST(GeneratedScenes, AHandKeptObjectGivesItsWheelsBackToTheGround) {
  Scored s = runScene(sim::SceneConfig::Motion::Straight, 0.1);
  const auto grown = std::find_if(s.result.clusters.begin(), s.result.clusters.end(), [](const Cluster& c) {
    return c.dynamic && c.frame == 0 &&
           std::any_of(c.taken_along.begin(), c.taken_along.end(),
                       [](const auto& t) { return t.second == PointLabel::Ground; });
  });
  ASSERT_NE(grown, s.result.clusters.end()) << "no removed object took ground points along";
  const Cluster c = *grown;
  overrideClusterDecision(s.result, c.id, false);
  for (int i : c.indices)
    EXPECT_EQ(s.result.a.labels[static_cast<std::size_t>(i)], static_cast<std::uint8_t>(PointLabel::Static));
  for (const auto& [i, before] : c.taken_along)
    EXPECT_EQ(s.result.a.labels[static_cast<std::size_t>(i)], static_cast<std::uint8_t>(before));
  overrideClusterDecision(s.result, c.id, true);
  for (const auto& [i, before] : c.taken_along)
    EXPECT_EQ(s.result.a.labels[static_cast<std::size_t>(i)], static_cast<std::uint8_t>(PointLabel::Dynamic));
}

TEST(GeneratedScenes, PartsTakenInAShadowFollowTheirObjectsHandDecision) {
  Scored s = runScene(sim::SceneConfig::Motion::Straight, 0.1);
  const auto part = std::find_if(s.result.clusters.begin(), s.result.clusters.end(),
                                 [](const Cluster& c) { return c.frame == 0 && c.part_of >= 0; });
  ASSERT_NE(part, s.result.clusters.end()) << "no cluster was taken in a shadow";
  const Cluster taken = *part;
  EXPECT_TRUE(taken.dynamic);
  overrideClusterDecision(s.result, taken.part_of, false);
  for (int i : taken.indices)
    EXPECT_EQ(s.result.a.labels[static_cast<std::size_t>(i)], static_cast<std::uint8_t>(PointLabel::Static));
  overrideClusterDecision(s.result, taken.part_of, true);
  for (int i : taken.indices)
    EXPECT_EQ(s.result.a.labels[static_cast<std::size_t>(i)], static_cast<std::uint8_t>(PointLabel::Dynamic));
}

TEST(KittiAccuracy, Pair01WithPosesKeepsEveryParkedCar) {
  if (!std::filesystem::exists(kSequence)) GTEST_SKIP() << "no KITTI data at " << kSequence;
  InputSpec spec;
  spec.kitti = kSequence;
  const auto pair = loadFramePair(spec);
  const auto result = runPipeline(pair, PipelineParams{});
  const auto truth = readSemanticKittiLabels(kSequence + "/labels/000000.label");
  const auto e = evaluate(result.a.labels, truth, pair.a.cloud.get());
  EXPECT_GE(e.sa, 99.7);
  EXPECT_GE(e.da, 95.0);
  EXPECT_GE(e.iou, 60.0);
  std::map<std::uint32_t, std::pair<int, int>> cars;  // instance -> (points, kept)
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if ((truth[i] & 0xFFFF) != 10) continue;
    auto& [points, kept] = cars[truth[i] >> 16];
    ++points;
    kept += result.a.labels[i] != static_cast<std::uint8_t>(PointLabel::Dynamic);
  }
  EXPECT_GE(cars.size(), 10u);
  for (const auto& [instance, counts] : cars)
    EXPECT_GE(counts.second, 0.95 * counts.first) << "parked car instance " << instance;
}

TEST(KittiAccuracy, Pair01ByRegistrationAndPair02) {
  if (!std::filesystem::exists(kSequence)) GTEST_SKIP() << "no KITTI data at " << kSequence;
  const auto truth = readSemanticKittiLabels(kSequence + "/labels/000000.label");
  const auto sequence = openKittiSequence(kSequence);
  // No pose given: B is registered to A.
  InputSpec files;
  files.a = sequence.scanPath(0);
  files.b = sequence.scanPath(1);
  const auto registered = loadFramePair(files);
  EXPECT_TRUE(registered.transform.registered);
  const auto r = runPipeline(registered, PipelineParams{});
  const auto e = evaluate(r.a.labels, truth, registered.a.cloud.get());
  EXPECT_GE(e.sa, 99.5);
  EXPECT_GE(e.da, 80.0);  // what slides along itself (the truck) must now beat twice the error
  // Twice the gap, ground-truth poses.
  InputSpec wide;
  wide.kitti = kSequence;
  wide.index_b = 2;
  const auto pair02 = loadFramePair(wide);
  const auto r02 = runPipeline(pair02, PipelineParams{});
  const auto e02 = evaluate(r02.a.labels, truth, pair02.a.cloud.get());
  EXPECT_GE(e02.sa, 99.5);
  EXPECT_GE(e02.da, 90.0);
}

// A rig of two sensors stacked half a metre apart, merged into one cloud: judged from one point
// between them, surfaces near the rig look seen through along rays no sensor cast; judged from
// each point's own sensor (a range image per sensor), they are kept, the movers still removed.
TEST(GeneratedScenes, ARigIsJudgedFromEachPointsOwnSensor) {
  const auto seq =
      sim::generateScenario("mover-beside-wall", 3, sim::sensorProfile("vlp-32c-dual"), {0.0, 0.1});
  const FramePair pair = firstPairOf(seq);
  ASSERT_EQ(pair.a.sensor_origins.size(), 2u);
  ASSERT_EQ(pair.a.point_sensor.size(), pair.a.size());
  FramePair oneOrigin = pair;
  for (Frame* f : {&oneOrigin.a, &oneOrigin.b}) {
    f->sensor_origins.clear();
    f->point_sensor.clear();
  }
  const auto perSensor = runPipeline(pair, PipelineParams{});
  const auto single = runPipeline(oneOrigin, PipelineParams{});
  const auto& truth = seq.frames[0].labels;
  const Evaluation own = evaluate(perSensor.a.labels, truth, pair.a.cloud.get());
  const Evaluation between = evaluate(single.a.labels, truth, pair.a.cloud.get());
  std::cout << "static removed: " << own.static_removed << " from each point's sensor, "
            << between.static_removed << " from one origin; DA " << own.da << " and " << between.da << "\n";
  // 139 against 753 when written (seed 1). Since registrations move along the ground only, most
  // of the difference is gone: seed 1 153 against 153; seed 3 68 against 183 with g++ but 68
  // against 68 with clang (another object flips); across the dual rig's scenes at 0.1 and 0.3 s
  // one origin even removes fewer static points in a few. What holds: never more from each
  // point's own sensor here.
  EXPECT_LE(own.static_removed, between.static_removed);
  EXPECT_GE(own.da, between.da - 1.0);
  ASSERT_EQ(perSensor.sensor_resolution[0].size(), 2u);
  EXPECT_EQ(single.sensor_resolution[0].size(), 1u);
}

// An oncoming truck in one cluster with a parked truck in B, cut at the split tolerance into
// parts and pieces below cluster.min_size; the pieces join the nearest part after it was judged,
// and its reason says on how many points it was judged and how many joined it.
TEST(GeneratedScenes, APartJoinedByPiecesAfterItWasJudgedSaysSo) {
  const auto seq = sim::generateScenario("oncoming", 4, sim::sensorProfile("hdl-64e"), {0.0, 0.3});
  const auto result = runPipeline(firstPairOf(seq), PipelineParams{});
  int joined = 0;
  for (const auto& c : result.clusters) {
    const auto at = c.reason.find("; judged on its ");
    if (at == std::string::npos) continue;
    ++joined;
    std::size_t judgedOn = 0, pieces = 0;
    ASSERT_EQ(std::sscanf(c.reason.c_str() + at, "; judged on its %zu points, then joined by %zu", &judgedOn,
                          &pieces),
              2)
        << c.reason;
    EXPECT_GT(pieces, 0u);
    EXPECT_EQ(judgedOn + pieces + c.taken_along.size(), c.indices.size()) << c.reason;
  }
  EXPECT_GT(joined, 0);
}
