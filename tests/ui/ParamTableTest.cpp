#include <gtest/gtest.h>

#include <set>

#include "dor/core/Params.hpp"
#include "dor/ui/ParamTable.hpp"

using namespace dor::ui;

TEST(ParamTable, EveryCoreParameterHasAnEntryInsideItsValidRange) {
  const auto list = paramUiList();
  ASSERT_EQ(list.size(), dor::paramInfos().size());
  const dor::PipelineParams defaults;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& p = list[i];
    const auto& info = dor::paramInfos()[i];
    EXPECT_EQ(p.key, info.key);
    EXPECT_GE(p.min, info.min) << p.key;
    EXPECT_LE(p.max, info.max) << p.key;
    EXPECT_LT(p.min, p.max) << p.key;
    EXPECT_FALSE(p.label.empty()) << p.key;
    EXPECT_FALSE(p.tooltip.empty()) << p.key << " has no entry of its own";
    EXPECT_EQ(p.validMin, info.min);
    EXPECT_EQ(p.validMax, info.max);
  }
}

TEST(ParamTable, StagesAreGroupedWithTitles) {
  std::set<std::string> groups;
  for (const auto& p : paramUiList()) groups.insert(p.group);
  for (const char* g :
       {"outliers", "ground", "cluster", "change", "change.octree", "change.visibility", "change.tracking",
        "decision.evidence", "decision.motion", "decision.growth", "align"}) {
    EXPECT_TRUE(groups.count(g)) << g;
    EXPECT_NE(groupTitle(g), g) << "no title for " << g;
  }
  EXPECT_EQ(groupTitle("some_future_stage"), "some_future_stage");
}

TEST(ParamTable, UnknownParametersFallBackToTheCoreRange) {
  const dor::ParamInfo info{"future.knob", dor::ParamInfo::Type::Double, 0.5, 4.0, "m"};
  const ParamUi p = paramUi(info);
  EXPECT_EQ(p.group, "future");
  EXPECT_EQ(p.label, "knob");
  EXPECT_EQ(p.min, 0.5);
  EXPECT_EQ(p.max, 4.0);
  EXPECT_EQ(p.unit, "m");
  const ParamUi wide = paramUi({"future.count", dor::ParamInfo::Type::Int, 1, 1e7, "points"});
  EXPECT_TRUE(wide.logScale);
  EXPECT_EQ(wide.decimals, 0);
}

TEST(ParamTable, SliderPositionsRoundTrip) {
  for (const auto& p : paramUiList()) {
    if (p.type == dor::ParamInfo::Type::Bool) continue;
    for (int pos : {0, 250, 500, 1000}) {
      const double v = sliderValue(p, pos, 1000);
      EXPECT_GE(v, p.min) << p.key;
      EXPECT_LE(v, p.max) << p.key;
      EXPECT_NEAR(sliderValue(p, sliderPosition(p, v, 1000), 1000), v, p.step + 1e-9) << p.key;
    }
    EXPECT_EQ(sliderPosition(p, p.min, 1000), 0) << p.key;
    EXPECT_EQ(sliderPosition(p, p.max, 1000), 1000) << p.key;
  }
}
