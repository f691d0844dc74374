// Cluster registration on hand-made clusters.
#include <gtest/gtest.h>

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
