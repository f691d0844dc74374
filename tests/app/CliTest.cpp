// The `dor` command line, run as a user runs it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "CliTestUtil.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Presets.hpp"

namespace {

const std::string kSequence = std::string(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00";

// Two small frames: ground, a wall behind, and a panel in front of it that moves 6 m.
void writePair(const TempDir& dir) {
  dor::Cloud a, b;
  for (float x = -15; x <= 15; x += 0.3f)
    for (float y = -15; y <= 15; y += 0.3f)
      a.push_back(dor::Point{x, y, -1.7f, 0.1f}), b.push_back(dor::Point{x, y, -1.7f, 0.1f});
  for (float x = -15; x <= 15; x += 0.1f)
    for (float z = -1.6f; z <= 3; z += 0.1f)
      a.push_back(dor::Point{x, 12, z, 0.3f}), b.push_back(dor::Point{x, 12, z, 0.3f});
  for (int i = 0; i < 41; ++i)
    for (int k = 0; k < 15; ++k) {
      const float x = 0.1f * i, z = -0.9f + 0.1f * k;
      a.push_back(dor::Point{x, 5, z, 0.5f});
      b.push_back(dor::Point{x + 6, 5, z, 0.5f});
    }
  dor::writeKittiBin(dir / "a.bin", a);
  dor::writeKittiBin(dir / "b.bin", b);
}

}  // namespace

TEST(Cli, ParamsPrintsTheDefaultsAsJson) {
  const auto r = runDor("params");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out), dor::toJson(dor::PipelineParams{}));
}

TEST(Cli, RunWritesEveryOutput) {
  TempDir dir;
  writePair(dir);
  const auto r = runDor("run --a " + (dir / "a.bin") + " --b " + (dir / "b.bin") + " --out " + (dir / "out") +
                        " --align off");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("identity"), std::string::npos);  // no transform, no registration: warned
  for (const char* name : {"static_a.pcd", "dynamic_a.pcd", "labels_a.bin", "labels_b.bin", "report.json"})
    EXPECT_TRUE(fs::exists(dir / ("out/" + std::string(name)))) << name;
  const auto labels = dor::readLabels(dir / "out/labels_a.bin");
  const auto removed = std::count(labels.begin(), labels.end(), 3);
  EXPECT_EQ(removed, 41 * 15);  // the whole box, nothing else
  const auto report = nlohmann::json::parse(std::ifstream(dir / "out/report.json"));
  EXPECT_EQ(report["counts"]["a"]["dynamic"], removed);
  EXPECT_EQ(report["warnings"].size(), 1u);
}

TEST(Cli, BadInputsExitTwoNamingTheProblemAndWriteNothing) {
  TempDir dir;
  writePair(dir);
  std::ofstream(dir / "odd.bin") << "12345";
  std::ofstream(dir / "bad.json") << "{\"cluster\": {\"tolerence\": 0.4}}";
  std::ofstream(dir / "broken.json") << "{ not json";
  const std::string b = " --b " + (dir / "b.bin");
  const std::string out = " --out " + (dir / "out");
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {"run --a " + (dir / "missing.bin") + b + out, "missing.bin: no such file"},
      {"run --a " + (dir / "odd.bin") + b + out, "not a multiple of 16"},
      {"run --a " + (dir / "a.bin") + b + out + " --params " + (dir / "bad.json"), "cluster.tolerence"},
      {"run --a " + (dir / "a.bin") + b + out + " --params " + (dir / "broken.json"),
       "broken.json: invalid JSON"},
      {"run --a " + (dir / "a.bin") + b + out + " --pose-b-to-a " + (dir / "missing.txt"), "missing.txt"},
      {"run --kitti " + (dir / "nowhere") + out, "nowhere"},
      {"run --a " + (dir / "a.bin") + out, "--b"},
      {"eval --labels " + (dir / "odd.bin") + " --gt " + (dir / "a.bin"), "odd.bin"},
      {"run --a " + (dir / "a.bin") + " --b " + (dir / "empty.bin") + out, "empty.bin: no points"},
      {"run --a " + (dir / "a.bin") + b + out + " --preset no-such-sensor", "no preset 'no-such-sensor'"},
      {"run --a " + (dir / "a.bin") + b + out + " --overrides " + (dir / "bad.json"),
       "not a hand decision file"},
  };
  std::ofstream(dir / "empty.bin");
  for (const auto& c : cases) {
    const auto r = runDor(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expected), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.args;
  }
}

TEST(Cli, AnOutputThatIsAnInputIsRefusedBeforeTheRun) {
  TempDir dir;
  writePair(dir);
  fs::create_directories(dir / "out");
  fs::copy(dir / "a.bin", dir / "out/labels_a.bin");
  std::ofstream(dir / "out/report.json") << "{}";
  const std::string before =
      std::string(std::istreambuf_iterator<char>(std::ifstream(dir / "out/labels_a.bin").rdbuf()), {});
  for (const auto& inputs :
       {" --a " + (dir / "out/labels_a.bin") + " --b " + (dir / "b.bin"),
        " --a " + (dir / "a.bin") + " --b " + (dir / "b.bin") + " --params " + (dir / "out/report.json")}) {
    const auto r = runDor("run" + inputs + " --out " + (dir / "out") + " --align off");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("is one of the inputs; choose another output folder"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("total"), std::string::npos) << r.out;  // refused before the run
  }
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(std::ifstream(dir / "out/labels_a.bin").rdbuf()), {}),
            before);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "out"), fs::directory_iterator()), 2);
}

