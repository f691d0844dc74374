#include "dor/core/VoxelMap.hpp"

#include <pcl/common/point_tests.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace dor {

VoxelMap::VoxelMap(double voxel) : voxel_(voxel) {
  if (!(voxel > 0) || !std::isfinite(voxel))
    throw std::invalid_argument("voxel size must be positive, not " + std::to_string(voxel));
}

std::int32_t VoxelMap::cell(float v) const {
  const double k = std::floor(static_cast<double>(v) / voxel_);
  if (!(std::abs(k) < 2e9)) throw std::out_of_range("point too far from the map origin for its voxels");
  return static_cast<std::int32_t>(k);
}

VoxelKey VoxelMap::keyOf(const Eigen::Vector3f& p) const {
  return {cell(p.x()), cell(p.y()), cell(p.z())};
}

Eigen::Vector3f mapPoint(const Point& p, const Eigen::Matrix4d& toMap) {
  return (toMap.topLeftCorner<3, 3>() * Eigen::Vector3d(p.x, p.y, p.z) + toMap.topRightCorner<3, 1>())
      .cast<float>();
}

void VoxelMap::add(const Cloud& cloud, const Eigen::Matrix4d& toMap) {
  for (const auto& p : cloud) {
    if (!pcl::isFinite(p)) continue;
    const Eigen::Vector3f q = mapPoint(p, toMap);
    auto& sum = voxels_[keyOf(q)];
    sum.x += q.x(), sum.y += q.y(), sum.z += q.z();
    sum.intensity += p.intensity;
    ++sum.count;
  }
}

std::uint32_t VoxelMap::count(const VoxelKey& voxel) const {
  const auto found = voxels_.find(voxel);
  return found == voxels_.end() ? 0 : found->second.count;
}

Cloud::Ptr VoxelMap::cloud(const std::function<bool(const VoxelKey&, std::uint32_t)>& keep) const {
  std::vector<std::pair<VoxelKey, const Sum*>> ordered;
  ordered.reserve(voxels_.size());
  for (const auto& [key, sum] : voxels_)
    if (!keep || keep(key, sum.count)) ordered.emplace_back(key, &sum);
  std::sort(ordered.begin(), ordered.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
  auto out = std::make_shared<Cloud>();
  out->reserve(ordered.size());
  for (const auto& [key, sum] : ordered) {
    Point p;
    Eigen::Vector3f mean(static_cast<float>(sum->x / sum->count), static_cast<float>(sum->y / sum->count),
                         static_cast<float>(sum->z / sum->count));
    // Rounding may leave a mean on a face of its voxel, just outside; step it back in so that
    // keyOf() of a map point names its voxel.
    const std::int32_t cells[3] = {key.x, key.y, key.z};
    for (int axis = 0; axis < 3; ++axis) {
      const auto centre = static_cast<float>((cells[axis] + 0.5) * voxel_);
      while (cell(mean[axis]) != cells[axis]) mean[axis] = std::nextafter(mean[axis], centre);
    }
    p.x = mean.x(), p.y = mean.y(), p.z = mean.z();
    p.intensity = static_cast<float>(sum->intensity / sum->count);
    out->push_back(p);
  }
  return out;
}

}  // namespace dor
