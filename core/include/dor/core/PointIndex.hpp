#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "dor/core/Frame.hpp"

namespace dor {

// Nearest-neighbour search over a subset of a cloud. The change stage asks it for one neighbour
// within a bound hundreds of thousands of times, where pcl::search::KdTree's per-query overhead
// dominated; this is a plain k-d tree over a packed copy of the points.
class PointIndex {
 public:
  struct Neighbour {
    int index = -1;  // in the cloud the index was built from; -1: none within the bound
    float distance2 = 0;
  };

  PointIndex(const Cloud& cloud, const Indices& indices);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  // The nearest indexed point no farther than `maxDistance` from `p`.
  Neighbour nearestWithin(const Eigen::Vector3f& p, float maxDistance) const;
  bool empty() const { return points_.empty(); }

  // Interface the k-d tree reads its points through.
  std::size_t kdtree_get_point_count() const { return points_.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return points_[i][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }

 private:
  struct Tree;
  std::vector<Eigen::Vector3f> points_;
  Indices ids_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace dor
