#include "dor/core/SequenceCleaner.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>

#include "dor/core/JsonInteger.hpp"
#include "dor/core/MapVisibility.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Report.hpp"
#include "dor/core/VoxelMap.hpp"

namespace dor {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
constexpr PointLabel kLabels[4] = {PointLabel::Static, PointLabel::Ground, PointLabel::Noise,
                                   PointLabel::Dynamic};

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Where each output of a cleaned sequence lives.
struct Layout {
  fs::path out;
  fs::path config() const { return out / "clean.json"; }
  fs::path velodyne(const std::string& name) const { return out / "velodyne" / (name + ".bin"); }
  fs::path labels(const std::string& name) const { return out / "labels" / (name + ".bin"); }
  fs::path record(const std::string& name) const { return out / "reports" / (name + ".json"); }
};

nlohmann::json toJson(const ScanRecord& r) {
  nlohmann::json labels, stages = nlohmann::json::array();
  for (auto l : kLabels) labels[labelName(l)] = r.labelled[static_cast<int>(l)];
  for (const auto& s : r.stages) stages.push_back({{"name", s.name}, {"ms", s.ms}});
  return {{"scan", r.name},
          {"index", r.index},
          {"neighbour", r.neighbour},
          {"points", r.points},
          {"labels", labels},
          {"kept", r.kept},
          {"clusters", r.clusters},
          {"dynamic_clusters", r.dynamic_clusters},
          {"transform_source", r.transform_source},
          {"resolution", r.resolution},
          {"stages", stages},
          {"total_ms", r.totalMs()},
          {"warnings", r.warnings}};
}

ScanRecord recordFromJson(const nlohmann::json& j) {
  ScanRecord r;
  r.name = j.at("scan").get<std::string>();
  r.index = integerFrom<std::size_t>(j.at("index"), "\"index\"");
  r.neighbour = integerFrom<std::size_t>(j.at("neighbour"), "\"neighbour\"");
  r.points = integerFrom<std::size_t>(j.at("points"), "\"points\"");
  for (auto l : kLabels)
    r.labelled[static_cast<int>(l)] = integerFrom<std::size_t>(j.at("labels").at(labelName(l)), labelName(l));
  r.kept = integerFrom<std::size_t>(j.at("kept"), "\"kept\"");
  r.clusters = integerFrom<int>(j.at("clusters"), "\"clusters\"");
  r.dynamic_clusters = integerFrom<int>(j.at("dynamic_clusters"), "\"dynamic_clusters\"");
  r.transform_source = j.at("transform_source").get<std::string>();
  r.resolution = j.value("resolution", nlohmann::json::object());
  for (const auto& s : j.at("stages")) {
    StageStats stage;
    stage.name = s.at("name").get<std::string>();
    stage.ms = s.at("ms").get<double>();
    r.stages.push_back(stage);
  }
  r.warnings = j.at("warnings").get<std::vector<std::string>>();
  return r;
}

nlohmann::json readJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

void writeJson(const fs::path& path, const nlohmann::json& json) {
  const std::string text = json.dump(2) + "\n";
  writeFileAtomically(path.string(), [&](std::ostream& out) { out << text; });
}

std::uintmax_t sizeOr(const fs::path& path, std::uintmax_t missing) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  return ec ? missing : size;
}

// The scan's record when its outputs are complete: the record is written last, and the files it
// describes have the sizes it names.
std::optional<ScanRecord> completeRecord(const Layout& layout, const std::string& name) {
  std::error_code ec;
  if (!fs::exists(layout.record(name), ec)) return std::nullopt;
  try {
    auto record = recordFromJson(readJson(layout.record(name)));
    if (record.name != name || sizeOr(layout.labels(name), SIZE_MAX) != record.points ||
        sizeOr(layout.velodyne(name), SIZE_MAX) != 16 * record.kept)
      return std::nullopt;
    return record;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable: cleaned again
  }
}

// Temporaries that an interrupted write of this scan left behind (see writeFileAtomically).
void removeStaleTemporaries(const Layout& layout, const std::string& name) {
  for (const auto& file : {layout.velodyne(name), layout.labels(name), layout.record(name)}) {
    const std::string prefix = "." + file.filename().string() + ".tmp";
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(file.parent_path(), ec))
      if (entry.path().filename().string().rfind(prefix, 0) == 0) fs::remove(entry.path(), ec);
  }
}