// Frames whose points all lie on one line: every plane RANSAC samples is collinear, and PCL
// prints "[pcl::SampleConsensusModelPlane::isSampleGood] Sample points too similar or collinear!"
// for each one unless dor silences it.
TEST(Cli, PclsConsoleMessagesDoNotReachTheUser) {
  TempDir dir;
  dor::Cloud line;
  for (int i = 0; i < 3000; ++i) line.push_back(dor::Point{0.01f * i, 0, -1.7f, 0.1f});
  dor::writeKittiBin(dir / "a.bin", line);
  dor::writeKittiBin(dir / "b.bin", line);
  const auto r = runDor("run --a " + (dir / "a.bin") + " --b " + (dir / "b.bin") + " --out " + (dir / "out") +
                        " --align off");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("[pcl::"), std::string::npos) << r.out;
}

TEST(Cli, EmptyAndOversizedFramesExitTwoNamingTheFile) {
  TempDir dir;
  writePair(dir);
  std::ofstream(dir / "empty.bin");
  const std::string b = " --b " + (dir / "b.bin"), out = " --out " + (dir / "out");
  auto r = runDor("run --a " + (dir / "empty.bin") + b + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("empty.bin: no points"), std::string::npos) << r.out;
  r = runDor("run --a " + (dir / "a.bin") + b + out + " --max-points 1000");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("a.bin: " + std::to_string(fs::file_size(dir / "a.bin") / 16) +
                       " points, more than --max-points 1000; a run on frames this size needs about "),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, KittiPairRunAndEval) {
  if (!fs::exists(kSequence))
    GTEST_SKIP() << "no KITTI data at " << kSequence << " (only in the project's workspace)";
  TempDir dir;
  const auto run = runDor("run --kitti " + kSequence + " --pair 0 1 --out " + (dir / "r"));
  ASSERT_EQ(run.code, 0) << run.out;
  const auto eval = runDor("eval --labels " + (dir / "r/labels_a.bin") + " --gt " + kSequence +
                           "/labels/000000.label --points " + kSequence + "/velodyne/000000.bin");
  ASSERT_EQ(eval.code, 0) << eval.out;
  double sa = 0, da = 0;
  ASSERT_EQ(std::sscanf(eval.out.c_str(), "SA %lf DA %lf", &sa, &da), 2) << eval.out;
  EXPECT_GE(sa, 99.0);
  EXPECT_GE(da, 80.0);
}

TEST(Cli, RunAppliesSavedHandDecisions) {
  TempDir dir;
  writePair(dir);
  // The moving panel is the last 41 x 15 points of A: kept by hand.
  const auto a = dor::readKittiBin(dir / "a.bin");
  std::vector<int> panel;
  for (std::size_t i = a.size() - 41 * 15; i < a.size(); ++i) panel.push_back(static_cast<int>(i));
  nlohmann::json decisions = {{"format", "dor-hand-decisions"},
                              {"version", 1},
                              {"decisions", {{{"frame", "A"}, {"decision", "static"}, {"points", panel}}}}};
  std::ofstream(dir / "overrides.json") << decisions.dump();
  const auto r = runDor("run --a " + (dir / "a.bin") + " --b " + (dir / "b.bin") + " --out " + (dir / "out") +
                        " --align off --overrides " + (dir / "overrides.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto labels = dor::readLabels(dir / "out/labels_a.bin");
  EXPECT_EQ(std::count(labels.begin(), labels.end(), 3), 0);
  const auto report = nlohmann::json::parse(std::ifstream(dir / "out/report.json"));
  bool byHand = false;
  for (const auto& c : report["clusters"]) byHand |= c["reason"] == "kept by hand";
  EXPECT_TRUE(byHand);
}

// Each frame's resolution is estimated from its points: no preset forces one.
TEST(Cli, EveryShippedPresetLoadsAndLeavesTheResolutionToTheData) {
  std::vector<std::string> names;
  for (const auto& p : dor::listPresets()) {
    names.push_back(p.name);
    const auto params = dor::loadPreset(p.name);
    EXPECT_TRUE(params.validate().empty()) << p.name;
    EXPECT_EQ(params.change.visibility.image_azimuth_deg, 0.0) << p.name;
    EXPECT_EQ(params.change.visibility.image_elevation_deg, 0.0) << p.name;
  }
  for (const char* name : {"paper-faithful", "hdl-64e", "vlp-16", "vlp-32c", "dual-vlp-32c", "os1-128"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
}

TEST(Cli, APresetSetsItsKeysAndParamsApplyOverIt) {
  TempDir dir;
  writePair(dir);
  std::ofstream(dir / "p.json") << R"({"cluster": {"tolerance": 0.4}})";
  const auto r = runDor("run --a " + (dir / "a.bin") + " --b " + (dir / "b.bin") + " --out " + (dir / "out") +
                        " --align off --preset vlp-16 --params " + (dir / "p.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto report = nlohmann::json::parse(std::ifstream(dir / "out/report.json"));
  const auto expected = dor::loadParamsFile(dir / "p.json", dor::loadPreset("vlp-16"));
  EXPECT_EQ(report["parameters"], dor::toJson(expected));
  EXPECT_NE(dor::toJson(expected),
            dor::toJson(dor::loadParamsFile(dir / "p.json")));  // the preset did something
}
