#include "dor/core/PointIndex.hpp"

#include <nanoflann.hpp>

namespace dor {

namespace {

// Keeps only the nearest point, and starts with the bound as its radius so the search prunes
// everything farther from the start.
class NearestWithin {
 public:
  explicit NearestWithin(float radius2) : radius2_(radius2) {}
  bool addPoint(float distance2, std::uint32_t index) {
    if (distance2 <= radius2_) radius2_ = distance2, index_ = static_cast<int>(index);
    return true;
  }
  float worstDist() const { return radius2_; }
  bool full() const { return true; }
  int index() const { return index_; }

 private:
  float radius2_;
  int index_ = -1;
};

}  // namespace

struct PointIndex::Tree : nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointIndex>,
                                                              PointIndex, 3, std::uint32_t> {
  using KDTreeSingleIndexAdaptor::KDTreeSingleIndexAdaptor;
};

PointIndex::PointIndex(const Cloud& cloud, const Indices& indices) : ids_(indices) {
  points_.reserve(indices.size());
  for (int i : indices) points_.push_back(cloud[static_cast<std::size_t>(i)].getVector3fMap());
  tree_ = std::make_unique<Tree>(3, *this, nanoflann::KDTreeSingleIndexAdaptorParams(16));
}

PointIndex::~PointIndex() = default;

PointIndex::Neighbour PointIndex::nearestWithin(const Eigen::Vector3f& p, float maxDistance) const {
  if (points_.empty()) return {};
  NearestWithin result(maxDistance * maxDistance);
  tree_->findNeighbors(result, p.data(), nanoflann::SearchParams());
  if (result.index() < 0) return {};
  const auto n = static_cast<std::size_t>(result.index());
  return {ids_[n], (points_[n] - p).squaredNorm()};
}

}  // namespace dor
