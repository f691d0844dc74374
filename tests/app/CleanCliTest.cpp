// `dor clean`, `dor eval --map` and bag input, run as a user runs them.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "../core/CleanTestUtil.hpp"
#include "../sim/SimTestUtil.hpp"
#include "CliTestUtil.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Presets.hpp"
#include "dor/sim/KittiWriter.hpp"
#ifdef DOR_HAVE_BAG
#include "../bag/BagWriter.hpp"
#endif

namespace fs = std::filesystem;
using dor::sim::test::readBytes;
using SimTempDir = dor::sim::test::TempDir;

namespace {

// A digest of a cleaned folder's outputs (without their times).
std::size_t digestOf(const fs::path& dir) {
  std::string all;
  for (const auto& [name, bytes] : dor::test::cleanOutputs(dir)) all += name + '\0' + bytes;
  return std::hash<std::string>{}(all);
}

// The generated 40-scan drive (a quarter of the density) and one plain run over it, made once
// per build of dor and shared by the tests (ctest runs each in its own process). The tests
// compare their own runs with that one, so none may write into it: a merge there with other map
// options would make every comparison fail. Its digest, kept beside it, tells when one did.
struct Drive {
  fs::path dir = DOR_TEST_DRIVE;
  std::string sequence = (dir / "seq").string();
  std::string cleaned = (dir / "one").string();
  Run run;
  std::string modified;  // how the shared run was found changed (it is then made again)
  Drive() {
    fs::create_directories(dir);
    const int lock = ::open((dir / "lock").c_str(), O_CREAT | O_RDWR, 0644);
    flock(lock, LOCK_EX);
    const std::string stamp = std::to_string(fs::last_write_time(DOR_BIN).time_since_epoch().count()) + " " +
                              std::to_string(fs::file_size(DOR_BIN));
    const bool current =
        fs::exists(dir / "stamp") && readBytes(dir / "stamp") == stamp && fs::exists(dir / "digest");
    if (current && readBytes(dir / "digest") != std::to_string(digestOf(cleaned)))
      modified = cleaned + " changed after it was made: a test wrote into the shared run (made again now)";
    if (!current || !modified.empty()) {
      for (const char* stale : {"seq", "one", "stamp", "digest"}) fs::remove_all(dir / stale);
      const auto demo = runDor("demo --frames 40 --points-scale 0.25 --out " + sequence);
      if (demo.code != 0) throw std::runtime_error(demo.out);
      const auto first = runDor("clean --kitti " + sequence + " --out " + cleaned);
      std::ofstream(dir / "one.log") << first.out;
      std::ofstream(dir / "one.code") << first.code;
      std::ofstream(dir / "digest") << (first.code == 0 ? digestOf(cleaned) : 0);
      std::ofstream(dir / "stamp") << stamp;
    }
    run.out = readBytes(dir / "one.log");
    run.code = std::stoi(readBytes(dir / "one.code"));
    flock(lock, LOCK_UN);
    ::close(lock);
  }
};

const Drive& drive() {
  static const Drive d;
  if (!d.modified.empty()) ADD_FAILURE() << d.modified;
  return d;
}

// Complete files: a temporary of a write in progress (dor::writeFileAtomically) is none.
std::size_t countFiles(const fs::path& dir) {
  std::error_code ec;
  std::size_t n = 0;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); ++it)
    n += it->path().filename().string().find(".tmp") == std::string::npos;
  return n;
}

TEST(Clean, CleansEveryScanAndPrintsProgressAndThroughput) {
  const auto& d = drive();
  ASSERT_EQ(d.run.code, 0) << d.run.out;
  EXPECT_EQ(countFiles(fs::path(d.cleaned) / "labels"), 40u);
  EXPECT_EQ(countFiles(fs::path(d.cleaned) / "velodyne"), 40u);
  for (const char* file : {"map.pcd", "dynamic_map.pcd", "report.json", "clean.json"})
    EXPECT_TRUE(fs::exists(fs::path(d.cleaned) / file)) << file;
  // Not a terminal: one plain line per scan, with the time left.
  EXPECT_NE(d.run.out.find("dor clean: 1/40 scan "), std::string::npos) << d.run.out;
  EXPECT_NE(d.run.out.find("dor clean: 40/40 scan "), std::string::npos) << d.run.out;
  EXPECT_NE(d.run.out.find(" left"), std::string::npos);
  EXPECT_TRUE(std::regex_search(d.run.out, std::regex("40 scans cleaned, 0 already complete, in [0-9.]+ s "
                                                      "\\([0-9.]+ scans/s\\); mean per scan: load ")))
      << d.run.out;
  const auto report = nlohmann::json::parse(readBytes(fs::path(d.cleaned) / "report.json"));
  EXPECT_EQ(report["totals"]["scans"], 40);
  EXPECT_EQ(report["input"]["kitti"], fs::absolute(d.sequence).string());
  EXPECT_GT(report["totals"]["labels"]["dynamic"].get<int>(), 1000);

  SimTempDir copy("clean_again");
  fs::copy(d.cleaned, copy.path(), fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  const auto again = runDor("clean --kitti " + d.sequence + " --out " + copy.str());
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("0 scans cleaned, 40 already complete"), std::string::npos) << again.out;
}