void refuseInput(const fs::path& target, const std::string& input) {
  std::error_code ec;
  if (fs::exists(target, ec) && fs::exists(input, ec) && fs::equivalent(target, input, ec))
    throw std::runtime_error(target.string() + ": is an input file; choose another output folder");
}

// Asks the observer only whether to cancel: stage messages from many scans at once would mean
// nothing to it.
struct CancelOnly final : ProgressObserver {
  explicit CancelOnly(const ProgressObserver* outer) : outer(outer) {}
  bool cancelRequested() const override { return outer && outer->cancelRequested(); }
  const ProgressObserver* outer;
};

ScanRecord cleanScan(const std::shared_ptr<const ScanSequence>& sequence, const PipelineParams& params,
                     const CleanOptions& options, std::size_t scan, const Layout& layout,
                     const ProgressObserver* observer) {
  ScanRecord record;
  record.index = scan;
  record.neighbour = cleaningNeighbour(scan, options.gap, sequence->size());
  record.name = sequence->scanName(scan);

  auto start = Clock::now();
  InputSpec spec = options.pair;
  spec.kitti.clear();
  spec.sequence = sequence;
  spec.index_a = scan;
  spec.index_b = record.neighbour;
  const FramePair pair = loadFramePair(spec, params.align);
  record.stages.push_back({"load", msSince(start), pair.a.size(), pair.b.size()});

  CancelOnly cancel(observer);
  const PipelineResult result = runPipeline(pair, params, &cancel);
  record.stages.insert(record.stages.end(), result.stages.begin(), result.stages.end());

  start = Clock::now();
  const auto kept = result.staticScene(pair.a, params.keep_noise);
  record.points = pair.a.size();
  for (auto l : kLabels) record.labelled[static_cast<int>(l)] = result.count(result.a, l);
  record.kept = kept->size();
  record.clusters = static_cast<int>(result.clusters.size());
  for (const auto& c : result.clusters) record.dynamic_clusters += c.dynamic && c.frame == 0;
  record.transform_source = pair.transform.source;
  record.resolution = {{"scan", resolutionJson(result.resolution[0])},
                       {"neighbour", resolutionJson(result.resolution[1])}};
  record.warnings = pair.warnings;
  record.warnings.insert(record.warnings.end(), result.warnings.begin(), result.warnings.end());
  for (const auto& path : {layout.velodyne(record.name), layout.labels(record.name)})
    refuseInput(path, pair.a.source);
  writeKittiBin(layout.velodyne(record.name).string(), *kept);
  writeLabels(layout.labels(record.name).string(), result.a.labels);
  record.stages.push_back({"write", msSince(start), record.kept, 0});
  writeJson(layout.record(record.name), toJson(record));  // last: marks the scan complete
  return record;
}

nlohmann::json configJson(const CleanOptions& options, const PipelineParams& params) {
  return {{"input", options.input}, {"first", options.first},         {"last", options.last},
          {"gap", options.gap},     {"map_voxel", options.map_voxel}, {"parameters", toJson(params)}};
}

// Stores what was asked in clean.json, or checks that it is what an earlier run (or another
// shard) asked, so that no folder mixes scans cleaned differently.
void claimFolder(const Layout& layout, const nlohmann::json& config) {
  std::error_code ec;
  for (const char* sub : {"velodyne", "labels", "reports"}) fs::create_directories(layout.out / sub, ec);
  if (!fs::is_directory(layout.out / "reports"))
    throw std::runtime_error(layout.out.string() + ": cannot create output folder");
  if (!fs::exists(layout.config(), ec)) {
    writeJson(layout.config(), config);
    return;
  }
  const auto existing = readJson(layout.config());
  for (const auto& [key, value] : config.items())
    if (!existing.contains(key) || existing.at(key) != value)
      throw std::runtime_error(layout.config().string() + ": this folder holds a run with another '" + key +
                               "'; clean into another folder, or repeat that run's options");
}

