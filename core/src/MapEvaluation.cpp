#include "dor/core/MapEvaluation.hpp"

#include <pcl/common/point_tests.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <unordered_set>

#include "dor/core/PointCloudIO.hpp"
#include "dor/core/SequenceCleaner.hpp"
#include "dor/core/VoxelMap.hpp"

namespace dor {
namespace fs = std::filesystem;
namespace {

double percent(std::size_t part, std::size_t whole) {
  return whole ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 100.0;
}

}  // namespace

SequenceEvaluation evaluateCleanedSequence(const std::shared_ptr<const ScanSequence>& sequence,
                                           const std::string& out) {
  const CleanOptions options = readCleanOptions(out);
  if (options.last >= sequence->size())
    throw std::runtime_error(sequence->source() + ": has " + std::to_string(sequence->size()) +
                             " scans, but the run in " + out + " went to scan " +
                             std::to_string(options.last));
  const VoxelMap grid(options.map_voxel);
  const Frame map = readPcd((fs::path(out) / "map.pcd").string());
  std::unordered_set<VoxelKey, VoxelKeyHash> occupied;
  for (const auto& p : *map.cloud) occupied.insert(grid.keyOf(p.getVector3fMap()));

  const std::size_t count = options.last - options.first + 1;
  for (std::size_t i = options.first; i <= options.last; ++i)
    if (!scanToMap(*sequence, options.first, i))
      throw std::runtime_error(sequence->source() + ": scan " + sequence->scanName(i) + " has no pose");
  std::vector<MapScore> mapParts(count);
  std::vector<std::pair<std::string, Evaluation>> scans(count);
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t k) {
    const std::size_t i = options.first + k;
    const Frame frame = sequence->readScan(i);
    const auto truth = sequence->groundTruth(i);
    if (!truth)
      throw std::runtime_error(sequence->source() + ": no ground truth for scan " + sequence->scanName(i));
    if (truth->size() != frame.size())
      throw std::runtime_error(sequence->source() + ": ground truth of scan " + sequence->scanName(i) +
                               " has " + std::to_string(truth->size()) + " labels for " +
                               std::to_string(frame.size()) + " points");
    const auto labelsPath = (fs::path(out) / "labels" / (sequence->scanName(i) + ".bin")).string();
    const auto labels = readLabels(labelsPath);
    if (labels.size() != frame.size())
      throw std::runtime_error(labelsPath + ": " + std::to_string(labels.size()) + " labels for " +
                               std::to_string(frame.size()) + " points");
    scans[k] = {sequence->scanName(i), evaluate(labels, *truth, frame.cloud.get())};

    const Eigen::Matrix4d toMap = *scanToMap(*sequence, options.first, i);
    MapScore& part = mapParts[k];
    for (std::size_t p = 0; p < frame.size(); ++p) {
      const auto& point = (*frame.cloud)[p];
      if (!pcl::isFinite(point)) continue;
      const bool kept = occupied.count(grid.keyOf(mapPoint(point, toMap))) > 0;
      if (isMovingClass((*truth)[p])) {
        ++part.gt_dynamic;
        part.dynamic_removed += !kept;
      } else {
        ++part.gt_static;
        part.static_kept += kept;
      }
    }
  });

  SequenceEvaluation result;
  result.scans = std::move(scans);
  for (const auto& part : mapParts) {
    result.map.gt_static += part.gt_static;
    result.map.gt_dynamic += part.gt_dynamic;
    result.map.static_kept += part.static_kept;
    result.map.dynamic_removed += part.dynamic_removed;
  }
  result.map.sa = percent(result.map.static_kept, result.map.gt_static);
  result.map.da = percent(result.map.dynamic_removed, result.map.gt_dynamic);
  result.map.aa = std::sqrt(result.map.sa * result.map.da);
  double sumSa = 0, sumDa = 0;
  for (const auto& [name, e] : result.scans) {
    sumSa += e.sa;
    if (e.gt_dynamic == 0) continue;
    sumDa += e.da;
    ++result.scans_with_dynamic;
  }
  result.mean_sa = sumSa / static_cast<double>(count);
  result.mean_da = result.scans_with_dynamic ? sumDa / static_cast<double>(result.scans_with_dynamic) : 100.0;
  result.mean_aa = std::sqrt(result.mean_sa * result.mean_da);
  return result;
}

}  // namespace dor
