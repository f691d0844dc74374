#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/core/Params.hpp"

// The pipeline's stages as free functions. Index lists refer to points of the cloud passed in.
namespace dor {

using Indices = std::vector<int>;

Cloud::Ptr transformCloud(const Cloud& cloud, const Eigen::Matrix4d& transform);
Indices finiteIndices(const Cloud& cloud);

struct OutlierResult {
  Indices inliers, outliers;
};
OutlierResult removeOutliers(const Cloud& cloud, const Indices& indices, const OutlierParams& params);

struct GroundResult {
  Indices ground, rest;
  std::vector<Eigen::Vector4f> planes;  // ax + by + cz + d = 0, one per removed plane
  std::vector<std::string> warnings;
};
// `up` is the sensor's up axis in the cloud's coordinates.
GroundResult removeGround(const Cloud& cloud, const Indices& indices, const GroundParams& params,
                          const Eigen::Vector3f& up = Eigen::Vector3f::UnitZ());

std::vector<Indices> extractClusters(const Cloud& cloud, const Indices& indices, const ClusterParams& params);

// For each query point (in `query` order), 1 when its octree leaf (or, with neighbour_voxels,
// its leaf and the 26 around it) holds no point of `reference`, 0 when it does, 2 when it is
// not judged (beyond max_range from `origin`).
enum class Occupancy : std::uint8_t { Present = 0, Displaced = 1, NotJudged = 2 };
std::vector<Occupancy> detectChange(const Cloud& cloud, const Indices& query, const Cloud& reference,
                                    const Indices& referenceIndices, const ChangeParams& params,
                                    const Eigen::Vector3f& origin);

}  // namespace dor
