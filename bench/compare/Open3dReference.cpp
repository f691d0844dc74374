#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/VoxelGrid.h>

#include <chrono>

#include "Reference.hpp"

namespace dor::bench {

namespace {

// An Open3D cloud and, per point, the index of the original point it came from.
struct Open3dFrame {
  std::shared_ptr<open3d::geometry::PointCloud> cloud = std::make_shared<open3d::geometry::PointCloud>();
  std::vector<int> original;
};

Open3dFrame convert(const Cloud& cloud) {
  Open3dFrame f;
  f.cloud->points_.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    f.cloud->points_.emplace_back(p.x, p.y, p.z);
    f.original.push_back(static_cast<int>(i));
  }
  return f;
}

// The points of `f` at `keep` (indices into f), with their original indices.
Open3dFrame select(const Open3dFrame& f, const std::vector<std::size_t>& keep) {
  Open3dFrame out;
  out.cloud = f.cloud->SelectByIndex(keep);
  out.original.reserve(keep.size());
  for (std::size_t k : keep) out.original.push_back(f.original[k]);
  return out;
}

}  // namespace

MethodResult runOpen3dReference(const FramePair& pair, const PipelineParams& params) {
  MethodResult result;
  std::array<Open3dFrame, 2> input = {convert(*pair.a.cloud), convert(*pair.b.cloud)};
  std::array<Open3dFrame, 2> inliers, rest;
  std::array<std::vector<int>, 2> ground;
  std::array<std::vector<std::vector<int>>, 2> clusters;  // original indices
  std::array<std::vector<char>, 2> changed;
  timed(result.stages, "motion", [&] { input[1].cloud->Transform(pair.b_to_a); });
  timed(result.stages, "outliers", [&] {
    for (int s = 0; s < 2; ++s) {
      const auto [cloud, kept] = input[s].cloud->RemoveStatisticalOutliers(
          static_cast<std::size_t>(params.outliers.k), params.outliers.stddev_mul);
      inliers[s] = select(input[s], kept);
    }
  });
  timed(result.stages, "ground", [&] {
    for (int s = 0; s < 2; ++s) {
      const auto [plane, onPlane] =
          inliers[s].cloud->SegmentPlane(params.ground.distance_threshold, 3, params.ground.max_iterations);
      std::vector<char> isGround(inliers[s].original.size(), 0);
      for (std::size_t k : onPlane) isGround[k] = 1, ground[s].push_back(inliers[s].original[k]);
      std::vector<std::size_t> others;
      for (std::size_t k = 0; k < isGround.size(); ++k)
        if (!isGround[k]) others.push_back(k);
      rest[s] = select(inliers[s], others);
    }
  });
  timed(result.stages, "clusters", [&] {
    for (int s = 0; s < 2; ++s) {
      const std::vector<int> label = rest[s].cloud->ClusterDBSCAN(params.cluster.tolerance, 1);
      std::vector<std::vector<int>> all;
      for (std::size_t k = 0; k < label.size(); ++k) {
        if (label[k] < 0) continue;
        if (static_cast<std::size_t>(label[k]) >= all.size())
          all.resize(static_cast<std::size_t>(label[k]) + 1);
        all[static_cast<std::size_t>(label[k])].push_back(rest[s].original[k]);
      }
      for (auto& c : all)
        if (static_cast<int>(c.size()) >= params.cluster.min_size &&
            static_cast<int>(c.size()) <= params.cluster.max_size)
          clusters[s].push_back(std::move(c));
    }
  });
  timed(result.stages, "change", [&] {
    for (int s = 0; s < 2; ++s) {
      const auto grid = open3d::geometry::VoxelGrid::CreateFromPointCloud(*inliers[1 - s].cloud,
                                                                          params.change.octree.resolution);
      const std::vector<bool> occupied = grid->CheckIfIncluded(rest[s].cloud->points_);
      const std::size_t n = s == 0 ? pair.a.size() : pair.b.size();
      changed[s].assign(n, 0);
      for (std::size_t k = 0; k < occupied.size(); ++k)
        if (!occupied[k]) changed[s][static_cast<std::size_t>(rest[s].original[k])] = 1;
    }
  });
  timed(result.stages, "decision", [&] {
    for (int s = 0; s < 2; ++s) {
      auto& labels = result.labels[s];
      labels.assign(changed[s].size(), static_cast<std::uint8_t>(PointLabel::Noise));
      for (int i : ground[s])
        labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(PointLabel::Ground);
      for (const auto& c : clusters[s]) {
        const auto label = clusterChanged(c, changed[s], params.decision.evidence) ? PointLabel::Dynamic
                                                                                   : PointLabel::Static;
        for (int i : c) labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(label);
      }
    }
  });
  return result;
}

}  // namespace dor::bench