// [first, last] of the sequence, checked.
void resolveRange(CleanOptions& options, const ScanSequence& sequence) {
  if (sequence.size() == 0) throw std::runtime_error(sequence.source() + ": no scans");
  options.last = std::min(options.last, sequence.size() - 1);
  if (options.first > options.last)
    throw std::runtime_error(sequence.source() + ": --from " + std::to_string(options.first) +
                             " is past the last scan " + std::to_string(options.last));
  if (!(options.map_voxel > 0)) throw std::invalid_argument("--map-voxel must be positive");
  if (options.shard.count == 0 || options.shard.index >= options.shard.count)
    throw std::invalid_argument("shard index must be below the shard count");
  cleaningNeighbour(options.first, options.gap, sequence.size());  // throws when there is none
}

nlohmann::json mergedReport(const CleanOptions& options, const PipelineParams& params,
                            const std::vector<ScanRecord>& records, const MergeSummary& merged,
                            const MergeOptions& merge) {
  nlohmann::json report = configJson(options, params);
  std::size_t labelled[4] = {0, 0, 0, 0};
  std::size_t points = 0, kept = 0, withWarnings = 0;
  int clusters = 0, dynamicClusters = 0;
  nlohmann::json scans = nlohmann::json::array();
  for (const auto& r : records) {
    points += r.points;
    kept += r.kept;
    for (int l = 0; l < 4; ++l) labelled[l] += r.labelled[l];
    clusters += r.clusters;
    dynamicClusters += r.dynamic_clusters;
    withWarnings += !r.warnings.empty();
    scans.push_back(toJson(r));
  }
  nlohmann::json labels, stageTimes = nlohmann::json::array();
  for (auto l : kLabels) labels[labelName(l)] = labelled[static_cast<int>(l)];
  double total = 0;
  for (const auto& s : sumStages(records)) {
    stageTimes.push_back({{"name", s.name}, {"ms", s.ms}});
    total += s.ms;
  }
  report["totals"] = {{"scans", records.size()},
                      {"points", points},
                      {"labels", labels},
                      {"kept", kept},
                      {"clusters", clusters},
                      {"dynamic_clusters", dynamicClusters},
                      {"scans_with_warnings", withWarnings},
                      {"stages", stageTimes},
                      {"total_ms", total}};
  report["map"] = {{"file", "map.pcd"},
                   {"points", merged.map_points},
                   {"vote", merge.map_vote},
                   {"voted_out", merged.voted_out},
                   {"seen_through", merge.map_seen_through},
                   {"seen_through_out", merged.seen_through},
                   {"sighting_range", merge.sighting_range}};
  report["dynamic_map"] = {{"file", "dynamic_map.pcd"}, {"points", merged.dynamic_map_points}};
  report["warnings"] = merged.warnings;
  report["scans"] = scans;
  return report;
}

}  // namespace

Shard parseShard(const std::string& text) {
  Shard shard;
  const auto slash = text.find('/');
  const auto number = [&](std::size_t from, std::size_t to, std::size_t& value) {
    const char* end = text.data() + to;
    const auto r = std::from_chars(text.data() + from, end, value);
    return r.ec == std::errc() && r.ptr == end && to > from;
  };
  if (slash == std::string::npos || !number(0, slash, shard.index) ||
      !number(slash + 1, text.size(), shard.count) || shard.count == 0 || shard.index >= shard.count)
    throw std::invalid_argument("--shard: expected K/N with 0 <= K < N, got '" + text + "'");
  return shard;
}

std::vector<StageStats> sumStages(const std::vector<ScanRecord>& records) {
  std::vector<StageStats> sums;
  for (const auto& r : records)
    for (const auto& s : r.stages) {
      auto found = std::find_if(sums.begin(), sums.end(), [&](const auto& t) { return t.name == s.name; });
      if (found == sums.end()) found = sums.insert(sums.end(), StageStats{s.name});
      found->ms += s.ms;
    }
  return sums;
}

double ScanRecord::totalMs() const {
  double total = 0;
  for (const auto& s : stages) total += s.ms;
  return total;
}

std::size_t cleaningNeighbour(std::size_t scan, std::size_t gap, std::size_t sequenceSize) {
  if (gap == 0) throw std::invalid_argument("--gap must be at least 1");
  if (scan + gap < sequenceSize) return scan + gap;
  if (scan >= gap && scan < sequenceSize) return scan - gap;
  throw std::invalid_argument("scan " + std::to_string(scan) + " has no neighbour " + std::to_string(gap) +
                              " scans away in a sequence of " + std::to_string(sequenceSize));
}

