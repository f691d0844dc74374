#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <unordered_map>

#include "dor/core/Frame.hpp"

namespace dor {

// Integer coordinates of a voxel: floor(coordinate / edge) on each axis.
struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator<(const VoxelKey& o) const { return x != o.x ? x < o.x : y != o.y ? y < o.y : z < o.z; }
};

struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& k) const {
    // Large primes spread neighbouring voxels over the table (Teschner et al. 2003).
    return static_cast<std::size_t>(static_cast<std::uint32_t>(k.x) * 73856093u ^
                                    static_cast<std::uint32_t>(k.y) * 19349663u ^
                                    static_cast<std::uint32_t>(k.z) * 83492791u);
  }
};

// Points of many scans, each brought into one map frame, averaged per voxel. The result does
// not depend on how the work was split, only on the order in which scans are added.
class VoxelMap {
 public:
  explicit VoxelMap(double voxel);  // m, edge of a voxel, > 0

  double voxel() const { return voxel_; }
  // The voxel a point falls in. A point of cloud() falls in the voxel it stands for.
  VoxelKey keyOf(const Eigen::Vector3f& p) const;
  // Adds the finite points of `cloud`, mapped by `toMap` (its frame to the map frame).
  void add(const Cloud& cloud, const Eigen::Matrix4d& toMap);
  std::size_t size() const { return voxels_.size(); }
  std::uint32_t count(const VoxelKey& voxel) const;  // points added to it
  // One point per voxel, ordered by voxel: the mean position and intensity of its points; only
  // the voxels `keep` accepts (given the voxel and its point count) when it is given.
  Cloud::Ptr cloud(const std::function<bool(const VoxelKey&, std::uint32_t)>& keep = {}) const;

 private:
  struct Sum {
    double x = 0, y = 0, z = 0, intensity = 0;
    std::uint32_t count = 0;
  };
  std::int32_t cell(float coordinate) const;

  double voxel_;
  std::unordered_map<VoxelKey, Sum, VoxelKeyHash> voxels_;
};

// A point mapped by `toMap`, rounded to float as VoxelMap::add does.
Eigen::Vector3f mapPoint(const Point& p, const Eigen::Matrix4d& toMap);

}  // namespace dor
