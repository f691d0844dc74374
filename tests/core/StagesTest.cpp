#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "TestScenes.hpp"
#include "dor/core/Stages.hpp"

using namespace dor;
using dor::test::addBox;
using dor::test::addPlane;

TEST(Stages, OutlierRemovalFindsScatteredPoints) {
  std::mt19937 rng(1);
  Cloud cloud;
  addPlane(cloud, 5, 0.1f, 0, 0.01f, rng);
  const std::size_t planePoints = cloud.size();
  test::addOutliers(cloud, 30, 20, rng);
  const auto r = removeOutliers(cloud, finiteIndices(cloud), OutlierParams{});
  int outliersFound = 0;
  for (int i : r.outliers) outliersFound += static_cast<std::size_t>(i) >= planePoints;
  EXPECT_GE(outliersFound, 28);
  EXPECT_LT(r.outliers.size(), 60u);  // almost no plane point lost
  EXPECT_EQ(r.inliers.size() + r.outliers.size(), cloud.size());
}

TEST(Stages, OutlierRemovalDisabledKeepsAll) {
  std::mt19937 rng(1);
  Cloud cloud;
  test::addOutliers(cloud, 100, 20, rng);
  OutlierParams p;
  p.enabled = false;
  EXPECT_EQ(removeOutliers(cloud, finiteIndices(cloud), p).inliers.size(), 100u);
}

TEST(Stages, NonFinitePointsAreNeverSelected) {
  Cloud cloud;
  cloud.push_back(Point{1, 2, 3, 0});
  cloud.push_back(Point{NAN, 0, 0, 0});
  cloud.push_back(Point{4, 5, 6, 0});
  EXPECT_EQ(finiteIndices(cloud), (Indices{0, 2}));
}

TEST(Stages, GroundPlaneRemovedWallKept) {
  std::mt19937 rng(2);
  Cloud cloud;
  addPlane(cloud, 10, 0.2f, -1.7f, 0.02f, rng);
  const std::size_t groundPoints = cloud.size();
  // A large wall (vertical plane) that plain RANSAC could take as the plane.
  for (float y = -10; y <= 10; y += 0.1f)
    for (float z = -1.5f; z <= 6; z += 0.1f) cloud.push_back(Point{8, y, z, 0});
  const auto r = removeGround(cloud, finiteIndices(cloud), GroundParams{});
  ASSERT_EQ(r.planes.size(), 1u);
  EXPECT_NEAR(std::abs(r.planes[0][2]), 1.0, 0.01);  // normal along z
  EXPECT_GE(r.ground.size(), groundPoints * 98 / 100);
  int wallAsGround = 0;
  for (int i : r.ground) wallAsGround += static_cast<std::size_t>(i) >= groundPoints;
  EXPECT_LT(wallAsGround, 250);  // only the wall's foot, within the threshold of the ground
  EXPECT_TRUE(r.warnings.empty());
}

// A truck alongside, 2.3 m to the right: a sensor's dense near-horizontal beams put a wide band
// of returns on it at the sensor's own height, more than the sparse road has below.
TEST(Stages, TheBandOfHorizontalBeamsAtTheSensorsHeightIsNotTheGround) {
  std::mt19937 rng(3);
  Cloud cloud;
  addPlane(cloud, 15, 0.5f, -1.9f, 0.02f, rng);
  const std::size_t roadPoints = cloud.size();
  for (float x = -8; x <= 8; x += 0.02f)
    for (float z = -0.15f; z <= 0.15f; z += 0.05f) cloud.push_back(Point{x, -2.3f, z, 0});
  const std::size_t bandPoints = cloud.size() - roadPoints;
  ASSERT_GT(bandPoints, roadPoints);
  const auto r = removeGround(cloud, finiteIndices(cloud), GroundParams{});
  ASSERT_EQ(r.planes.size(), 1u);
  EXPECT_NEAR(std::abs(r.planes[0][3] / r.planes[0][2]), 1.9, 0.05);  // the road, 1.9 m below
  int bandAsGround = 0;
  for (int i : r.ground) bandAsGround += static_cast<std::size_t>(i) >= roadPoints;
  EXPECT_EQ(bandAsGround, 0);
  EXPECT_GE(r.ground.size(), roadPoints * 98 / 100);
  // Seen from a sensor 2 m lower (on the road), the band would be above it: no ground at all.
  const auto fromBelow = removeGround(cloud, finiteIndices(cloud), GroundParams{}, Eigen::Vector3f::UnitZ(),
                                      {Eigen::Vector3f(0, 0, -2.1f)});
  EXPECT_TRUE(fromBelow.planes.empty());
}

