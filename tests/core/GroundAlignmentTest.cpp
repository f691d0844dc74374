// The transform's height and tilt corrected from the ground both frames saw, on generated rings
// of ground points over a sloped and cambered road.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "dor/core/GroundAlignment.hpp"

using namespace dor;

namespace {

// The road: rising 3 % ahead, falling off 1.5 % per metre to each side (a crown).
double roadHeight(double x, double y) {
  return 0.03 * x - 0.0075 * y * y / 10;
}

// Rings of ground returns around a sensor at `at` (on the ground), one per radius, every
// `stepDeg` of azimuth, as they land on the road.
Cloud rings(const Eigen::Vector2d& at, const std::vector<double>& radii, double stepDeg) {
  Cloud cloud;
  for (double r : radii)
    for (double a = 0; a < 360; a += stepDeg) {
      const double x = at.x() + r * std::cos(a * M_PI / 180), y = at.y() + r * std::sin(a * M_PI / 180);
      cloud.push_back(
          Point(static_cast<float>(x), static_cast<float>(y), static_cast<float>(roadHeight(x, y))));
    }
  return cloud;
}

Cloud transformed(const Cloud& cloud, const Eigen::Matrix4d& m) {
  Cloud out;
  for (const Point& p : cloud) {
    const Eigen::Vector3f q = (m.cast<float>() * p.getVector3fMap().homogeneous()).head<3>();
    out.push_back(Point(q.x(), q.y(), q.z()));
  }
  return out;
}

Indices all(const Cloud& cloud) {
  Indices i(cloud.size());
  for (std::size_t k = 0; k < i.size(); ++k) i[k] = static_cast<int>(k);
  return i;
}

// The largest height error left at B's points within 30 m.
double heightErrorLeft(const Cloud& truth, const Eigen::Matrix4d& error, const Eigen::Matrix4d& correction) {
  double worst = 0;
  for (const Point& p : truth) {
    if (p.getVector3fMap().head<2>().norm() > 30) continue;
    const Eigen::Vector4d q = p.getVector3fMap().cast<double>().homogeneous();
    worst = std::max(worst, std::abs((correction * error * q - q).z()));
  }
  return worst;
}

// An error of the B-to-A transform like a 20 cm / 0.3 deg pose error.
Eigen::Matrix4d poseError() {
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.translation() = Eigen::Vector3d(0.05, -0.08, 0.17);
  e.linear() = Eigen::AngleAxisd(0.3 * M_PI / 180, Eigen::Vector3d(0.6, -0.8, 0.2).normalized()).matrix();
  return e.matrix();
}

const Eigen::Vector4f kPlane(-0.03f, 0.0f, 1.0f, 0.0f);  // A's ground plane as RANSAC would fit it
const Eigen::Vector3f kSensor(0, 0, 1.7f);

std::vector<double> denseRadii() {
  std::vector<double> r;
  for (double d = 4; d <= 40; d += 0.4) r.push_back(d);
  return r;
}

}  // namespace

TEST(GroundAlignment, LaysBsGroundOntoAsOnASlopedRoad) {
  const Cloud a = rings({0, 0}, denseRadii(), 0.2);
  const Cloud bTrue = rings({1.5, 0.2}, denseRadii(), 0.2);  // the ego drove on
  const Cloud b = transformed(bTrue, poseError());
  ASSERT_GT(heightErrorLeft(bTrue, poseError(), Eigen::Matrix4d::Identity()), 0.25);
  const GroundAlignment g = alignGround(a, all(a), b, all(b), kPlane.normalized(), kSensor, 1.0, 0.2);
  EXPECT_GT(g.cells, 1000);
  EXPECT_LT(heightErrorLeft(bTrue, poseError(), g.correction), 0.01);
}

TEST(GroundAlignment, ASparseScanDoesToo) {
  // A 16-beam sensor's ground rings, 1.7 m up: few, far apart, and moved 1.5 m between the frames.
  const std::vector<double> radii = {6.3, 7.4, 8.7, 10.7, 13.8, 19.4, 32.4};
  const Cloud a = rings({0, 0}, radii, 0.2);
  const Cloud bTrue = rings({1.5, 0}, radii, 0.2);
  const Cloud b = transformed(bTrue, poseError());
  const GroundAlignment g = alignGround(a, all(a), b, all(b), kPlane.normalized(), kSensor, 1.0, 0.2);
  EXPECT_GT(g.cells, 20);
  EXPECT_LT(heightErrorLeft(bTrue, poseError(), g.correction), 0.02);
}

TEST(GroundAlignment, TheRoadsShapeIsNoTransformError) {
  // Without an error, the crown and the slope seen from two places leave the transform as it is
  // (the planes fitted to each frame's ground would differ).
  const Cloud a = rings({0, 0}, denseRadii(), 0.2);
  const Cloud b = rings({6, 1}, denseRadii(), 0.2);
  const GroundAlignment g = alignGround(a, all(a), b, all(b), kPlane.normalized(), kSensor, 1.0, 0.2);
  EXPECT_LT(heightErrorLeft(b, Eigen::Matrix4d::Identity(), g.correction), 0.005);
}

TEST(GroundAlignment, WithoutCommonGroundNothingIsCorrected) {
  const Cloud a = rings({0, 0}, {5, 6}, 1);
  const Cloud b = rings({30, 0}, {5, 6}, 1);  // far apart: no cell holds both
  const GroundAlignment g = alignGround(a, all(a), b, all(b), kPlane.normalized(), kSensor, 1.0, 0.2);
  EXPECT_EQ(g.cells, 0);
  EXPECT_TRUE(g.correction.isIdentity());
}

TEST(GroundAlignment, CellsAlongALineGiveTheHeightAlone) {
  // Ground seen only along a straight corridor 0.6 m wide: no tilt across it can be told.
  Cloud a, b;
  for (double x = 5; x < 40; x += 0.05)
    for (double y : {-0.3, 0.0, 0.3}) {
      a.push_back(Point(static_cast<float>(x), static_cast<float>(y), 0.0f));
      b.push_back(Point(static_cast<float>(x + 0.02), static_cast<float>(y), 0.1f));
    }
  const GroundAlignment g =
      alignGround(a, all(a), b, all(b), Eigen::Vector4f(0, 0, 1, 0), Eigen::Vector3f(0, 0, 1.7f), 1.0, 0.2);
  EXPECT_TRUE((g.correction.topLeftCorner<3, 3>().isIdentity(1e-9)));
  EXPECT_NEAR(g.correction(2, 3), -0.1, 1e-3);
}
