// Cluster registration on hand-made clusters.
#include <gtest/gtest.h>

#include <cmath>

#include "dor/core/Tracking.hpp"

using namespace dor;

namespace {

// A vertical face across the y axis at `x`, between heights `bottom` and `top` (m), 5 cm apart.
Indices addFace(Cloud& cloud, float x, float bottom, float top) {
  Indices members;
  for (float y = -0.9f; y <= 0.9f; y += 0.05f)
    for (float z = bottom; z <= top + 1e-3f; z += 0.05f) {
      members.push_back(static_cast<int>(cloud.size()));
      cloud.push_back(Point(x, y, z));
    }
  return members;
}

// Per member: Matched where the other frame has a point within `distance`, else seen through.
std::vector<Evidence> matchedWithin(const Cloud& cloud, const Indices& members, const PointIndex& otherPoints,
                                    float distance) {
  std::vector<Evidence> evidence;
  for (int i : members)
    evidence.push_back(
        otherPoints.nearestWithin(cloud[static_cast<std::size_t>(i)].getVector3fMap(), distance).index >= 0
            ? Evidence::Matched
            : Evidence::Vacated);
  return evidence;
}

// No point of the other frame belongs to a standing object other than the partner.
double nothingStands(int, const Eigen::Vector3f&) {
  return 0;
}

}  // namespace

// A car following the ego, 1.9 m nearer in B: its bumper face of A reached the windscreen face of
// B only by a rise of 0.5 m as well, so the nearest face was taken for its match (and the car
// tracked at the wrong speed); a ground vehicle does not rise, and the bumper of B 3.3 m on is it.
TEST(Tracking, ARegistrationMovesAlongTheGroundOnly) {
  Cloud a, b;
  const Indices bumperA = addFace(a, 12.6f, -1.6f, -1.0f);
  const Indices windscreenB = addFace(b, 10.75f, -0.95f, -0.6f);
  const Indices bumperB = addFace(b, 9.3f, -1.6f, -1.0f);
  const TrackingParams params;
  constexpr float inlierDistance = 0.15f;

  const ClusterMotion ontoWindscreen = registerCluster(a, bumperA, b, windscreenB, inlierDistance, params);
  EXPECT_EQ(ontoWindscreen.translation.z(), 0.f);
  EXPECT_LT(ontoWindscreen.inlier_share, 0.5);  // 3D registration: 1.0 with a 0.5 m rise

  const ClusterMotion ontoBumper = registerCluster(a, bumperA, b, bumperB, inlierDistance, params);
  EXPECT_GT(ontoBumper.inlier_share, 0.95);
  EXPECT_NEAR(ontoBumper.translation.x(), -3.3f, 0.05f);
  EXPECT_EQ(ontoBumper.translation.z(), 0.f);
}

// An oncoming truck 3 m nearer in B, which shows 6 m of its side where A showed 2 m: the
// centroids differ by 1.3 m, not 3, and from there the side slides onto the side. Its front, the
// side of the extent both frames saw, coincides.
TEST(Tracking, ClustersApartAreAlsoRegisteredFromTheSidesOfTheirExtents) {
  // The truck's front across the y axis at `front`, and `side` m of its left side, 3 m tall.
  auto addTruck = [](Cloud& cloud, float front, float side) {
    Indices members;
    auto add = [&](float x, float y) {
      for (float z = -1.5f; z <= 1.5f + 1e-3f; z += 0.1f) {
        members.push_back(static_cast<int>(cloud.size()));
        cloud.push_back(Point(x, y, z));
      }
    };
    for (float y = -1.25f; y <= 1.25f + 1e-3f; y += 0.05f) add(front, y);
    for (float x = front + 0.05f; x <= front + side + 1e-3f; x += 0.05f) add(x, 1.25f);
    return members;
  };
  Cloud a, b;
  const Indices truckA = addTruck(a, 30.f, 2.f);
  const Indices truckB = addTruck(b, 27.f, 6.f);
  const TrackingParams params;
  constexpr float inlierDistance = 0.15f;

  const ClusterMotion fromCentroids = registerCluster(a, truckA, b, truckB, inlierDistance, params);
  EXPECT_GT(std::abs(fromCentroids.translation.x() + 3.f), 0.5f);

  const ClusterMotion fromSides =
      registerCluster(a, truckA, b, truckB, inlierDistance, params, /*apart=*/true);
  EXPECT_NEAR(fromSides.translation.x(), -3.f, 0.05f);
  EXPECT_NEAR(fromSides.translation.y(), 0.f, 0.05f);
  EXPECT_GT(fromSides.inlier_share, 0.95);
}