// A street between two facades. A sensor's near-horizontal beams are dense: they draw a band on
// each facade, below the sensor, holding more points than the road. RANSAC on all the points
// takes the horizontal plane through both bands; the lowest point of each cell is the road, or a
// facade's foot on it.
TEST(Stages, TheRoadBetweenFacadesIsTheGroundNotTheBandTheirBeamsDraw) {
  std::mt19937 rng(4);
  Cloud cloud;
  addPlane(cloud, 6, 0.15f, -1.8f, 0.02f, rng);
  const std::size_t roadPoints = cloud.size();
  std::normal_distribution<float> noise(0, 0.02f);
  std::uniform_real_distribution<float> along(-6, 6);
  for (const float x : {-6.0f, 6.0f})
    for (int k = 0; k < 300; ++k)
      for (float z = -1.8f; z <= 8; z += (z > -0.9f && z < -0.3f) ? 0.02f : 0.2f)
        cloud.push_back(Point{x + noise(rng), along(rng), z, 0});
  const auto r = removeGround(cloud, finiteIndices(cloud), GroundParams{});
  ASSERT_EQ(r.planes.size(), 1u);
  EXPECT_NEAR(std::abs(r.planes[0][3] / r.planes[0][2]), 1.8, 0.05);
  EXPECT_GE(r.ground.size(), roadPoints * 98 / 100);
  EXPECT_LT(r.ground.size(), roadPoints + 2 * 2 * 300 + 100);  // and two rows of each facade's foot
  // Sampled at random (a cell finer than the points' spacing keeps every point), it is the band.
  GroundParams everyPoint;
  everyPoint.seed_cell = 0.001;
  const auto random = removeGround(cloud, finiteIndices(cloud), everyPoint);
  ASSERT_EQ(random.planes.size(), 1u);
  EXPECT_NEAR(std::abs(random.planes[0][3] / random.planes[0][2]), 0.55, 0.15);
}

TEST(Stages, NoPlaneGivesAWarning) {
  Cloud cloud;
  addBox(cloud, {0, 0, 0}, {0.5f, 0.5f, 0.5f}, 0.1f);
  const auto r = removeGround(cloud, finiteIndices(cloud), GroundParams{});
  EXPECT_TRUE(r.ground.empty());
  ASSERT_EQ(r.warnings.size(), 1u);
}

TEST(Stages, ClustersSeparateBoxesAtKnownDistances) {
  Cloud cloud;
  addBox(cloud, {5, 0, 0}, {2, 1, 1}, 0.1f);
  addBox(cloud, {5, 3, 0}, {1, 1, 1}, 0.1f);  // 2 m gap: separate
  addBox(cloud, {20, 0, 0}, {4, 2, 1.5f}, 0.1f);
  cloud.push_back(Point{50, 50, 0, 0});  // a lone point: too small
  const auto clusters = extractClusters(cloud, finiteIndices(cloud), ClusterParams{});
  ASSERT_EQ(clusters.size(), 3u);
  std::size_t total = 0;
  for (const auto& c : clusters) total += c.size();
  EXPECT_EQ(total, cloud.size() - 1);
}

TEST(Stages, OctreeChangeFlagsOnlyTheMovedBox) {
  Cloud a, b;
  addBox(a, {10, 0, 0}, {4, 2, 1.5f}, 0.1f);
  const std::size_t staticPoints = a.size();
  addBox(a, {0, 8, 0}, {4, 2, 1.5f}, 0.1f);
  addBox(b, {10, 0, 0}, {4, 2, 1.5f}, 0.1f);
  addBox(b, {0, 13, 0}, {4, 2, 1.5f}, 0.1f);  // moved 5 m
  const auto evidence =
      octreeChange(a, finiteIndices(a), b, finiteIndices(b), ChangeParams{}, FrameSensors{});
  std::size_t displacedStatic = 0, displacedMoving = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (evidence[i] != Evidence::Vacated) continue;
    (i < staticPoints ? displacedStatic : displacedMoving)++;
  }
  EXPECT_EQ(displacedStatic, 0u);
  EXPECT_EQ(displacedMoving, a.size() - staticPoints);
}

