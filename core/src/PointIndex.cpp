#include "dor/core/PointIndex.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace dor {

namespace {

// Ordinary searches consider at most ~150 nodes (nanoflann asks worstDist() once per node it
// considers); one past this budget is among many copies of a point.
constexpr int kBudget = 256;

// Up to this many points (a small cluster registered onto its partner) a linear search beats
// building a tree and searching it.
constexpr std::size_t kLinearSearch = 64;

// Keeps only the nearest point, and starts with the bound as its radius so the search prunes
// everything farther from the start. A point at distance 0 ends the search, as nothing can beat
// it. Past the budget, a search either gives up (to be redone on the tree without copies) or, on
// that tree, skips parts at the current distance to a relative 1e-5 (points all at one distance):
// the point found is then at most that much farther than the nearest.
class NearestWithin {
 public:
  NearestWithin(float radius2, bool giveUp) : radius2_(radius2), giveUp_(giveUp) {}
  bool addPoint(float distance2, std::uint32_t index) {
    if (distance2 <= radius2_) radius2_ = distance2, index_ = static_cast<int>(index);
    return distance2 > 0;
  }
  float worstDist() const {
    if (++considered_ <= kBudget) return radius2_;
    return giveUp_ ? -INFINITY : radius2_ * (1 - 1e-5f);
  }
  bool full() const { return true; }
  int index() const { return index_; }
  bool overBudget() const { return considered_ > kBudget; }

 private:
  float radius2_;
  bool giveUp_;
  int index_ = -1;
  mutable int considered_ = 0;
};

}  // namespace

struct PointIndex::Tree
    : nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointIndex::Points>,
                                          PointIndex::Points, 3, std::uint32_t> {
  explicit Tree(const Points& points)
      : KDTreeSingleIndexAdaptor(3, points, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
};

PointIndex::PointIndex(const Cloud& cloud, const Indices& indices) {
  points_.ids = indices;
  points_.xyz.reserve(indices.size());
  for (int i : indices) points_.xyz.push_back(cloud[static_cast<std::size_t>(i)].getVector3fMap());
  if (points_.xyz.size() > kLinearSearch) tree_ = std::make_unique<Tree>(points_);
}

PointIndex::~PointIndex() = default;

const PointIndex::Tree& PointIndex::uniqueTree() const {
  std::call_once(uniqueOnce_, [this] {
    // Sorted by the coordinates' bits (exact equality, a total order even for NaN), the first of
    // each run of copies kept.
    std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> keyed(points_.xyz.size());
    for (std::size_t n = 0; n < keyed.size(); ++n) {
      std::memcpy(keyed[n].first.data(), points_.xyz[n].data(), sizeof keyed[n].first);
      keyed[n].second = static_cast<std::uint32_t>(n);
    }
    std::sort(keyed.begin(), keyed.end());
    for (std::size_t k = 0; k < keyed.size(); ++k) {
      if (k > 0 && keyed[k].first == keyed[k - 1].first) continue;
      unique_.xyz.push_back(points_.xyz[keyed[k].second]);
      unique_.ids.push_back(points_.ids[keyed[k].second]);
    }
    uniqueTree_ = std::make_unique<Tree>(unique_);
  });
  return *uniqueTree_;
}

PointIndex::Neighbour PointIndex::nearestWithin(const Eigen::Vector3f& p, float maxDistance) const {
  if (empty()) return {};
  const float radius2 = maxDistance * maxDistance;
  if (!tree_) {
    // The first of the nearest, nearer than maxDistance, as the tree's search decides.
    float best = radius2;
    int found = -1;
    for (std::size_t n = 0; n < points_.xyz.size(); ++n) {
      const Eigen::Vector3f& q = points_.xyz[n];
      const float dx = p.x() - q.x(), dy = p.y() - q.y(), dz = p.z() - q.z();
      const float d2 = dx * dx + dy * dy + dz * dz;
      if (d2 < best) best = d2, found = static_cast<int>(n);
    }
    if (found < 0) return {};
    return {points_.ids[static_cast<std::size_t>(found)],
            (points_.xyz[static_cast<std::size_t>(found)] - p).squaredNorm()};
  }
  NearestWithin result(radius2, true);
  const Points* points = &points_;
  // Each search starts on the full tree, so that its answer never depends on which searches ran
  // before it (searches run in parallel); only one among many copies goes on to the other tree.
  tree_->findNeighbors(result, p.data(), nanoflann::SearchParams());
  if (result.overBudget()) {
    result = NearestWithin(radius2, false);
    uniqueTree().findNeighbors(result, p.data(), nanoflann::SearchParams());
    points = &unique_;
  }
  if (result.index() < 0) return {};
  const auto n = static_cast<std::size_t>(result.index());
  return {points->ids[n], (points->xyz[n] - p).squaredNorm()};
}

double alignedShare(const Cloud& cloud, const Indices& members, const PointIndex& target,
                    const Eigen::Vector3f& shift, float distance) {
  int aligned = 0;
  for (int i : members)
    aligned +=
        target.nearestWithin(cloud[static_cast<std::size_t>(i)].getVector3fMap() + shift, distance).index >=
        0;
  return members.empty() ? 0.0 : static_cast<double>(aligned) / static_cast<double>(members.size());
}

}  // namespace dor
