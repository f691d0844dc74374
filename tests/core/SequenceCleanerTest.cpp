#include "dor/core/SequenceCleaner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <unordered_set>

#include "../sim/SimTestUtil.hpp"
#include "CleanTestUtil.hpp"
#include "dor/core/MapEvaluation.hpp"
#include "dor/core/MapVisibility.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Report.hpp"
#include "dor/core/VoxelMap.hpp"
#include "dor/sim/KittiWriter.hpp"

namespace dor {
namespace {

namespace fs = std::filesystem;
using sim::test::readBytes;
using sim::test::TempDir;

// A short generated drive at a quarter of the density, written once as a KITTI folder.
std::string sequenceDir() {
  static TempDir dir("clean_seq");
  static const bool written = [] {
    sim::SceneConfig config;
    config.frames = 8;
    config.lidar.points_scale = 0.25;
    sim::writeKittiSequence(sim::generateSequence(config), dir.str());
    return true;
  }();
  (void)written;
  return dir.str();
}

struct CancelAfter final : CleanObserver {
  explicit CancelAfter(std::size_t scans) : scans(scans) {}
  void scanFinished(const ScanRecord&, bool, std::size_t done, std::size_t) override { finished = done; }
  bool cancelRequested() const override { return finished >= scans; }
  std::size_t scans, finished = 0;
};

std::size_t countFiles(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(SequenceCleaner, NeighbourIsGapLaterOrEarlierForTheLastScans) {
  EXPECT_EQ(cleaningNeighbour(0, 1, 10), 1u);
  EXPECT_EQ(cleaningNeighbour(9, 1, 10), 8u);
  EXPECT_EQ(cleaningNeighbour(7, 3, 10), 4u);
  EXPECT_EQ(cleaningNeighbour(6, 3, 10), 9u);
  EXPECT_THROW(cleaningNeighbour(0, 1, 1), std::invalid_argument);
  EXPECT_THROW(cleaningNeighbour(1, 2, 3), std::invalid_argument);
  EXPECT_THROW(cleaningNeighbour(0, 0, 3), std::invalid_argument);
}

TEST(SequenceCleaner, ParsesShards) {
  EXPECT_EQ(parseShard("2/4").index, 2u);
  EXPECT_EQ(parseShard("2/4").count, 4u);
  for (const char* bad : {"4/4", "1", "a/2", "1/0", "/2", "1/", "-1/3", "1/2/3"})
    EXPECT_THROW(parseShard(bad), std::invalid_argument) << bad;
}

// Every scan's static points, without the map's own judgement of its voxels.
MergeOptions everyStaticPoint() {
  MergeOptions merge;
  merge.map_vote = 0;
  merge.map_seen_through = 0;
  return merge;
}

TEST(SequenceCleaner, WritesEveryScanAndTheMapsInTheFirstScansFrame) {
  TempDir out("clean_all");
  const auto sequence = openKittiScans(sequenceDir());
  const auto summary = cleanSequence(sequence, PipelineParams{}, CleanOptions{}, out.str());
  ASSERT_EQ(summary.records.size(), 8u);
  EXPECT_EQ(summary.cleaned, 8u);
  EXPECT_EQ(summary.records.back().neighbour, 6u);  // the last against the one before
  for (const auto& r : summary.records) {
    const Frame scan = sequence->readScan(r.index);
    const auto labels = readLabels((out.path() / "labels" / (r.name + ".bin")).string());
    ASSERT_EQ(labels.size(), scan.size());
    EXPECT_EQ(r.points, scan.size());
    EXPECT_GT(r.labelled[static_cast<int>(PointLabel::Dynamic)], 0u) << r.name;
    EXPECT_EQ(readKittiBin((out.path() / "velodyne" / (r.name + ".bin")).string()).size(),
              scan.size() - r.labelled[static_cast<int>(PointLabel::Dynamic)]);
  }
  const auto merged = mergeCleanedSequence(sequence, out.str(), everyStaticPoint());
  EXPECT_TRUE(merged.warnings.empty());
  const Frame map = readPcd((out.path() / "map.pcd").string());
  const Frame dynamicMap = readPcd((out.path() / "dynamic_map.pcd").string());
  EXPECT_EQ(map.size(), merged.map_points);
  EXPECT_GT(dynamicMap.size(), 100u);
  // map.pcd holds the last scan's static points where scanToMap puts them.
  const VoxelMap grid(0.1);
  std::unordered_set<VoxelKey, VoxelKeyHash> occupied;
  for (const auto& p : *map.cloud) occupied.insert(grid.keyOf(p.getVector3fMap()));
  const auto toMap = *scanToMap(*sequence, 0, 7);
  const Frame last = readKittiBin((out.path() / "velodyne" / "000007.bin").string());
  std::size_t inMap = 0;
  for (const auto& p : *last.cloud) inMap += occupied.count(grid.keyOf(mapPoint(p, toMap)));
  EXPECT_EQ(inMap, last.size());
  const auto report = nlohmann::json::parse(readBytes(out.path() / "report.json"));
  EXPECT_EQ(report["totals"]["scans"], 8);
  EXPECT_EQ(report["scans"].size(), 8u);
  EXPECT_EQ(report["map"]["points"], map.size());
  // Each scan's sampling, as dor run's report.json gives it for the same pair.
  InputSpec spec;
  spec.sequence = sequence;
  spec.index_a = 3;
  spec.index_b = 4;
  const auto pair = loadFramePair(spec);
  const auto result = runPipeline(pair, PipelineParams{});
  const auto& record = report["scans"][3]["resolution"];
  EXPECT_EQ(record["scan"], resolutionJson(result.resolution[0]));
  EXPECT_EQ(record["neighbour"], resolutionJson(result.resolution[1]));
  EXPECT_GT(record["scan"]["beams_deg"].size(), 10u);
}

TEST(SequenceCleaner, TheMapIsInTheFrameOfTheRangesFirstScan) {
  const auto sequence = openKittiScans(sequenceDir());
  TempDir out("clean_range");
  CleanOptions range;
  range.first = 2;
  range.last = 4;
  const auto summary = cleanSequence(sequence, PipelineParams{}, range, out.str());
  ASSERT_EQ(summary.records.size(), 3u);
  EXPECT_EQ(summary.records.front().name, "000002");
  EXPECT_EQ(summary.records.back().neighbour, 5u);  // the sequence goes on past the range
  mergeCleanedSequence(sequence, out.str(), everyStaticPoint());
  const VoxelMap grid(0.1);
  std::unordered_set<VoxelKey, VoxelKeyHash> occupied;
  const Frame map = readPcd((out.path() / "map.pcd").string());
  for (const auto& p : *map.cloud) occupied.insert(grid.keyOf(p.getVector3fMap()));
  const Cloud first = *readKittiBin((out.path() / "velodyne" / "000002.bin").string()).cloud;
  std::size_t inMap = 0;
  for (const auto& p : first) inMap += occupied.count(grid.keyOf(p.getVector3fMap()));
  EXPECT_EQ(inMap, first.size());
}

// A parked car seen from scans 0 and 7 of a curving drive lands in the same place once scan 7 is
// brought into scan 0's frame (0.7 s, about 6 m and 6 degrees later).
TEST(SequenceCleaner, ScanToMapBringsStaticObjectsTogether) {
  TempDir dir("clean_curve");
  sim::SceneConfig config;
  config.frames = 8;
  config.motion = sim::SceneConfig::Motion::Curve;
  config.lidar.points_scale = 0.25;
  const auto generated = sim::generateSequence(config);
  sim::writeKittiSequence(generated, dir.str());
  const auto sequence = openKittiScans(dir.str());
  const auto centroids = [&](std::size_t scan, const Eigen::Matrix4d& toMap) {
    const Frame frame = sequence->readScan(scan);
    const auto truth = *sequence->groundTruth(scan);
    std::map<std::uint32_t, std::pair<Eigen::Vector3d, int>> sums;  // by instance
    for (std::size_t i = 0; i < frame.size(); ++i) {
      if ((truth[i] & 0xFFFF) != 10 || (truth[i] >> 16) == 0) continue;  // parked cars
      auto& [sum, n] = sums.try_emplace(truth[i] >> 16, Eigen::Vector3d::Zero(), 0).first->second;
      sum += mapPoint((*frame.cloud)[i], toMap).cast<double>();
      ++n;
    }
    return sums;
  };
  const auto first = centroids(0, Eigen::Matrix4d::Identity());
  const auto last = centroids(7, *scanToMap(*sequence, 0, 7));
  const auto reversed = centroids(7, scanToMap(*sequence, 0, 7)->inverse());
  int compared = 0;
  for (const auto& [instance, seen] : last) {
    if (!first.count(instance) || seen.second < 100 || first.at(instance).second < 100) continue;
    const Eigen::Vector3d a = first.at(instance).first / first.at(instance).second;
    const Eigen::Vector3d b = seen.first / seen.second;
    const Eigen::Vector3d wrong = reversed.at(instance).first / reversed.at(instance).second;
    EXPECT_LT((a - b).norm(), 1.0) << "car " << instance;  // partial views of a 4.5 m car
    EXPECT_GT((a - wrong).norm(), 5.0) << "car " << instance;
    ++compared;
  }
  EXPECT_GE(compared, 3);
}

TEST(SequenceCleaner, ShardsAndAnInterruptedRunGiveTheSameBytes) {
  const auto sequence = openKittiScans(sequenceDir());
  TempDir whole("clean_whole"), sharded("clean_sharded"), resumed("clean_resumed");
  cleanSequence(sequence, PipelineParams{}, CleanOptions{}, whole.str());
  mergeCleanedSequence(sequence, whole.str());

  for (std::size_t k = 0; k < 3; ++k) {
    CleanOptions shard;
    shard.shard = {k, 3};
    const auto summary = cleanSequence(sequence, PipelineParams{}, shard, sharded.str());
    EXPECT_EQ(summary.records.size(), k < 2 ? 3u : 2u);
    if (k == 0) {
      EXPECT_THROW(mergeCleanedSequence(sequence, sharded.str()), std::runtime_error);
    }
  }
  mergeCleanedSequence(sequence, sharded.str());
  EXPECT_EQ(test::cleanOutputs(sharded.path()), test::cleanOutputs(whole.path()));

  CancelAfter cancel(3);
  EXPECT_THROW(cleanSequence(sequence, PipelineParams{}, CleanOptions{}, resumed.str(), &cancel), Cancelled);
  const std::size_t interrupted = countFiles(resumed.path() / "reports");
  EXPECT_GE(interrupted, 3u);
  EXPECT_LT(interrupted, 8u);
  // A write cut short leaves a temporary; the resumed run removes it.
  std::ofstream(resumed.path() / "labels" / ".000007.bin.tmp123") << "partial";
  const auto summary = cleanSequence(sequence, PipelineParams{}, CleanOptions{}, resumed.str());
  EXPECT_EQ(summary.skipped, interrupted);
  EXPECT_EQ(summary.cleaned, 8u - interrupted);
  mergeCleanedSequence(sequence, resumed.str());
  EXPECT_EQ(test::cleanOutputs(resumed.path()), test::cleanOutputs(whole.path()));
}

// The sequence's first two scans cleaned into `out` with the default parameters.
CleanOptions cleanFirstTwo(const std::shared_ptr<const ScanSequence>& sequence, const TempDir& out) {
  CleanOptions two;
  two.last = 1;
  cleanSequence(sequence, PipelineParams{}, two, out.str());
  return two;
}

TEST(SequenceCleaner, RefusesAFolderOfAnotherRunAndTheInputFolder) {
  const auto sequence = openKittiScans(sequenceDir());
  TempDir out("clean_other");
  const CleanOptions two = cleanFirstTwo(sequence, out);
  PipelineParams other;
  other.cluster.tolerance = 0.4;
  try {
    cleanSequence(sequence, other, two, out.str());
    FAIL() << "cleaned into a folder holding other parameters";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("clean.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("parameters"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cleanSequence(sequence, PipelineParams{}, CleanOptions{}, out.str()), std::runtime_error);
  EXPECT_THROW(cleanSequence(sequence, PipelineParams{}, two, sequenceDir()), std::runtime_error);
  EXPECT_TRUE(fs::exists(fs::path(sequenceDir()) / "velodyne" / "000000.bin"));
  EXPECT_FALSE(fs::exists(fs::path(sequenceDir()) / "clean.json"));
}

// A resumed run or --merge reads the first run's clean.json: a count no integer holds (a float
// beyond any) is named with the file, not cast.
TEST(SequenceCleaner, AStoredCountBeyondAnyIntegerNamesTheFile) {
  TempDir out("clean_gap");
  cleanFirstTwo(openKittiScans(sequenceDir()), out);
  const auto config = out.path() / "clean.json";
  auto json = nlohmann::json::parse(std::ifstream(config));
  json["gap"] = 1e99;
  std::ofstream(config) << json.dump(2);
  try {
    readCleanOptions(out.str());
    FAIL() << "a gap of 1e99 was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("clean.json: \"gap\" must be an integer"), std::string::npos)
        << e.what();
  }
}

TEST(SequenceCleaner, ABadScanFailsNamingItAndTheOthersAreKept) {
  TempDir input("clean_bad"), out("clean_bad_out");
  fs::copy(sequenceDir(), input.path(), fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  fs::resize_file(input.path() / "velodyne" / "000002.bin", 10);
  const auto sequence = openKittiScans(input.str());
  CleanOptions options;
  options.last = 3;
  try {
    cleanSequence(sequence, PipelineParams{}, options, out.str());
    FAIL() << "a truncated scan went unnoticed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("000002.bin"), std::string::npos) << e.what();
  }
  // Scans 1 and 2 read the bad file (2 as A, 1 as its B); 0 and 3 are complete.
  EXPECT_TRUE(fs::exists(out.path() / "reports" / "000000.json"));
  EXPECT_TRUE(fs::exists(out.path() / "reports" / "000003.json"));
  EXPECT_FALSE(fs::exists(out.path() / "reports" / "000002.json"));
}

// A point in the air is seen through by the scans that look past it at the road; a point of
// scan 0's road is seen there.
TEST(MapVisibility, ScansSeeThroughEmptyPlacesAndSeeSurfacesThere) {
  const auto sequence = openKittiScans(sequenceDir());
  const Frame first = sequence->readScan(0);
  Cloud map;
  Point air;
  air.x = first.sensor_origin.x() + 12, air.y = first.sensor_origin.y(),
  air.z = first.sensor_origin.z() - 0.8f;
  map.push_back(air);
  for (const auto& p : *first.cloud) {  // the first road point about 10 m ahead
    const Eigen::Vector3f d = p.getVector3fMap() - first.sensor_origin;
    if (d.x() > 9.5f && d.x() < 10.5f && std::abs(d.y()) < 0.5f && d.z() < -1.4f) {
      map.push_back(p);
      break;
    }
  }
  ASSERT_EQ(map.size(), 2u);
  const auto sightings = countSightings(map, *sequence, 0, 7, PipelineParams{}.change, 50);
  ASSERT_EQ(sightings.size(), 2u);
  EXPECT_GE(sightings[0].through, 4u);
  EXPECT_EQ(sightings[0].at, 0u);
  EXPECT_GE(sightings[1].at, 4u);
  EXPECT_EQ(sightings[1].through, 0u);
  // Farther than the range from every scan: no sighting.
  const auto far = countSightings(map, *sequence, 0, 7, PipelineParams{}.change, 1);
  EXPECT_EQ(far[0].through + far[0].at + far[1].through + far[1].at, 0u);
}

TEST(MapEvaluation, ScoresTheMapAndEachScan) {
  const auto sequence = openKittiScans(sequenceDir());
  TempDir out("clean_eval");
  cleanSequence(sequence, PipelineParams{}, CleanOptions{}, out.str());
  const auto merged = mergeCleanedSequence(sequence, out.str(), everyStaticPoint());
  const auto e = evaluateCleanedSequence(sequence, out.str());
  ASSERT_EQ(e.scans.size(), 8u);
  std::size_t points = 0;
  for (std::size_t i = 0; i < 8; ++i) points += sequence->readScan(i).size();
  EXPECT_EQ(e.map.gt_static + e.map.gt_dynamic, points);  // the generator writes no NaN points
  EXPECT_GT(e.map.gt_dynamic, 1000u);
  EXPECT_GT(e.map.sa, 99.0);
  EXPECT_GT(e.map.da, 0.0);
  EXPECT_NEAR(e.map.aa, std::sqrt(e.map.sa * e.map.da), 1e-9);
  EXPECT_EQ(e.scans_with_dynamic, 8u);

  // Each rule of the map's judgement leaves out the voxels of objects that scans missed: those
  // where other scans removed points, and those that other scans saw through. Fewer dynamic
  // points stay on the map, a few static ones go with them.
  MergeOptions voteOnly = everyStaticPoint(), seenThroughOnly = everyStaticPoint();
  voteOnly.map_vote = 0.1;
  seenThroughOnly.map_seen_through = 0.5;
  for (const auto& rule : {voteOnly, seenThroughOnly}) {
    const auto judged = mergeCleanedSequence(sequence, out.str(), rule);
    const auto score = evaluateCleanedSequence(sequence, out.str());
    EXPECT_LT(judged.map_points, merged.map_points);
    EXPECT_EQ(judged.map_points + judged.voted_out + judged.seen_through, merged.map_points);
    EXPECT_EQ(judged.voted_out > 0, rule.map_vote > 0);
    EXPECT_EQ(judged.seen_through > 0, rule.map_seen_through > 0);
    // The scans leave few movers (map DA 96.4 when written): the rules take part of the rest.
    EXPECT_GT(score.map.da, e.map.da) << e.map.da;
    EXPECT_GT(score.map.sa, 99.0);
    EXPECT_LE(score.map.sa, e.map.sa);
  }
  const auto both = mergeCleanedSequence(sequence, out.str());  // the defaults: both
  EXPECT_GT(both.voted_out, 0u);
  EXPECT_GT(both.seen_through, 0u);
  const auto map = nlohmann::json::parse(readBytes(out.path() / "report.json"))["map"];
  EXPECT_EQ(map["vote"], 0.1);
  EXPECT_EQ(map["seen_through"], 0.5);
  EXPECT_EQ(map["seen_through_out"], both.seen_through);
  MergeOptions bad;
  bad.map_vote = 1.5;
  EXPECT_THROW(mergeCleanedSequence(sequence, out.str(), bad), std::invalid_argument);

  // An empty map keeps nothing: SA 0, DA 100.
  writePcd((out.path() / "map.pcd").string(), Cloud{});
  const auto empty = evaluateCleanedSequence(sequence, out.str());
  EXPECT_EQ(empty.map.sa, 0.0);
  EXPECT_EQ(empty.map.da, 100.0);
  EXPECT_DOUBLE_EQ(empty.mean_sa, e.mean_sa);  // per scan, from the labels
}

}  // namespace
}  // namespace dor