TEST(Stages, ChangeDetectionRespectsMaxRange) {
  Cloud a, b;
  addBox(a, {60, 0, 0}, {1, 1, 1}, 0.2f);
  ChangeParams p;
  p.max_range = 50;
  for (auto e : octreeChange(a, finiteIndices(a), b, {}, p, FrameSensors{}))
    EXPECT_EQ(e, Evidence::NotJudged);
  for (auto e :
       visibilityChange(a, finiteIndices(a), b, finiteIndices(b), p, {0, 0, 0}, {0, 0, 0}, ScanResolution{}))
    EXPECT_EQ(e, Evidence::NotJudged);
}

// A wall 20 m ahead of the sensor; each case puts a box in front of it in A and changes B.
TEST(Stages, VisibilityTellsVacatedFromOccludedAndUnobserved) {
  Cloud wall;
  for (float y = -6; y <= 6; y += 0.05f)
    for (float z = -1; z <= 3; z += 0.05f) wall.push_back(Point{20, y, z, 0});
  Cloud a = wall;
  const std::size_t boxStart = a.size();
  addBox(a, {10, 0, 0.5f}, {1, 1, 1}, 0.05f);
  Indices query;
  for (std::size_t i = boxStart; i < a.size(); ++i) query.push_back(static_cast<int>(i));
  ChangeParams p;

  // B: the box is gone and B sees the wall behind it.
  const auto vacated =
      visibilityChange(a, query, wall, finiteIndices(wall), p, {0, 0, 0}, {0, 0, 0}, ScanResolution{});
  EXPECT_EQ(std::count(vacated.begin(), vacated.end(), Evidence::Vacated), static_cast<long>(query.size()));

  // B: the box is still there, but a truck at 5 m hides it.
  Cloud hidden = wall;
  addBox(hidden, {10, 0, 0.5f}, {1, 1, 1}, 0.05f);
  Cloud truckOnly = wall;
  addBox(truckOnly, {5, 0, 0.5f}, {0.5f, 4, 4}, 0.02f);
  const auto occluded = visibilityChange(a, query, truckOnly, finiteIndices(truckOnly), p, {0, 0, 0},
                                         {0, 0, 0}, ScanResolution{});
  EXPECT_EQ(std::count(occluded.begin(), occluded.end(), Evidence::Occluded),
            static_cast<long>(query.size()));

  // B: still there, seen: matched.
  const auto matched =
      visibilityChange(a, query, hidden, finiteIndices(hidden), p, {0, 0, 0}, {0, 0, 0}, ScanResolution{});
  EXPECT_EQ(std::count(matched.begin(), matched.end(), Evidence::Matched), static_cast<long>(query.size()));

  // B looked the other way (only points behind the sensor): unobserved.
  Cloud behind;
  addBox(behind, {-10, 0, 0}, {1, 1, 1}, 0.1f);
  const auto unobserved =
      visibilityChange(a, query, behind, finiteIndices(behind), p, {0, 0, 0}, {0, 0, 0}, ScanResolution{});
  EXPECT_EQ(std::count(unobserved.begin(), unobserved.end(), Evidence::Unobserved),
            static_cast<long>(query.size()));
}

// A pavement seen at a grazing angle by beams 1.2 deg apart, in image rows of 0.33 deg (a
// VLP-32C's): the other frame's points of it lie between the beams, where the beam above returns
// farther and the one below nearer. That is no evidence the place is empty; a car's face above
// the same pavement, with the pavement seen behind it, is.
TEST(Stages, APavementBetweenSparseBeamsIsNotSeenThrough) {
  constexpr float kDeg = static_cast<float>(M_PI / 180), kHeight = 1.7f;
  const auto onPavement = [&](float elevationDeg, float azimuthDeg) {
    const float el = elevationDeg * kDeg, az = azimuthDeg * kDeg;
    const float range = kHeight / std::sin(-el);
    return Point{range * std::cos(el) * std::cos(az), range * std::cos(el) * std::sin(az),
                 range * std::sin(el), 0};
  };
  Cloud reference;
  for (float el = -3.0f; el >= -7.9f; el -= 1.2f)
    for (float az = -10; az <= 10; az += 0.2f) reference.push_back(onPavement(el, az));
  Cloud query;
  for (float el = -3.3f; el >= -8.0f; el -= 1.2f)
    for (float az = -5; az <= 5; az += 0.4f) query.push_back(onPavement(el, az));
  const std::size_t faceStart = query.size();
  for (float y = -1; y <= 1; y += 0.1f)
    for (float z = -1.13f; z <= -1.07f; z += 0.02f)
      query.push_back(Point{15, y, z, 0});  // at the -4.2 deg beam
  ScanResolution resolution;
  resolution.elevation_rad = 0.33 * M_PI / 180;
  const auto evidence = visibilityChange(query, finiteIndices(query), reference, finiteIndices(reference),
                                         ChangeParams{}, {0, 0, 0}, {0, 0, 0}, resolution);
  const auto pavementEnd = evidence.begin() + static_cast<long>(faceStart);
  EXPECT_EQ(std::count(evidence.begin(), pavementEnd, Evidence::Vacated), 0);
  EXPECT_EQ(std::count(pavementEnd, evidence.end(), Evidence::Vacated), evidence.end() - pavementEnd);
}