CleanSummary cleanSequence(const std::shared_ptr<const ScanSequence>& sequence, const PipelineParams& params,
                           const CleanOptions& asked, const std::string& out, CleanObserver* observer) {
  if (const auto problems = params.validate(); !problems.empty())
    throw std::invalid_argument(problems.front());
  CleanOptions options = asked;
  resolveRange(options, *sequence);
  const Layout layout{out};
  std::error_code ec;
  if (fs::exists(sequence->source(), ec) && fs::exists(out, ec) &&
      fs::equivalent(out, sequence->source(), ec))
    throw std::runtime_error(out + ": is the input sequence's folder; choose another output folder");
  claimFolder(layout, configJson(options, params));

  std::vector<std::size_t> scans;
  for (std::size_t i = options.first + options.shard.index; i <= options.last; i += options.shard.count)
    scans.push_back(i);
  std::vector<std::optional<ScanRecord>> records(scans.size());
  std::vector<std::pair<std::size_t, std::string>> failures;  // position in `scans`, message
  std::atomic<bool> cancelled{false};
  std::mutex reporting;
  std::size_t done = 0, skippedCount = 0;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, scans.size(), 1), [&](const auto& range) {
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      if (cancelled || (observer && observer->cancelRequested())) {
        cancelled = true;
        return;
      }
      const std::string name = sequence->scanName(scans[k]);
      auto record = completeRecord(layout, name);
      const bool skipped = record.has_value();
      if (!skipped) {
        try {
          removeStaleTemporaries(layout, name);
          record = cleanScan(sequence, params, options, scans[k], layout, observer);
        } catch (const Cancelled&) {
          cancelled = true;
          return;
        } catch (const std::exception& e) {
          const std::lock_guard lock(reporting);
          failures.emplace_back(k, e.what());
          continue;
        }
      }
      records[k] = record;
      const std::lock_guard lock(reporting);
      ++done;
      skippedCount += skipped;
      if (observer) observer->scanFinished(*record, skipped, done, scans.size());
    }
  });
  if (!failures.empty()) {
    const auto first = std::min_element(failures.begin(), failures.end());
    throw std::runtime_error(
        first->second +
        (failures.size() > 1 ? " (and " + std::to_string(failures.size() - 1) + " more scans failed)" : ""));
  }
  if (cancelled) throw Cancelled{};
  CleanSummary summary;
  for (const auto& r : records) summary.records.push_back(*r);
  summary.skipped = skippedCount;
  summary.cleaned = done - skippedCount;
  return summary;
}

std::optional<Eigen::Matrix4d> scanToMap(const ScanSequence& sequence, std::size_t first, std::size_t scan) {
  const auto from = sequence.pose(scan), to = sequence.pose(first);
  if (!from || !to) return std::nullopt;
  if (scan == first) return Eigen::Matrix4d::Identity();
  return to->inverse() * *from;
}

CleanOptions readCleanOptions(const std::string& out) {
  const Layout layout{out};
  const auto config = readJson(layout.config());
  CleanOptions options;
  try {
    options.input = config.at("input");
    options.first = integerFrom<std::size_t>(config.at("first"), "\"first\"");
    options.last = integerFrom<std::size_t>(config.at("last"), "\"last\"");
    options.gap = integerFrom<std::size_t>(config.at("gap"), "\"gap\"");
    options.map_voxel = config.at("map_voxel").get<double>();
  } catch (const std::exception& e) {
    throw std::runtime_error(layout.config().string() + ": " + e.what());
  }
  return options;
}

PipelineParams readCleanParams(const std::string& out) {
  const Layout layout{out};
  const auto config = readJson(layout.config());
  try {
    return paramsFromJson(config.at("parameters"));
  } catch (const std::exception& e) {
    throw std::runtime_error(layout.config().string() + ": " + e.what());
  }
}