TEST(Clean, FourShardsAndAMergeGiveTheSameBytesAsOneRun) {
  const auto& d = drive();
  ASSERT_EQ(d.run.code, 0) << d.run.out;
  SimTempDir four("clean_four");
  for (int k = 0; k < 4; ++k) {
    const auto shard = runDor("clean --kitti " + d.sequence + " --out " + four.str() + " --shard " +
                              std::to_string(k) + "/4");
    ASSERT_EQ(shard.code, 0) << shard.out;
    EXPECT_NE(shard.out.find("10 scans cleaned"), std::string::npos) << shard.out;
    if (k == 2) {
      const auto early = runDor("clean --merge " + four.str());
      EXPECT_EQ(early.code, 2) << early.out;
      EXPECT_NE(early.out.find("10 of 40 scans are not cleaned yet"), std::string::npos) << early.out;
    }
  }
  const auto merged = runDor("clean --merge " + four.str());
  ASSERT_EQ(merged.code, 0) << merged.out;
  EXPECT_EQ(dor::test::cleanOutputs(four.path()), dor::test::cleanOutputs(d.cleaned));
}

TEST(Clean, AKilledRunResumesToTheSameBytes) {
  const auto& d = drive();
  ASSERT_EQ(d.run.code, 0) << d.run.out;
  SimTempDir killed("clean_killed");
  const std::string out = killed.str();
  const pid_t child = fork();
  if (child == 0) {
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(DOR_BIN, DOR_BIN, "clean", "--kitti", d.sequence.c_str(), "--out", out.c_str(), nullptr);
    _exit(127);
  }
  const auto reports = killed.path() / "reports";
  for (int i = 0; i < 6000 && countFiles(reports) < 12; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  const std::size_t done = countFiles(reports);
  EXPECT_GE(done, 12u);
  EXPECT_LT(done, 40u);
  EXPECT_FALSE(fs::exists(killed.path() / "map.pcd"));

  const auto resumed = runDor("clean --kitti " + d.sequence + " --out " + out);
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_NE(resumed.out.find(std::to_string(done) + " already complete"), std::string::npos) << resumed.out;
  EXPECT_EQ(dor::test::cleanOutputs(killed.path()), dor::test::cleanOutputs(d.cleaned));
  for (const auto& entry : fs::recursive_directory_iterator(killed.path()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST(Clean, BadInputsExitTwoNamingTheProblem) {
  const auto& d = drive();
  SimTempDir out("clean_bad"), merged("clean_bad_merge");
  // A finished run of its own: a refused merge must leave it as it was.
  fs::copy(d.cleaned, merged.path(), fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  const std::size_t before = digestOf(merged.path());
  const std::string sequence = " --kitti " + d.sequence + " --out " + out.str();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"clean --kitti " + out.str() + "/none --out " + out.str(), "/none: no such folder"},
      {"clean --out " + out.str(), "give --kitti DIR or --bag FILE --topic T"},
      {"clean --kitti " + d.sequence, "--out OUT is required"},
      {"clean" + sequence + " --shard 4/4", "--shard: expected K/N with 0 <= K < N, got '4/4'"},
      {"clean" + sequence + " --from 40", "--from 40 is past the last scan 39"},
      {"clean" + sequence + " --gap 0", "--gap must be at least 1"},
      {"clean --kitti " + d.sequence + " --out " + d.sequence, "is the input sequence's folder"},
      {"clean --merge " + out.str() + "/none", "/none/clean.json: cannot open"},
      {"clean --merge " + out.str() + " --kitti " + d.sequence, "--merge OUT takes no input or --out"},
      {"eval --map " + out.str() + "/none", "/none/clean.json: cannot open"},
      {"clean" + sequence + " --shard 1/4 --map-vote 0.1", "give them to dor clean --merge"},
      {"clean --merge " + merged.str() + " --map-vote 1.5", "--map-vote must lie in [0, 1]"},
      {"clean --merge " + merged.str() + " --map-seen-through -1", "--map-seen-through must lie in [0, 1]"},
      {"clean" + sequence + " --preset no-such-sensor", "no preset 'no-such-sensor'"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = runDor(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(fs::path(d.sequence) / "clean.json"));
  EXPECT_EQ(digestOf(merged.path()), before);
}

TEST(Clean, APresetAndParamsOverItAreWhatTheScansAreCleanedWith) {
  const auto& d = drive();
  SimTempDir out("clean_preset");
  std::ofstream(out.path() / "p.json") << R"({"cluster": {"tolerance": 0.4}})";
  const auto r = runDor("clean --kitti " + d.sequence + " --to 1 --preset paper-faithful --params " +
                        (out.path() / "p.json").string() + " --out " + out.str() + "/clean");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto config = nlohmann::json::parse(readBytes(out.path() / "clean" / "clean.json"));
  const auto expected = dor::loadParamsFile(out.path() / "p.json", dor::loadPreset("paper-faithful"));
  EXPECT_EQ(config["parameters"], dor::toJson(expected));
  EXPECT_FALSE(expected.change.visibility.enabled);
  EXPECT_DOUBLE_EQ(expected.cluster.tolerance, 0.4);
}

TEST(Clean, EvalScoresTheMapAsTheDynamicMapBenchmarkDoes) {
  const auto& d = drive();
  ASSERT_EQ(d.run.code, 0) << d.run.out;
  const auto r = runDor("eval --map " + d.cleaned + " --kitti " + d.sequence);
  ASSERT_EQ(r.code, 0) << r.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m,
                                std::regex("map \\(scans 0-39, 0.10 m voxels\\): SA ([0-9.]+)  DA "
                                           "([0-9.]+)  AA ([0-9.]+)")))
      << r.out;
  const double sa = std::stod(m[1]), da = std::stod(m[2]);
  // The issue's bar, with the defaults.
  EXPECT_GE(sa, 99.5) << r.out;
  EXPECT_GE(da, 98.0) << r.out;
  EXPECT_NEAR(std::stod(m[3]), std::sqrt(sa * da), 0.01);
  EXPECT_NE(r.out.find("per scan (mean of 40; DA of the 40 with dynamic points): SA "), std::string::npos)
      << r.out;
  // Without --kitti the sequence comes from clean.json.
  EXPECT_EQ(runDor("eval --map " + d.cleaned).out, r.out);

  // Every scan's static points, without the map's own judgement: the objects missed in a few
  // scans leave their trail (the scans' removals decide alone).
  SimTempDir plain("clean_plain");
  fs::copy(d.cleaned, plain.path(), fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  const auto merged = runDor("clean --merge " + plain.str() + " --map-vote 0 --map-seen-through 0");
  ASSERT_EQ(merged.code, 0) << merged.out;
  EXPECT_NE(merged.out.find("(0 voxels voted out, 0 seen through)"), std::string::npos) << merged.out;
  const auto p = runDor("eval --map " + plain.str());
  ASSERT_TRUE(std::regex_search(p.out, m, std::regex("SA ([0-9.]+)  DA ([0-9.]+)"))) << p.out;
  const double plainDa = std::stod(m[2]);
  EXPECT_GE(std::stod(m[1]), sa) << p.out;
  EXPECT_LT(plainDa, da - 20) << p.out;
  // Each rule alone takes a large part of the trail. Together they leave out the voxels that
  // either does (each voxel is judged on its own by each rule), so the map of both keeps no
  // more than either: one rule may reach the same DA alone, never a higher one.
  for (const char* rule : {" --map-vote 0", " --map-seen-through 0"}) {
    ASSERT_EQ(runDor("clean --merge " + plain.str() + rule).code, 0);
    const auto one = runDor("eval --map " + plain.str());
    ASSERT_TRUE(std::regex_search(one.out, m, std::regex("SA ([0-9.]+)  DA ([0-9.]+)"))) << one.out;
    EXPECT_GE(std::stod(m[1]), 99.5) << rule << one.out;
    EXPECT_GE(std::stod(m[1]), sa) << rule << one.out;
    EXPECT_GT(std::stod(m[2]), plainDa + 20) << rule << one.out;
    EXPECT_LE(std::stod(m[2]), da) << rule << one.out;
  }
}

#ifdef DOR_HAVE_BAG
// A generated drive, written both as a KITTI folder and as a bag.
struct BagDrive {
  SimTempDir dir{"clean_bag"};
  std::string kitti = (dir.path() / "seq").string();
  std::string bag = (dir.path() / "drive.bag").string();
  BagDrive() {
    dor::sim::SceneConfig config;
    config.frames = 5;
    config.lidar.points_scale = 0.25;
    const auto sequence = dor::sim::generateSequence(config);
    dor::sim::writeKittiSequence(sequence, kitti);
    dor::bag::test::writeBag(sequence, bag);
  }
};

const BagDrive& bagDrive() {
  static const BagDrive d;
  return d;
}

std::size_t sameLabels(const std::string& a, const std::string& b) {
  const auto la = dor::readLabels(a), lb = dor::readLabels(b);
  std::size_t same = 0;
  for (std::size_t i = 0; i < std::min(la.size(), lb.size()); ++i) same += la[i] == lb[i];
  return la.size() == lb.size() ? same : 0;
}

TEST(Bag, RunReadsAPairFromABagWithItsPoses) {
  const auto& d = bagDrive();
  SimTempDir out("bag_run");
  const auto fromBag = runDor("run --bag " + d.bag + " --topic /points --pose-topic /tf --pair 1 2 --out " +
                              out.str() + "/bag");
  ASSERT_EQ(fromBag.code, 0) << fromBag.out;
  const auto fromKitti = runDor("run --kitti " + d.kitti + " --pair 1 2 --out " + out.str() + "/kitti");
  ASSERT_EQ(fromKitti.code, 0) << fromKitti.out;
  const auto report = nlohmann::json::parse(readBytes(out.path() / "bag" / "report.json"));
  EXPECT_EQ(report["transform_source"], "sequence poses");
  EXPECT_EQ(report["inputs"]["a"], d.bag + " /points #1");
  const auto labels = dor::readLabels(out.str() + "/bag/labels_a.bin");
  EXPECT_EQ(labels.size(), dor::readKittiBin(d.kitti + "/velodyne/000001.bin").size());
  // The same points and (up to the rounding of poses.txt) the same poses: the same result.
  EXPECT_GT(sameLabels(out.str() + "/bag/labels_a.bin", out.str() + "/kitti/labels_a.bin"),
            labels.size() * 999 / 1000);
}

TEST(Bag, CleanAndMergeReadTheBag) {
  const auto& d = bagDrive();
  SimTempDir out("bag_clean");
  const auto r = runDor("clean --bag " + d.bag + " --topic /points --pose-topic /odom --out " + out.str() +
                        " --shard 0/2");
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_EQ(runDor("clean --bag " + d.bag + " --topic /points --pose-topic /odom --out " + out.str() +
                   " --shard 1/2")
                .code,
            0);
  const auto merged = runDor("clean --merge " + out.str());  // reopens the bag named in clean.json
  ASSERT_EQ(merged.code, 0) << merged.out;
  EXPECT_NE(merged.out.find("merged 5 scans"), std::string::npos) << merged.out;
  EXPECT_GT(dor::readPcd(out.str() + "/map.pcd").size(), 10000u);
  for (int i = 0; i < 5; ++i) {
    const std::string name = "00000" + std::to_string(i) + ".bin";
    EXPECT_EQ(dor::readLabels(out.str() + "/labels/" + name).size(),
              dor::readKittiBin(d.kitti + "/velodyne/" + name).size());
  }
}

TEST(Bag, BadBagInputsExitTwoNamingTheProblem) {
  const auto& d = bagDrive();
  SimTempDir out("bag_bad");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run --bag " + d.bag + " --topic /velodyne --pair 0 1 --out " + out.str(),
       d.bag +
           ": no topic '/velodyne' (topics: /odom (nav_msgs/Odometry), /points (sensor_msgs/PointCloud2)"},
      {"run --bag " + d.bag + " --pair 0 1 --out " + out.str(), d.bag + ": --topic is needed with --bag"},
      {"run --bag " + d.bag + " --topic /points --pair 0 9 --out " + out.str(), "has 5 scans, no scan 9"},
      {"clean --bag " + d.bag + " --topic /points --pose-topic /points --out " + out.str(),
       "pose topic /points is sensor_msgs/PointCloud2, not nav_msgs/Odometry or tf2_msgs/TFMessage"},
      {"run --bag " + d.bag + " --kitti " + d.kitti + " --topic /points --pair 0 1 --out " + out.str(),
       "give either --kitti or --bag, not both"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = runDor(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
  }
}
#endif

}  // namespace
