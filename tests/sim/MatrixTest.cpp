#include "dor/sim/Matrix.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "dor/sim/Scenarios.hpp"
#include "dor/sim/SensorProfile.hpp"

namespace dor::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(Matrix, TuningAndReportSeedsAreDisjoint) {
  for (const uint32_t s : tuningSeeds())
    EXPECT_EQ(std::count(reportSeeds().begin(), reportSeeds().end(), s), 0) << s;
  EXPECT_GE(tuningSeeds().size(), 3u);
  EXPECT_GE(reportSeeds().size(), 3u);
}

TEST(Matrix, FullSpecCoversEverySensorCaseAndNoise) {
  const auto spec = MatrixSpec::full();
  EXPECT_EQ(spec.sensors.size(), sensorProfiles().size());
  EXPECT_EQ(spec.cases.size(), scenarios().size());
  EXPECT_EQ(spec.noises, (std::vector<std::string>{"none", "5cm-0.1deg", "20cm-0.3deg"}));
  EXPECT_EQ(spec.gaps, (std::vector<double>{0.1, 0.3, 0.5}));
  EXPECT_EQ(spec.seeds, tuningSeeds());
}

// The transform handed to the pipeline is off by exactly the level's translation and rotation.
TEST(Matrix, PoseNoiseHasTheGivenSize) {
  Eigen::Matrix4d truth = Eigen::Matrix4d::Identity();
  truth.block<3, 3>(0, 0) = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  truth.block<3, 1>(0, 3) = Eigen::Vector3d(1.5, 0.1, 0.0);
  EXPECT_EQ(perturbTransform(truth, poseNoise("none"), 7), truth);
  for (const char* name : {"5cm-0.1deg", "20cm-0.3deg"}) {
    const PoseNoise& level = poseNoise(name);
    std::vector<Eigen::Vector3d> directions;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      const Eigen::Matrix4d noisy = perturbTransform(truth, level, seed);
      EXPECT_EQ(noisy, perturbTransform(truth, level, seed));
      const Eigen::Matrix4d error = noisy * truth.inverse();
      const Eigen::Vector3d shift = error.block<3, 1>(0, 3);
      EXPECT_NEAR(shift.norm(), level.translation, 1e-9) << name;
      const Eigen::AngleAxisd rotation(Eigen::Matrix3d(error.block<3, 3>(0, 0)));
      EXPECT_NEAR(rotation.angle(), level.rotation_deg * kDeg, 1e-9) << name;
      directions.push_back(shift.normalized());
    }
    // Drawn per seed, in every direction.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& d : directions) mean += d / directions.size();
    EXPECT_LT(mean.norm(), 0.5);
    EXPECT_GT((directions[0] - directions[1]).norm(), 1e-3);
  }
  EXPECT_THROW(poseNoise("lots"), std::invalid_argument);
}

// What the README tells a user of a coarser sensor to do: its line spacing sizes the range image.
Evaluation counts(std::size_t gt_static, std::size_t static_removed, std::size_t gt_dynamic,
                  std::size_t found, std::size_t gt_slow = 0, std::size_t slow_found = 0) {
  Evaluation e;
  e.gt_static = gt_static;
  e.static_removed = static_removed;
  e.gt_dynamic = gt_dynamic;
  e.dynamic_found = found;
  e.gt_slow = gt_slow;
  e.slow_found = slow_found;
  return e;
}

TEST(Matrix, CellsPoolTheirRunsAndOverallIsTheMeanOverCells) {
  Score s;
  s.add(counts(1000, 10, 100, 90));
  s.add(counts(3000, 0, 300, 300, 50, 10));
  EXPECT_EQ(s.runs, 2);
  EXPECT_DOUBLE_EQ(s.sa(), 100.0 * 3990 / 4000);
  EXPECT_DOUBLE_EQ(s.da(), 100.0 * 390 / 400);
  EXPECT_DOUBLE_EQ(s.slowDa(), 20.0);
  EXPECT_DOUBLE_EQ(s.iou(), 100.0 * 390 / 410);
  EXPECT_TRUE(std::isnan(Score{}.da()));

  MatrixResult result;
  result.spec = MatrixSpec::quick();
  auto run = [](const std::string& sensor, const std::string& scenario, const Evaluation& e) {
    MatrixRun r;
    r.sensor = sensor;
    r.scenario = scenario;
    r.noise = "none";
    r.eval = e;
    return r;
  };
  result.runs = {run("hdl-64e", "ego-fast", counts(1000, 0, 100, 100)),
                 run("hdl-64e", "oncoming", counts(1000, 20, 100, 50)),
                 run("vlp-16", "ego-fast", counts(1000, 0, 0, 0))};  // no movers: not in DA
  result.runs[1].objects.push_back({"car-oncoming-1", 252, true, 12.0, 100, 50});
  result.runs[1].objects.push_back({"tree-3", 70, false, 0.0, 40, 20});
  const Summary overall = summarize(result);
  EXPECT_EQ(overall.cells, 3);
  EXPECT_DOUBLE_EQ(overall.sa, (100.0 + 98.0 + 100.0) / 3);
  EXPECT_DOUBLE_EQ(overall.da, (100.0 + 50.0) / 2);

  const std::string md = matrixMarkdown(result);
  EXPECT_NE(md.find("| hdl-64e | oncoming | none | 1 | 98.00 | 50.00 | – |"), std::string::npos) << md;
  EXPECT_NE(
      md.find("| 1 | hdl-64e | oncoming | none | 98.00 | 50.00 | – | car-oncoming-1 (12.0 m/s, 100 pts, 50% "
              "removed"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("tree-3 (40 pts, 50% removed"), std::string::npos) << md;
  EXPECT_NE(md.find("**not met**"), std::string::npos);
  const auto json = matrixJson(result);
  EXPECT_EQ(json["runs"].size(), 3u);
  EXPECT_TRUE(json["runs"][2]["da"].is_null());
  EXPECT_DOUBLE_EQ(json["overall"]["da"].get<double>(), 75.0);
}

}  // namespace
}  // namespace dor::sim