MergeSummary mergeCleanedSequence(const std::shared_ptr<const ScanSequence>& sequence, const std::string& out,
                                  const MergeOptions& merge) {
  for (const auto& [name, share] :
       {std::pair{"--map-vote", merge.map_vote}, std::pair{"--map-seen-through", merge.map_seen_through}})
    if (!(share >= 0 && share <= 1))
      throw std::invalid_argument(std::string(name) + " must lie in [0, 1], not " + std::to_string(share));
  const Layout layout{out};
  const CleanOptions options = readCleanOptions(out);
  const PipelineParams params = readCleanParams(out);
  if (options.last >= sequence->size())
    throw std::runtime_error(sequence->source() + ": has " + std::to_string(sequence->size()) +
                             " scans, but " + layout.config().string() + " names scan " +
                             std::to_string(options.last));
  MergeSummary summary;
  std::vector<ScanRecord> records;
  std::vector<std::string> missing;
  for (std::size_t i = options.first; i <= options.last; ++i) {
    const std::string name = sequence->scanName(i);
    if (auto record = completeRecord(layout, name))
      records.push_back(std::move(*record));
    else
      missing.push_back(name);
  }
  if (!missing.empty())
    throw std::runtime_error(out + ": " + std::to_string(missing.size()) + " of " +
                             std::to_string(options.last - options.first + 1) +
                             " scans are not cleaned yet (the first is " + missing.front() +
                             "); run the remaining shards, then merge");
  summary.scans = records.size();

  bool posed = true;
  for (std::size_t i = options.first; i <= options.last && posed; ++i)
    posed = scanToMap(*sequence, options.first, i).has_value();
  if (posed) {
    VoxelMap staticMap(options.map_voxel), dynamicMap(options.map_voxel);
    struct Split {
      Eigen::Matrix4d toMap = Eigen::Matrix4d::Identity();
      Cloud::Ptr kept, removed;
    };
    const auto split = [&](std::size_t i) {
      const Frame frame = sequence->readScan(i);
      const auto path = layout.labels(sequence->scanName(i)).string();
      PipelineResult labelled;
      labelled.a.labels = readLabels(path);
      if (labelled.a.labels.size() != frame.size())
        throw std::runtime_error(path + ": " + std::to_string(labelled.a.labels.size()) + " labels for the " +
                                 std::to_string(frame.size()) + " points of " + frame.source);
      return Split{*scanToMap(*sequence, options.first, i), labelled.staticScene(frame, params.keep_noise),
                   labelled.removedPoints(frame, params.keep_noise)};
    };
    // Scans are read and split in parallel, a batch at a time, and added to the maps in order on
    // this thread, so that the sums (and so the bytes of the maps) do not depend on the threads.
    // A parallel_for rather than a parallel_pipeline: ThreadSanitizer sees the order libtbb gives
    // the one and not the other, whose serial stages it reports as races.
    const std::size_t batch = 2 * static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
    std::vector<Split> splits;
    for (std::size_t first = options.first; first <= options.last; first += batch) {
      splits.assign(std::min(batch, options.last - first + 1), Split{});
      tbb::parallel_for(std::size_t{0}, splits.size(), [&](std::size_t k) { splits[k] = split(first + k); });
      for (const Split& s : splits) {
        staticMap.add(*s.kept, s.toMap);
        dynamicMap.add(*s.removed, s.toMap);
      }
    }
    const auto notVotedOut = [&](const VoxelKey& voxel, std::uint32_t kept) {
      const double removed = dynamicMap.count(voxel);
      return !(merge.map_vote > 0 && removed >= merge.map_vote * (removed + kept));
    };
    auto staticCloud = staticMap.cloud(notVotedOut);
    summary.voted_out = staticMap.size() - staticCloud->size();
    if (merge.map_seen_through > 0) {
      const auto sightings = countSightings(*staticCloud, *sequence, options.first, options.last,
                                            params.change, merge.sighting_range);
      auto seen = std::make_shared<Cloud>();
      for (std::size_t i = 0; i < staticCloud->size(); ++i) {
        const double through = sightings[i].through, at = sightings[i].at;
        if (through < 2 || through < merge.map_seen_through * (through + at))
          seen->push_back((*staticCloud)[i]);
      }
      summary.seen_through = staticCloud->size() - seen->size();
      staticCloud = seen;
    }
    const auto dynamicCloud = dynamicMap.cloud();
    writePcd((layout.out / "map.pcd").string(), *staticCloud);
    writePcd((layout.out / "dynamic_map.pcd").string(), *dynamicCloud);
    summary.map_points = staticCloud->size();
    summary.dynamic_map_points = dynamicCloud->size();
  } else {
    summary.warnings.push_back(sequence->source() +
                               ": no pose for every scan; map.pcd and dynamic_map.pcd need them and were "
                               "not written");
  }
  writeJson(layout.out / "report.json", mergedReport(options, params, records, summary, merge));
  return summary;
}

}  // namespace dor