// Rows 2 deg apart, as a VLP-16's beams: at 23 m the next row's ray passes 0.8 m from a point,
// and its return says nothing of that place; a return whose ray passes 8 cm from it does.
TEST(Stages, RangeImageCountsOtherRowsOnlyWhereTheirRaysPassNearThePoint) {
  constexpr double kDeg = M_PI / 180;
  ScanResolution sparse;
  sparse.elevation_rad = 2 * kDeg;
  auto at = [](double range, double elevationDeg) {
    const double e = elevationDeg * M_PI / 180;
    return Point{static_cast<float>(range * std::cos(e)), 0, static_cast<float>(range * std::sin(e)), 0};
  };
  Cloud farRow, nearRow;
  farRow.push_back(at(24, -1.9));   // the row below p's, its ray 0.8 m below p
  nearRow.push_back(at(24, -0.1));  // the row below too, its ray 8 cm below p
  const RangeImage far(farRow, finiteIndices(farRow), {0, 0, 0}, sparse);
  const RangeImage near(nearRow, finiteIndices(nearRow), {0, 0, 0}, sparse);
  const Point p = at(23, 0.1);
  EXPECT_TRUE(std::isinf(far.nearestAround(p.getVector3fMap(), 1, 0.3f)));
  EXPECT_FLOAT_EQ(far.nearestAround(p.getVector3fMap(), 1, 1.0f), 24.f);
  EXPECT_FLOAT_EQ(near.nearestAround(p.getVector3fMap(), 1, 0.3f), 24.f);
}

TEST(Stages, RangeImageKeepsTheNearestReturnPerCell) {
  Cloud c;
  c.push_back(Point{10, 0, 0, 0});
  c.push_back(Point{5, 0, 0, 0});
  const RangeImage image(c, finiteIndices(c), {0, 0, 0}, ScanResolution{});
  EXPECT_FLOAT_EQ(image.nearestAround({20, 0, 0}, 0, 0.3f), 5.f);
  EXPECT_TRUE(std::isinf(image.nearestAround({0, 20, 0}, 1, 0.3f)));
  // Measured from another origin, the same points sit at other ranges.
  const RangeImage shifted(c, finiteIndices(c), {-5, 0, 0}, ScanResolution{});
  EXPECT_FLOAT_EQ(shifted.nearestAround({20, 0, 0}, 0, 0.3f), 10.f);
}

TEST(Stages, RangeImageFindsEveryPointWithinTheDistanceAsABruteForceSearchDoes) {
  // A scan-like shell of points around the origin, points right at the origin's side, above and
  // below it (the poles) and across azimuth +-pi, queried near and far, at several distances.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Cloud cloud;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3f d = Eigen::Vector3f(u(rng), u(rng), 0.3f * u(rng)).normalized();
    cloud.push_back(Point{0, 0, 0, 0});
    cloud.back().getVector3fMap() = d * (3 + 20 * (u(rng) + 1));
  }
  for (const Eigen::Vector3f& p :
       {Eigen::Vector3f(0.2f, 0, 0), Eigen::Vector3f(0, 0, 5), Eigen::Vector3f(0, 0, -5),
        Eigen::Vector3f(-10, 0.01f, 0), Eigen::Vector3f(-10, -0.01f, 0)}) {
    cloud.push_back(Point{0, 0, 0, 0});
    cloud.back().getVector3fMap() = p;
  }
  const Indices all = finiteIndices(cloud);
  ScanResolution resolution;
  resolution.azimuth_rad = 0.5 * M_PI / 180;
  resolution.elevation_rad = 1.0 * M_PI / 180;
  const RangeImage image(cloud, all, {0, 0, 0}, resolution);
  int found = 0, queries = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3f q = cloud[static_cast<std::size_t>(i)].getVector3fMap() +
                              Eigen::Vector3f(u(rng), u(rng), u(rng)) * (i % 3 == 0 ? 2.f : 0.3f);
    for (const float distance : {0.05f, 0.3f, 1.5f}) {
      bool near = false;
      for (const auto& p : cloud) {
        const Eigen::Vector3f d = q - p.getVector3fMap();
        near = near || d.x() * d.x() + d.y() * d.y() + d.z() * d.z() < distance * distance;
      }
      ASSERT_EQ(image.hasPointWithin(q, distance), near)
          << "query " << q.transpose() << " distance " << distance;
      found += near, ++queries;
    }
  }
  for (const Eigen::Vector3f& q : {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0, 0, 5.2f),
                                   Eigen::Vector3f(0, 0, -4.9f), Eigen::Vector3f(-10, 0, 0.05f)})
    EXPECT_TRUE(image.hasPointWithin(q, 0.3f)) << q.transpose();
  EXPECT_GT(found, queries / 4);  // both answers were asked for
  EXPECT_LT(found, queries * 3 / 4);
  EXPECT_FALSE(RangeImage(cloud, {}, {0, 0, 0}, resolution).hasPointWithin({1, 0, 0}, 1));
}

