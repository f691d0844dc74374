#include "dor/sim/Geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dor/sim/Random.hpp"

namespace dor::sim {
namespace {

using Eigen::Vector3d;

TEST(Geometry, BoxHitFromOutsideWithFacingNormal) {
  const Primitive box = makeBox({10, 0, 0}, {2, 2, 2});
  Vector3d n;
  EXPECT_NEAR(intersect(box, Vector3d::Zero(), Vector3d::UnitX(), &n), 9.0, 1e-12);
  EXPECT_NEAR((n - Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(std::isinf(intersect(box, Vector3d::Zero(), Vector3d::UnitY())));
  EXPECT_TRUE(std::isinf(intersect(box, Vector3d::Zero(), -Vector3d::UnitX())));
}

TEST(Geometry, RotatedBoxAndInsideHit) {
  const Primitive box = makeBox({10, 0, 0}, {2, 2, 2}, M_PI / 4);
  EXPECT_NEAR(intersect(box, Vector3d::Zero(), Vector3d::UnitX()), 10.0 - std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(intersect(box, Vector3d(10, 0, 0), Vector3d::UnitZ()), 1.0, 1e-12);
}

TEST(Geometry, CylinderSideCapAndWheel) {
  const Primitive pole = makeUprightCylinder({5, 0, 0}, 1.0, 2.0);
  Vector3d n;
  EXPECT_NEAR(intersect(pole, Vector3d(0, 0, 1), Vector3d::UnitX(), &n), 4.0, 1e-12);
  EXPECT_NEAR(n.x(), -1.0, 1e-12);
  EXPECT_NEAR(intersect(pole, Vector3d(5.5, 0, 5), -Vector3d::UnitZ(), &n), 3.0, 1e-12);
  EXPECT_NEAR(n.z(), 1.0, 1e-12);
  EXPECT_TRUE(std::isinf(intersect(pole, Vector3d(0, 0, 3), Vector3d::UnitX())));
  const Primitive wheel = makeWheel({0, 5, 0}, 0.5, 0.2);
  EXPECT_NEAR(intersect(wheel, Vector3d::Zero(), Vector3d::UnitY()), 4.9, 1e-12);
  EXPECT_NEAR(intersect(wheel, Vector3d(-3, 5, 0), Vector3d::UnitX()), 2.5, 1e-12);
}

TEST(Geometry, EllipsoidAndPlane) {
  const Primitive e = makeEllipsoid({0, 0, 10}, {1, 2, 3});
  EXPECT_NEAR(intersect(e, Vector3d::Zero(), Vector3d::UnitZ()), 7.0, 1e-12);
  EXPECT_NEAR(intersect(e, Vector3d(0, -10, 10), Vector3d::UnitY()), 8.0, 1e-12);
  const Primitive ground = makePlane({0, 0, -1.73}, Vector3d::UnitZ());
  const Vector3d down = Vector3d(1, 0, -1).normalized();
  Vector3d n;
  EXPECT_NEAR(intersect(ground, Vector3d::Zero(), down, &n), 1.73 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(n.z(), 1.0, 1e-12);
  EXPECT_TRUE(std::isinf(intersect(ground, Vector3d::Zero(), Vector3d::UnitZ())));
}

TEST(Geometry, HitPointsLieOnTheSurfaceAndInsideBounds) {
  Rng rng(7);
  for (int k = 0; k < 200; ++k) {
    const Vector3d c(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-2, 2));
    const Vector3d s(rng.uniform(0.2, 3), rng.uniform(0.2, 3), rng.uniform(0.2, 3));
    Primitive p;
    switch (k % 4) {
      case 0:
        p = makeBox(c, s, rng.uniform(-3, 3));
        break;
      case 1:
        p = makeUprightCylinder(c, s.x(), s.z());
        break;
      case 2:
        p = makeWheel(c, s.x(), s.y());
        break;
      default:
        p = makeEllipsoid(c, s);
        break;
    }
    const Aabb box = bounds(p);
    for (int r = 0; r < 50; ++r) {
      const Vector3d o(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-20, 20));
      const Vector3d d = (c + Vector3d(rng.normal(), rng.normal(), rng.normal()) - o).normalized();
      const double t = intersect(p, o, d);
      if (std::isinf(t)) continue;
      const Vector3d hit = o + t * d;
      EXPECT_TRUE(contains(p, hit, 1e-9));
      EXPECT_FALSE(contains(p, hit, -1e-6)) << "hit point not on the surface";
      EXPECT_TRUE((hit.array() >= box.lo.array() - 1e-9).all() &&
                  (hit.array() <= box.hi.array() + 1e-9).all());
    }
  }
}

}  // namespace
}  // namespace dor::sim
