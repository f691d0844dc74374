#pragma once

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <vector>

#include "dor/core/Frame.hpp"

namespace dor {

// Nearest-neighbour search over a subset of a cloud. The change stage asks it for one neighbour
// within a bound hundreds of thousands of times, where pcl::search::KdTree's per-query overhead
// dominated; this is a plain k-d tree over a packed copy of the points (a linear search for a
// few dozen points, a small cluster, where building a tree costs more than it saves).
// Many copies of one point would make a search near them visit every copy (a tie with each);
// a search that takes far longer than any ordinary one is redone on a second tree holding each
// point once (built by the first such search).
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
  bool empty() const { return points_.ids.empty(); }

  // Points as the k-d tree reads them.
  struct Points {
    std::vector<Eigen::Vector3f> xyz;
    Indices ids;  // cloud index of each
    std::size_t kdtree_get_point_count() const { return xyz.size(); }
    float kdtree_get_pt(std::size_t i, std::size_t dim) const {
      return xyz[i][static_cast<Eigen::Index>(dim)];
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };

 private:
  struct Tree;
  const Tree& uniqueTree() const;

  Points points_;
  std::unique_ptr<Tree> tree_;
  mutable std::once_flag uniqueOnce_;
  mutable Points unique_;  // each point once
  mutable std::unique_ptr<Tree> uniqueTree_;
};

// The share of `members` of `cloud` within `distance` of a point of `target` once moved by `shift`.
double alignedShare(const Cloud& cloud, const Indices& members, const PointIndex& target,
                    const Eigen::Vector3f& shift, float distance);

}  // namespace dor
