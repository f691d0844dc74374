#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "dor/core/Params.hpp"
#include "dor/core/Pipeline.hpp"

// The yardsticks dor_compare_bench times DOR against: the paper's pipeline written directly with
// the classes of a point cloud library, with DOR's parameters, and a result DOR's evaluation reads.
namespace dor::bench {

struct StageTime {
  std::string name;
  double ms = 0;
};

struct MethodResult {
  std::array<std::vector<std::uint8_t>, 2> labels;  // dor::PointLabel per ORIGINAL point of A and B
  std::vector<StageTime> stages;                    // in pipeline order, both frames included
};

// The paper's pipeline with PCL's classes as their documentation uses them: transformPointCloud,
// StatisticalOutlierRemoval, SACSegmentation (one near-horizontal plane, RANSAC over every point),
// EuclideanClusterExtraction on a KdTree, OctreePointCloudChangeDetector (a point is changed when
// its leaf is new against the other frame), and a cluster removed whole when at least
// decision.evidence.vacated_share of its points changed. The frames one after the other.
MethodResult runPclReference(const FramePair& pair, const PipelineParams& params);

// The same steps with Open3D: Transform, RemoveStatisticalOutliers, SegmentPlane, ClusterDBSCAN
// (min_points 1: Euclidean clusters), VoxelGrid::CheckIfIncluded as the leaf test, the same
// decision. Clouds are converted to Open3D's before the clock starts. Built only where
// libopen3d-dev is installed (DOR_HAVE_OPEN3D).
MethodResult runOpen3dReference(const FramePair& pair, const PipelineParams& params);

// The decision both references share: a cluster with at least min_cluster_points points is
// dynamic when the share of its points marked in `changed` reaches vacated_share.
bool clusterChanged(const std::vector<int>& members, const std::vector<char>& changed,
                    const EvidenceParams& params);

// Runs `f` and appends its wall time to `stages` as `name`.
template <typename F>
void timed(std::vector<StageTime>& stages, const char* name, F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  stages.push_back(
      {name, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()});
}

}  // namespace dor::bench
