#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "dor/ui/ColourMaps.hpp"

using namespace dor::ui;

TEST(ColourMaps, ClusterPaletteIsCategoricalAndAvoidsRemovedRed) {
  std::set<Rgb> seen;
  for (int id = 0; id < 16; ++id) {
    const Rgb c = clusterColour(id);
    seen.insert(c);
    EXPECT_FALSE(c[0] >= 200 && c[1] <= 60 && c[2] <= 60)
        << "cluster colour " << id << " looks like 'removed'";
    // Neighbouring ids differ clearly.
    const Rgb n = clusterColour(id + 1);
    const int d = std::abs(c[0] - n[0]) + std::abs(c[1] - n[1]) + std::abs(c[2] - n[2]);
    EXPECT_GT(d, 60) << id;
  }
  EXPECT_EQ(seen.size(), 16u);
  EXPECT_EQ(clusterColour(-1), colours::kDimmed);
}

TEST(ColourMaps, ContinuousMapsClampAndRunDarkToBright) {
  auto brightness = [](const Rgb& c) { return c[0] + c[1] + c[2]; };
  EXPECT_EQ(heightColour(-5), heightColour(0));
  EXPECT_EQ(heightColour(7), heightColour(1));
  EXPECT_EQ(heightColour(std::nan("")), heightColour(0));
  EXPECT_LT(brightness(heightColour(0)), brightness(heightColour(1)));
  EXPECT_LT(brightness(intensityColour(0)), brightness(intensityColour(1)));
}

TEST(ColourMaps, LabelColoursDifferAndDynamicIsRemovedRed) {
  std::set<Rgb> seen;
  for (std::uint8_t l = 0; l < 4; ++l) seen.insert(labelColour(l));
  EXPECT_EQ(seen.size(), 4u);
  EXPECT_EQ(labelColour(3), colours::kRemoved);
}

TEST(ColourMaps, PercentileRangeIgnoresNonFiniteValues) {
  std::vector<float> v;
  for (int i = 0; i <= 100; ++i) v.push_back(static_cast<float>(i));
  v.push_back(std::nanf(""));
  v.push_back(INFINITY);
  const ValueRange r = percentileRange(v, 2, 98);
  EXPECT_NEAR(r.lo, 2, 1e-6);
  EXPECT_NEAR(r.hi, 98, 1e-6);
  EXPECT_TRUE(r.automatic);
  const ValueRange empty = percentileRange({});
  EXPECT_LT(empty.lo, empty.hi);
  const ValueRange flat = percentileRange({3, 3, 3});
  EXPECT_LT(flat.lo, flat.hi);
}
