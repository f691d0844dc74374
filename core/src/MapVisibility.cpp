#include "dor/core/MapVisibility.hpp"

#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "dor/core/ScanResolution.hpp"
#include "dor/core/SequenceCleaner.hpp"
#include "dor/core/Stages.hpp"
#include "dor/core/VoxelMap.hpp"

namespace dor {
namespace {

// The map's points in square tiles as wide as the lookup range, so that a scan visits only the
// 3x3 tiles around it rather than the whole map.
class Tiles {
 public:
  Tiles(const Cloud& map, double edge) : edge_(edge) {
    for (std::size_t i = 0; i < map.size(); ++i) tiles_[key(map[i].getVector3fMap())].push_back(i);
  }
  template <typename Visit>
  void around(const Eigen::Vector3f& p, Visit visit) const {
    const VoxelKey centre = key(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto found = tiles_.find({centre.x + dx, centre.y + dy, 0});
        if (found == tiles_.end()) continue;
        for (std::size_t i : found->second) visit(i);
      }
  }

 private:
  VoxelKey key(const Eigen::Vector3f& p) const {
    return {static_cast<std::int32_t>(std::floor(p.x() / edge_)),
            static_cast<std::int32_t>(std::floor(p.y() / edge_)), 0};
  }
  double edge_;
  std::unordered_map<VoxelKey, std::vector<std::size_t>, VoxelKeyHash> tiles_;
};

}  // namespace

std::vector<Sightings> countSightings(const Cloud& map, const ScanSequence& sequence, std::size_t first,
                                      std::size_t last, const ChangeParams& params, double range) {
  if (!(range > 0)) throw std::invalid_argument("the sighting range must be positive");
  const Tiles tiles(map, range);
  std::vector<std::atomic<std::uint32_t>> through(map.size()), at(map.size());
  tbb::parallel_for(first, last + 1, [&](std::size_t scan) {
    const auto toMap = scanToMap(sequence, first, scan);
    if (!toMap)
      throw std::runtime_error(sequence.source() + ": scan " + sequence.scanName(scan) + " has no pose");
    const Frame frame = sequence.readScan(scan);
    const Eigen::Matrix4d fromMap = toMap->inverse();
    const Eigen::Vector3f originInMap =
        (toMap->topLeftCorner<3, 3>() * frame.sensor_origin.cast<double>() + toMap->topRightCorner<3, 1>())
            .cast<float>();
    Cloud query;
    std::vector<std::size_t> mapIndex;
    tiles.around(originInMap, [&](std::size_t i) {
      if ((map[i].getVector3fMap() - originInMap).squaredNorm() > range * range) return;
      Point p = map[i];
      p.getVector3fMap() = mapPoint(p, fromMap);
      query.push_back(p);
      mapIndex.push_back(i);
    });
    Indices all(query.size());
    for (std::size_t q = 0; q < all.size(); ++q) all[q] = static_cast<int>(q);
    const Indices returns = finiteIndices(*frame.cloud);
    const auto resolution =
        resolutionFor(estimateResolution(*frame.cloud, returns, frame.sensor_origin), params.visibility);
    const auto evidence = visibilityChange(query, all, *frame.cloud, returns, params, frame.sensor_origin,
                                           frame.sensor_origin, resolution);
    for (std::size_t q = 0; q < evidence.size(); ++q) {
      if (evidence[q] == Evidence::Vacated) ++through[mapIndex[q]];
      if (evidence[q] == Evidence::Matched) ++at[mapIndex[q]];
    }
  });
  std::vector<Sightings> sightings(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) sightings[i] = {through[i].load(), at[i].load()};
  return sightings;
}

}  // namespace dor