// A face 0.35 m on in the other frame's registration: each place it left is seen in the other
// frame. Where the point seen there is the face itself, standing, the place counts as seen
// still, and as held where that point is another standing object's; where it is a point nearer
// the moved face than the place (the object itself, seen a little short of where the
// registration put it), the place is no evidence either way.
TEST(Tracking, APlaceLeftCountsAsSeenStillOnlyWhereStandingExplainsWhatIsSeenThere) {
  Cloud a;
  const Indices face = addFace(a, 10.f, -1.f, 0.f);
  const std::vector<Evidence> matched(face.size(), Evidence::Matched);
  const Eigen::Vector3f shift(0.35f, 0.f, 0.f);
  constexpr float tolerance = 0.3f;

  Cloud standing;
  const Indices standingFace = addFace(standing, 10.f, -1.f, 0.f);
  const SweptPoints still = sweptPoints(a, face, matched, {}, face, shift, shift, tolerance, tolerance,
                                        standing, PointIndex(standing, standingFace), nothingStands);
  EXPECT_EQ(still.observed, static_cast<int>(face.size()));
  EXPECT_EQ(still.vacated, 0);
  EXPECT_EQ(still.held, 0.0);
  // The same places, where the face seen standing there is another object than the partner.
  const SweptPoints held =
      sweptPoints(a, face, matched, {}, face, shift, shift, tolerance, tolerance, standing,
                  PointIndex(standing, standingFace), [](int, const Eigen::Vector3f&) { return 1.0; });
  EXPECT_EQ(held.observed, static_cast<int>(face.size()));
  EXPECT_EQ(held.held, static_cast<double>(face.size()));

  Cloud moved;
  const Indices movedFace = addFace(moved, 10.2f, -1.f, 0.f);
  const SweptPoints itself = sweptPoints(a, face, matched, {}, face, shift, shift, tolerance, tolerance,
                                         moved, PointIndex(moved, movedFace), nothingStands);
  EXPECT_EQ(itself.observed, 0);
}

// A face 1.8 m wide slid 0.25 m along itself, less than the match tolerance: at the tolerance it
// left no place, but beyond two samples (0.12 m) it left a strip 0.15 m wide at its trailing
// end. The evidence there is the finer one: seen through where nothing of the other frame is
// within the coverage; places matched only at the tolerance say nothing.
TEST(Tracking, AFaceSlidingAlongItselfLessThanTheToleranceLeavesPlacesBeyondTheCoverage) {
  Cloud a;
  const Indices face = addFace(a, 10.f, -1.f, 0.f);
  const Eigen::Vector3f shift(0.f, 0.25f, 0.f);
  constexpr float tolerance = 0.3f, coverage = 0.12f;
  Cloud moved;
  const Indices movedFace = addFace(moved, 10.f, -1.f, 0.f);
  for (int i : movedFace) moved[static_cast<std::size_t>(i)].y += 0.25f;
  const PointIndex otherPoints(moved, movedFace);
  const std::vector<Evidence> matched(face.size(), Evidence::Matched);
  const std::vector<Evidence> fine = matchedWithin(a, face, otherPoints, coverage);

  EXPECT_EQ(sweptPoints(a, face, matched, {}, face, shift, shift, tolerance, tolerance, moved, otherPoints,
                        nothingStands)
                .observed,
            0);
  const SweptPoints left = sweptPoints(a, face, matched, fine, face, shift, shift, coverage, tolerance, moved,
                                       otherPoints, nothingStands);
  const int strip = 3 * 21;  // the columns at y = -0.9, -0.85 and -0.8, 21 rows each
  EXPECT_EQ(left.observed, strip);
  EXPECT_EQ(left.vacated, strip);
}

// A face 0.15 m nearer in the other frame, across itself: its own points show that motion, and
// no place is left by a slide along it, however fine the coverage (a walker seen from the front
// 11 cm on in 0.1 s: its places, within the coverage of where its sparse lines fell in the other
// frame or not, counted as seen still and kept it).
TEST(Tracking, AFaceMovingAcrossItselfLessThanTheToleranceLeavesNoPlace) {
  Cloud a;
  const Indices face = addFace(a, 10.f, -1.f, 0.f);
  const Eigen::Vector3f shift(-0.15f, 0.f, 0.f);
  constexpr float tolerance = 0.3f, coverage = 0.12f;
  Cloud moved;
  const Indices movedFace = addFace(moved, 9.85f, -1.f, 0.f);
  const PointIndex otherPoints(moved, movedFace);
  const std::vector<Evidence> matched(face.size(), Evidence::Matched);
  const std::vector<Evidence> fine = matchedWithin(a, face, otherPoints, coverage);
  const Eigen::Vector3f slide = Eigen::Vector3f::Zero();  // none along the face
  EXPECT_EQ(sweptPoints(a, face, matched, fine, face, shift, slide, coverage, tolerance, moved, otherPoints,
                        nothingStands)
                .observed,
            0);
}

