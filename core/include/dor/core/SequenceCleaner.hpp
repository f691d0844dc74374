#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dor/core/Inputs.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/Progress.hpp"
#include "dor/core/ScanSequence.hpp"

namespace dor {

// Cleaning a whole sequence, scan by scan, into a folder OUT:
//   clean.json              what was asked: input, range, parameters (shared by every shard)
//   velodyne/NAME.bin       the static scene of each scan (KITTI .bin, the scan's own frame)
//   labels/NAME.bin         one uint8 PointLabel per original point of the scan
//   reports/NAME.json       the scan's counts, times and warnings; written last, so its presence
//                           (with outputs of the sizes it names) marks the scan complete
//   map.pcd, dynamic_map.pcd, report.json   built by mergeCleanedSequence once all are complete
// Every file goes through a temporary name, so an interrupted run leaves complete scans and
// nothing half-written; a re-run skips the complete ones and gives the same bytes.

// Shard `index` of `count` takes every count-th scan of the range, from the index-th.
struct Shard {
  std::size_t index = 0, count = 1;
};
// "K/N" with 0 <= K < N. Throws std::invalid_argument.
Shard parseShard(const std::string& text);

struct CleanOptions {
  std::size_t first = 0;
  std::size_t last = SIZE_MAX;  // inclusive; clamped to the sequence's last scan
  std::size_t gap = 1;          // scans between a scan and the one it is cleaned against, >= 1
  double map_voxel = 0.1;       // m, voxel edge of map.pcd and dynamic_map.pcd, > 0
  Shard shard;
  // How each pair is assembled (registration when the sequence has no poses, sensor origin); the
  // sequence and the scan indices are filled in per scan.
  InputSpec pair;
  // How the front end opened the sequence, stored in clean.json so that a merge can open it
  // again (the core does not read it).
  nlohmann::json input = nlohmann::json::object();
};

// What cleaning one scan gave; the content of reports/NAME.json.
struct ScanRecord {
  std::size_t index = 0, neighbour = 0;
  std::string name;
  std::size_t points = 0;
  std::size_t labelled[4] = {0, 0, 0, 0};  // points per PointLabel
  std::size_t kept = 0;                    // finite points written to velodyne/NAME.bin
  int clusters = 0, dynamic_clusters = 0;
  std::string transform_source;
  nlohmann::json resolution;  // {"scan": ..., "neighbour": ...}: each frame's sampling, as in report.json
  std::vector<StageStats> stages;  // "load", the pipeline's stages, "write"
  std::vector<std::string> warnings;

  double totalMs() const;
};

// Each stage's time summed over the records, by name, in the order the stages run.
std::vector<StageStats> sumStages(const std::vector<ScanRecord>& records);

// The scan each scan is cleaned against: `gap` scans later, or earlier for the last ones.
// (The third-scan option will clean against both neighbours; this is where it goes.)
std::size_t cleaningNeighbour(std::size_t scan, std::size_t gap, std::size_t sequenceSize);

// Reports each finished scan; cancelRequested() is asked before each scan and between stages.
// Calls come from worker threads, one at a time.
class CleanObserver : public ProgressObserver {
 public:
  virtual void scanFinished(const ScanRecord& /*record*/, bool /*skipped*/, std::size_t /*done*/,
                            std::size_t /*total*/) {}
};

struct CleanSummary {
  std::vector<ScanRecord> records;  // this shard's scans, in order
  std::size_t cleaned = 0, skipped = 0;
};

// Cleans this shard's scans of the range (in parallel, TBB), skipping complete ones. Throws
// std::runtime_error "<path>: <problem>" for a bad input or an OUT holding a run with other
// options, after finishing the scans it can; dor::Cancelled when the observer cancels.
CleanSummary cleanSequence(const std::shared_ptr<const ScanSequence>& sequence, const PipelineParams& params,
                           const CleanOptions& options, const std::string& out,
                           CleanObserver* observer = nullptr);

struct MergeSummary {
  std::size_t scans = 0;
  std::size_t map_points = 0, dynamic_map_points = 0;
  std::size_t voted_out = 0, seen_through = 0;  // voxels left out of map.pcd, by each rule
  std::vector<std::string> warnings;
};

// Maps points of `scan` into the frame of scan `first` through the sequence's poses (exactly
// the identity for the first scan itself); none when either has no pose.
std::optional<Eigen::Matrix4d> scanToMap(const ScanSequence& sequence, std::size_t first, std::size_t scan);

// The options a run in `out` was started with (from clean.json). Throws naming the file.
CleanOptions readCleanOptions(const std::string& out);
PipelineParams readCleanParams(const std::string& out);

// How the map judges its voxels as a whole, so that an object missed in a few scans leaves no
// trail where the other scans removed it or saw through it.
struct MergeOptions {
  // A voxel leaves map.pcd when at least this share of the points that fell in it, over all the
  // scans, were removed. [0, 1]; 0: off.
  double map_vote = 0.1;
  // A voxel leaves map.pcd when at least two scans saw through it (see countSightings) and they
  // are at least this share of the scans that saw through it or saw it there. [0, 1]; 0: off.
  double map_seen_through = 0.5;
  double sighting_range = 50;  // m, scans farther from a voxel do not judge it
};

// Builds map.pcd and dynamic_map.pcd (every scan's static and removed points in the first scan's
// frame through the sequence's poses, averaged per voxel; map.pcd without the voxels that
// `merge` leaves out) and report.json from the per-scan outputs. Throws naming the first scan
// that is not complete yet.
MergeSummary mergeCleanedSequence(const std::shared_ptr<const ScanSequence>& sequence, const std::string& out,
                                  const MergeOptions& merge = {});

}  // namespace dor
