#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dor/core/Params.hpp"

using dor::PipelineParams;

TEST(Params, DefaultsValidate) {
  EXPECT_TRUE(PipelineParams{}.validate().empty());
}

TEST(Params, JsonRoundTripKeepsEveryValue) {
  PipelineParams p;
  p.outliers.k = 7;
  p.cluster.tolerance = 0.8;
  p.ground.horizontal_only = false;
  p.keep_noise = false;
  const auto back = dor::paramsFromJson(dor::toJson(p));
  EXPECT_EQ(dor::toJson(back), dor::toJson(p));
  EXPECT_EQ(back.outliers.k, 7);
  EXPECT_DOUBLE_EQ(back.cluster.tolerance, 0.8);
  EXPECT_FALSE(back.ground.horizontal_only);
}

TEST(Params, PartialJsonOverridesOnlyGivenKeys) {
  const auto p = dor::paramsFromJson(nlohmann::json::parse(R"({"cluster": {"min_size": 5}})"));
  EXPECT_EQ(p.cluster.min_size, 5);
  EXPECT_EQ(p.cluster.max_size, PipelineParams{}.cluster.max_size);
}

TEST(Params, SubgroupsNestInJson) {
  const auto p = dor::paramsFromJson(nlohmann::json::parse(
      R"({"change": {"visibility": {"match_tolerance": 0.25}}, "align": {"voxel": 0.4}})"));
  EXPECT_DOUBLE_EQ(p.change.visibility.match_tolerance, 0.25);
  EXPECT_DOUBLE_EQ(p.align.voxel, 0.4);
  EXPECT_EQ(dor::toJson(p)["change"]["visibility"]["match_tolerance"], 0.25);
  EXPECT_DOUBLE_EQ(dor::getParam(p, "change.visibility.match_tolerance"), 0.25);
}

TEST(Params, ErrorsNameTheKey) {
  auto message = [](const char* text) {
    try {
      dor::paramsFromJson(nlohmann::json::parse(text));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(R"({"cluster": {"tolerence": 1}})").find("cluster.tolerence"), std::string::npos);
  EXPECT_NE(message(R"({"nonsense": 1})").find("nonsense"), std::string::npos);
  // A key of the layout before the regrouping: a value where a subgroup now stands.
  EXPECT_NE(message(R"({"change": {"visibility": false}})").find("'change.visibility'"), std::string::npos);
  EXPECT_NE(message(R"({"change": {"tracking": {"min_track_points": 3}}})")
                .find("change.tracking.min_track_points"),
            std::string::npos);
  EXPECT_NE(message(R"({"align": {"levels": 9}})").find("align.levels"), std::string::npos);
  EXPECT_NE(message(R"({"outliers": {"k": 0}})").find("outliers.k"), std::string::npos);
  EXPECT_NE(message(R"({"outliers": {"k": 1.5}})").find("outliers.k"), std::string::npos);
  EXPECT_NE(message(R"({"keep_noise": 3})").find("keep_noise"), std::string::npos);
  // Integers beyond the field's type: a float past its range, and one that would wrap to 1.
  EXPECT_NE(message(R"({"outliers": {"k": 1e99}})").find("'outliers.k' must be an integer of at most"),
            std::string::npos);
  EXPECT_NE(message(R"({"outliers": {"k": 4294967297}})").find("'outliers.k' must be at most"),
            std::string::npos);
  EXPECT_NE(message(R"({"cluster": {"min_size": 100, "max_size": 50}})").find("max_size"), std::string::npos);
}

TEST(Params, ValidateReportsEveryProblem) {
  PipelineParams p;
  p.change.octree.resolution = 0;
  p.decision.evidence.vacated_share = 1.5;
  const auto problems = p.validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("change.octree.resolution"), std::string::npos);
  EXPECT_NE(problems[1].find("decision.evidence.vacated_share"), std::string::npos);
}

TEST(Params, GenericAccessMatchesFields) {
  PipelineParams p;
  dor::setParam(p, "change.octree.resolution", 0.45);
  dor::setParam(p, "outliers.k", 12.4);
  EXPECT_DOUBLE_EQ(p.change.octree.resolution, 0.45);
  EXPECT_EQ(p.outliers.k, 12);
  EXPECT_DOUBLE_EQ(dor::getParam(p, "outliers.k"), 12);
  EXPECT_THROW(dor::getParam(p, "no.such"), std::invalid_argument);
  EXPECT_EQ(dor::paramInfos().size(), dor::toJson(p).flatten().size());
}