// Two sensors stacked 1 m apart. The upper one saw a surface 10 m away in A; in B it saw that
// surface only 0.35 m higher (outside the match tolerance, two of its 1-deg rows up), and the
// lower one saw something 30 m away along a ray that passes 0.33 m below the place. From the
// point between the sensors that far return lies right on the ray to the place: judged from
// there, the place is seen through; along each sensor's own ray, neither reached it.
TEST(Stages, ARigsPlacesAreJudgedAlongEachSensorsOwnRays) {
  const Eigen::Vector3f upper(0, 0, 0), lower(0, 0, -1), between(0, 0, -0.5f);
  Cloud query;
  query.push_back(Point{10, 0, 0.3f, 0});
  Cloud reference;
  reference.push_back(Point{10, 0, 0.65f, 0});  // the upper sensor's
  const float far = 30 * std::tan(std::atan2(0.8f, 10.f));
  reference.push_back(Point{30, 0, -0.5f + far, 0});  // the lower sensor's
  ScanResolution resolution;
  resolution.elevation_rad = M_PI / 180;
  const ChangeParams params;
  FrameSensors rig;
  rig.origins = {upper, lower};
  FrameSensors queryRig = rig;
  queryRig.of = {0};
  FrameSensors referenceRig = rig;
  referenceRig.of = {0, 1};
  const SensorImages perSensor(reference, finiteIndices(reference), referenceRig, {resolution, resolution});
  const auto notMatched = matchedPoints(query, finiteIndices(query), perSensor, params, queryRig);
  ASSERT_EQ(notMatched, std::vector<char>{0});
  EXPECT_EQ(visibilityEvidence(query, finiteIndices(query), notMatched, perSensor, params, queryRig).front(),
            Evidence::Unobserved);

  FrameSensors oneOrigin;
  oneOrigin.origins = {between};
  const SensorImages fromBetween(reference, finiteIndices(reference), oneOrigin, {resolution});
  EXPECT_EQ(
      visibilityEvidence(query, finiteIndices(query), notMatched, fromBetween, params, oneOrigin).front(),
      Evidence::Vacated);
}