// A car's rear cut in two by the clustering: its rear window 0.6 m behind its bumper, the top of
// its body between them too grazing to be seen. 0.6 m on, the bumper fills places low on the rear
// window of the other frame: the point seen there is nearer the moved bumper than the place is,
// so where the bumper is carried with the window, those places say nothing; where the window
// is carried alone, they count as seen still.
TEST(Tracking, APlaceFilledByAPartMovingWithTheClusterIsNoSignItStayed) {
  Cloud a, b;
  const Indices window = addFace(a, 10.f, -0.95f, -0.55f);
  const Indices bumper = addFace(a, 9.4f, -1.6f, -1.05f);
  const Eigen::Vector3f shift(0.6f, 0.f, 0.f);
  const Indices windowB = addFace(b, 10.6f, -0.95f, -0.55f);
  const Indices bumperB = addFace(b, 10.f, -1.6f, -1.05f);
  Indices restB = windowB;
  restB.insert(restB.end(), bumperB.begin(), bumperB.end());
  const PointIndex otherPoints(b, restB);
  constexpr float tolerance = 0.3f;
  const std::vector<Evidence> evidence = matchedWithin(a, window, otherPoints, tolerance);

  const SweptPoints alone = sweptPoints(a, window, evidence, {}, window, shift, shift, tolerance, tolerance,
                                        b, otherPoints, nothingStands);
  EXPECT_EQ(alone.observed, static_cast<int>(window.size()));
  EXPECT_LT(alone.vacated, alone.observed * 3 / 4);
  Indices carried = window;
  carried.insert(carried.end(), bumper.begin(), bumper.end());
  const SweptPoints together = sweptPoints(a, window, evidence, {}, carried, shift, shift, tolerance,
                                           tolerance, b, otherPoints, nothingStands);
  EXPECT_GT(together.observed, 0);
  EXPECT_EQ(together.vacated, together.observed);
}

// A walker 20 m from a sensor whose lines are 3 degrees apart (1 m there), 30 cm on in B
// (1.5 m/s over 0.2 s): within the inlier distance, so no shift aligns it more than staying put
// does, only tighter. A's registration slid back to no shift while B's found the motion; the two
// are reconciled on the motion, as one registration would have kept it (on no shift before).
TEST(Tracking, ASlowMoverFoundOneWayIsReconciledOnItsMotion) {
  // A column 0.5 m wide and deep, 1.7 m tall, sampled every 5 cm on its four sides.
  auto addWalker = [](Cloud& cloud, float x) {
    Indices members;
    for (float z = -1.7f; z <= 0.f + 1e-3f; z += 0.05f)
      for (float s = -0.25f; s < 0.25f - 1e-3f; s += 0.05f)
        for (const Eigen::Vector2f& p : {Eigen::Vector2f(x + s, -0.25f), Eigen::Vector2f(x + 0.25f, s),
                                         Eigen::Vector2f(x - s, 0.25f), Eigen::Vector2f(x - 0.25f, -s)}) {
          members.push_back(static_cast<int>(cloud.size()));
          cloud.push_back(Point(p.x(), p.y(), z));
        }
    return members;
  };
  constexpr float shift = 0.3f;
  Cloud a, b;
  const std::vector<Indices> clustersA = {addWalker(a, 20.f)}, clustersB = {addWalker(b, 20.f + shift)};
  const FrameSensors sensors;
  std::vector<ScanResolution> resolutions(1);
  resolutions[0].elevation_rad = 3 * M_PI / 180;
  const ClusteredFrame frameA{a, clustersA, sensors, resolutions}, frameB{b, clustersB, sensors, resolutions};
  const ChangeParams params;
  std::vector<ClusterTrack> tracksA(1), tracksB(1);
  tracksA[0].partner = tracksB[0].partner = 0;
  tracksA[0].centroid = Eigen::Vector3f(20.f, 0.f, -0.85f);
  tracksB[0].centroid = Eigen::Vector3f(20.f + shift, 0.f, -0.85f);
  tracksA[0].motion =
      registerClusterFrom(frameA, clustersA[0], b, clustersB[0], Eigen::Vector3f::Zero(), params.tracking);
  tracksA[0].motion.translation.setZero();  // slid back to no shift
  tracksB[0].motion = registerClusterFrom(frameB, clustersB[0], a, clustersA[0],
                                          Eigen::Vector3f(-shift, 0, 0), params.tracking);
  ASSERT_NEAR(tracksB[0].motion.translation.x(), -shift, 0.02f);
  // Where each registration settled from no shift, which the transform's correction reads.
  tracksA[0].motion.settled = Eigen::Vector3f(0.2f, 0.1f, 0.f);
  tracksB[0].motion.settled = Eigen::Vector3f(-0.25f, 0.f, 0.f);

  reconcileTracks(frameA, frameB, tracksA, tracksB, params, /*mutualPairsHold=*/true);
  EXPECT_NEAR(tracksA[0].motion.translation.x(), shift, 0.02f);
  EXPECT_NEAR(tracksB[0].motion.translation.x(), -shift, 0.02f);
  // The reconciled motion replaces the tracked one but not where each registration settled: once
  // lost, it read as no shift, and each static pair reconciled so voted against correcting.
  EXPECT_EQ(tracksA[0].motion.settled, Eigen::Vector3f(0.2f, 0.1f, 0.f));
  EXPECT_EQ(tracksB[0].motion.settled, Eigen::Vector3f(-0.25f, 0.f, 0.f));
}
