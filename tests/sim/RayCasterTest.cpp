#include "dor/sim/RayCaster.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "SimTestUtil.hpp"
#include "dor/sim/Labels.hpp"
#include "dor/sim/Random.hpp"

namespace dor::sim {
namespace {

// The azimuth buckets and distance ordering are an optimisation only: every ray must find the
// same first hit as testing all parts.
TEST(RayCaster, AcceleratedCastMatchesBruteForce) {
  const auto& seq = test::defaultSequence();
  for (const int frame : {0, 1}) {
    const RayCaster caster = casterForFrame(seq, frame);
    Rng rng(11 + frame);
    int hits = 0;
    for (int k = 0; k < 20000; ++k) {
      // Half over the whole sphere, half in the LiDAR's elevation band where the scene is.
      const double elevation = k % 2 ? std::asin(rng.uniform(-1, 1)) : rng.uniform(-0.45, 0.27);
      const double azimuth = rng.uniform(0, 2 * M_PI);
      const Eigen::Vector3d d(std::cos(elevation) * std::cos(azimuth),
                              std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      const auto fast = caster.cast(d);
      const auto slow = caster.castBruteForce(d);
      ASSERT_EQ(fast.has_value(), slow.has_value()) << "ray " << k;
      if (!fast) continue;
      ++hits;
      EXPECT_NEAR(fast->range, slow->range, 1e-9) << "ray " << k;
      EXPECT_EQ(fast->label, slow->label) << "ray " << k;
    }
    EXPECT_GT(hits, 10000);
  }
}

TEST(RayCaster, LaneMarkingsAreLabelledAndBright) {
  const auto& seq = test::defaultSequence();
  const RayCaster caster = casterForFrame(seq, 0);
  // Sensor at y = -1.75 in the street; the centre line is 1.75 m to its left.
  const Eigen::Vector3d target(6.0, 1.75, -1.73);
  const auto hit = caster.cast(target.normalized());
  ASSERT_TRUE(hit);
  EXPECT_EQ(label::semanticOf(hit->label), label::kLaneMarking);
  EXPECT_GT(hit->reflectivity, 0.5f);
  const auto road = caster.cast(Eigen::Vector3d(6.0, 0.8, -1.73).normalized());
  ASSERT_TRUE(road);
  EXPECT_EQ(label::semanticOf(road->label), label::kRoad);
}

}  // namespace
}  // namespace dor::sim