// A sign post 60 m away, narrower than the 0.2-deg columns of the sensor, in front of a wall at
// 70 m; B's columns fall 0.08 deg aside, each of its rays passing 8 cm beside the post to the
// wall. Only A's own returns beside the post tell that the rays passed by rather than through:
// judged with them, the post is unobserved; a parked car as wide as eleven columns, which B saw
// through just the same, is still vacated.
TEST(Stages, APlaceNarrowerThanAColumnIsNotSeenThroughByRaysBesideIt) {
  ScanResolution resolution;
  resolution.azimuth_rad = 2 * M_PI / 1800;
  resolution.elevation_rad = M_PI / 180;
  const auto at = [&](double columns, double rows, double range) {
    const double azimuth = columns * resolution.azimuth_rad, elevation = rows * resolution.elevation_rad;
    return Point{static_cast<float>(range * std::cos(elevation) * std::cos(azimuth)),
                 static_cast<float>(range * std::cos(elevation) * std::sin(azimuth)),
                 static_cast<float>(range * std::sin(elevation)), 0};
  };
  // A: the post in column 0, the car in columns 20 to 30, the wall elsewhere; B: the wall only.
  Cloud a, b;
  Indices post, car;
  for (int row = -3; row < 3; ++row)
    for (int column = -10; column < 40; ++column) {
      const bool onPost = column == 0, onCar = column >= 20 && column <= 30;
      if (onPost) post.push_back(static_cast<int>(a.size()));
      if (onCar) car.push_back(static_cast<int>(a.size()));
      a.push_back(at(column + 0.5, row + 0.5, onPost || onCar ? 60 : 70));
      b.push_back(at(column + 0.1, row + 0.5, 70));
    }
  const ChangeParams params;
  const FrameSensors sensor;
  const SensorImages imageOfA(a, finiteIndices(a), sensor, {resolution});
  const SensorImages imageOfB(b, finiteIndices(b), sensor, {resolution});
  const auto evidenceOf = [&](const Indices& query, const SensorImages* own) {
    const auto matched = matchedPoints(a, query, imageOfB, params, sensor);
    return visibilityEvidence(a, query, matched, imageOfB, params, sensor, own);
  };
  for (const Evidence e : evidenceOf(post, nullptr)) EXPECT_EQ(e, Evidence::Vacated);
  for (const Evidence e : evidenceOf(post, &imageOfA)) EXPECT_EQ(e, Evidence::Unobserved);
  for (const Evidence e : evidenceOf(car, &imageOfA)) EXPECT_EQ(e, Evidence::Vacated);
}

// Rows 2 deg apart (a VLP-16's beams): a canopy that A's one line hits 15 m away, before a wall
// at 17 m. B, from elsewhere, has its beams 0.6 deg (16 cm) above and below where A's hit it and
// sees the wall past it: no evidence it is gone, for a surface that thin. A ray right through
// its place is, and so is one beside a car that A's lines hit above and below as well.
TEST(Stages, APlaceNarrowerThanARowIsNotSeenThroughByRaysPassingBesideIt) {
  ScanResolution resolution;
  resolution.azimuth_rad = 2 * M_PI / 1800;
  resolution.elevation_rad = 2 * M_PI / 180;
  const auto at = [&](double columns, double rows, double range) {
    const double azimuth = columns * resolution.azimuth_rad, elevation = rows * resolution.elevation_rad;
    return Point{static_cast<float>(range * std::cos(elevation) * std::cos(azimuth)),
                 static_cast<float>(range * std::cos(elevation) * std::sin(azimuth)),
                 static_cast<float>(range * std::sin(elevation)), 0};
  };
  // A: the canopy in row 0 of columns 0 to 10, the car in rows -1 to 1 of columns 20 to 30, the
  // wall elsewhere. B: the wall only, its rays 0.3 rows off A's, or right along them.
  Cloud a, beside, along;
  Indices canopy, car;
  for (int row = -3; row < 3; ++row)
    for (int column = -10; column < 40; ++column) {
      const bool onCanopy = row == 0 && column >= 0 && column <= 10;
      const bool onCar = row >= -1 && row <= 1 && column >= 20 && column <= 30;
      if (onCanopy) canopy.push_back(static_cast<int>(a.size()));
      if (onCar) car.push_back(static_cast<int>(a.size()));
      a.push_back(at(column + 0.5, row + 0.5, onCanopy || onCar ? 15 : 17));
      beside.push_back(at(column + 0.5, row + 0.8, 17));
      along.push_back(at(column + 0.5, row + 0.5, 17));
    }
  const ChangeParams params;
  const FrameSensors sensor;
  const SensorImages imageOfA(a, finiteIndices(a), sensor, {resolution});
  const auto evidenceOf = [&](const Indices& query, const Cloud& b, const SensorImages* own) {
    const SensorImages imageOfB(b, finiteIndices(b), sensor, {resolution});
    const auto matched = matchedPoints(a, query, imageOfB, params, sensor);
    return visibilityEvidence(a, query, matched, imageOfB, params, sensor, own);
  };
  for (const Evidence e : evidenceOf(canopy, beside, nullptr)) EXPECT_EQ(e, Evidence::Vacated);
  for (const Evidence e : evidenceOf(canopy, beside, &imageOfA)) EXPECT_EQ(e, Evidence::Unobserved);
  for (const Evidence e : evidenceOf(canopy, along, &imageOfA)) EXPECT_EQ(e, Evidence::Vacated);
  for (const Evidence e : evidenceOf(car, beside, &imageOfA)) EXPECT_EQ(e, Evidence::Vacated);
}
