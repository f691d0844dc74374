// `dor matrix` as a user runs it: the tables it writes, not how well the pipeline scores.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "CliTestUtil.hpp"

namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int countLines(const std::string& text, const std::string& prefix) {
  int n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += line.rfind(prefix, 0) == 0;
  return n;
}

}  // namespace

TEST(MatrixCommand, QuickWritesEveryCellAndRun) {
  TempDir dir;
  const auto r = runDor("matrix --quick --out " + (dir / "table.md") + " --json " + (dir / "runs.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("overall SA"), std::string::npos) << r.out;
  const std::string md = readText(dir / "table.md");
  for (const char* heading : {"## Overall", "## By sensor", "## By case", "## By pose noise",
                              "## Worst cells by DA", "## Worst cells by SA", "## Every cell"})
    EXPECT_NE(md.find(heading), std::string::npos) << heading;
  // 2 sensors x 3 cases x 1 noise level: a row each in the cell table, one in the sensor slice;
  // all 6 cells are among the worst 10 by DA and by SA.
  EXPECT_EQ(countLines(md, "| 6 | "), 2);
  EXPECT_EQ(countLines(md, "| 7 | "), 0);
  for (const char* sensor : {"hdl-64e", "vlp-16"}) {
    EXPECT_EQ(countLines(md, std::string("| ") + sensor + " | "), 3 + 1 + 1) << sensor;
    for (const char* scenario : {"ego-fast", "oncoming", "pedestrian-group"})
      EXPECT_NE(md.find(std::string("| ") + sensor + " | " + scenario + " | none | 1 | "), std::string::npos);
  }
  const auto json = nlohmann::json::parse(readText(dir / "runs.json"));
  ASSERT_EQ(json["runs"].size(), 6u);
  for (const auto& run : json["runs"]) {
    EXPECT_EQ(run["gap"], 0.1);
    EXPECT_EQ(run["seed"], 1);
    EXPECT_GT(run["points_a"].get<int>(), 10000);
    EXPECT_GT(run["gt_dynamic"].get<int>(), 0) << run["case"];
    EXPECT_FALSE(run["objects"].empty());
  }
  EXPECT_EQ(json["cells"].size(), 6u);
  EXPECT_EQ(json["spec"]["params"], nlohmann::json::parse(runDor("params").out));
}

TEST(MatrixCommand, FiltersAndOverridesReachTheRuns) {
  TempDir dir;
  const auto r = runDor(
      "matrix --sensors vlp-32c-dual --cases pulling-away --noise 20cm-0.3deg --seeds 7,8 "
      "--gaps 0.5 --set cluster.tolerance=0.6 --out " +
      (dir / "table.md") + " --json " + (dir / "runs.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto json = nlohmann::json::parse(readText(dir / "runs.json"));
  ASSERT_EQ(json["runs"].size(), 2u);
  EXPECT_EQ(json["runs"][0]["seed"], 7);
  EXPECT_EQ(json["runs"][1]["seed"], 8);
  EXPECT_EQ(json["runs"][0]["noise"], "20cm-0.3deg");
  EXPECT_DOUBLE_EQ(json["spec"]["params"]["cluster"]["tolerance"].get<double>(), 0.6);
  EXPECT_NE(readText(dir / "table.md").find("`cluster.tolerance = 0.6`"), std::string::npos);
}

TEST(MatrixCommand, BadNamesExitTwoNamingTheKnownOnes) {
  TempDir dir;
  for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
           {"--sensors hdl-32", "unknown sensor 'hdl-32' (known: hdl-64e"},
           {"--cases nope", "unknown case 'nope' (known: ego-standing"},
           {"--noise lots", "unknown pose noise 'lots'"},
           {"--seeds many", "--seeds"},
           {"--set cluster.nope=1", "cluster.nope"},
           {"--set cluster.tolerance=big", "not a number"}}) {
    const auto r = runDor("matrix --quick " + args + " --out " + (dir / "t.md"));
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << ": " << r.out;
    EXPECT_FALSE(fs::exists(dir / "t.md")) << args;
  }
}

// Every numeric parameter of the groups, scaled, against the defaults' run; booleans left out.
TEST(MatrixCommand, SensitivityListsEachNumericParameterOfTheGroups) {
  TempDir dir;
  const auto r = runDor(
      "matrix --quick --sensors hdl-64e --cases ego-fast --sensitivity --groups decision.growth --factors "
      "0.5,2 "
      "--out " +
      (dir / "sensitivity.md"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string md = readText(dir / "sensitivity.md");
  EXPECT_NE(md.find("| parameter | default | x0.5 | ΔSA | ΔDA | x2 | ΔSA | ΔDA |"), std::string::npos) << md;
  EXPECT_EQ(countLines(md, "| decision.growth."), 3) << md;
  EXPECT_EQ(md.find("decision.growth.enabled"), std::string::npos);
  EXPECT_NE(md.find("| decision.growth.shadow_depth | 2 | 1 | "), std::string::npos) << md;
}
