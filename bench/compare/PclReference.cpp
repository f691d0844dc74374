#include <pcl/common/transforms.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/octree/octree_pointcloud_changedetector.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <chrono>
#include <cmath>

#include "Reference.hpp"
#include "dor/core/Stages.hpp"

namespace dor::bench {

bool clusterChanged(const std::vector<int>& members, const std::vector<char>& changed,
                    const EvidenceParams& params) {
  if (static_cast<int>(members.size()) < params.min_cluster_points) return false;
  std::size_t count = 0;
  for (int i : members) count += changed[static_cast<std::size_t>(i)] != 0;
  return static_cast<double>(count) >= params.vacated_share * static_cast<double>(members.size());
}

namespace {

struct PclFrame {
  Cloud::ConstPtr cloud;
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  pcl::IndicesPtr inliers = std::make_shared<pcl::Indices>();
  pcl::IndicesPtr rest = std::make_shared<pcl::Indices>();
  pcl::Indices ground;
  std::vector<pcl::PointIndices> clusters;
  std::vector<char> changed;
};

}  // namespace

MethodResult runPclReference(const FramePair& pair, const PipelineParams& params) {
  MethodResult result;
  std::array<PclFrame, 2> frames;
  timed(result.stages, "motion", [&] {
    frames[0].cloud = pair.a.cloud;
    auto b = std::make_shared<Cloud>();
    pcl::transformPointCloud(*pair.b.cloud, *b, pair.b_to_a.cast<float>());
    frames[1].cloud = b;
    frames[1].up = (pair.b_to_a.topLeftCorner<3, 3>() * Eigen::Vector3d::UnitZ()).cast<float>();
  });
  timed(result.stages, "outliers", [&] {
    for (auto& f : frames) {
      pcl::StatisticalOutlierRemoval<Point> sor;
      sor.setInputCloud(f.cloud);
      const Indices finite = finiteIndices(*f.cloud);  // frames may hold NaNs ("no return")
      sor.setIndices(std::make_shared<pcl::Indices>(finite.begin(), finite.end()));
      sor.setMeanK(params.outliers.k);
      sor.setStddevMulThresh(params.outliers.stddev_mul);
      sor.filter(*f.inliers);
    }
  });
  timed(result.stages, "ground", [&] {
    for (auto& f : frames) {
      pcl::SACSegmentation<Point> seg;
      seg.setOptimizeCoefficients(true);
      seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
      seg.setAxis(f.up);
      seg.setEpsAngle(params.ground.max_tilt_deg * M_PI / 180.0);
      seg.setMethodType(pcl::SAC_RANSAC);
      seg.setDistanceThreshold(params.ground.distance_threshold);
      seg.setMaxIterations(params.ground.max_iterations);
      seg.setInputCloud(f.cloud);
      seg.setIndices(f.inliers);
      pcl::PointIndices plane;
      pcl::ModelCoefficients coefficients;
      seg.segment(plane, coefficients);
      f.ground = plane.indices;
      std::vector<char> isGround(f.cloud->size(), 0);
      for (int i : f.ground) isGround[static_cast<std::size_t>(i)] = 1;
      for (int i : *f.inliers)
        if (!isGround[static_cast<std::size_t>(i)]) f.rest->push_back(i);
    }
  });
  timed(result.stages, "clusters", [&] {
    for (auto& f : frames) {
      auto tree = std::make_shared<pcl::search::KdTree<Point>>();
      tree->setInputCloud(f.cloud, f.rest);
      pcl::EuclideanClusterExtraction<Point> ec;
      ec.setClusterTolerance(params.cluster.tolerance);
      ec.setMinClusterSize(params.cluster.min_size);
      ec.setMaxClusterSize(params.cluster.max_size);
      ec.setSearchMethod(tree);
      ec.setInputCloud(f.cloud);
      ec.setIndices(f.rest);
      ec.extract(f.clusters);
    }
  });
  timed(result.stages, "change", [&] {
    for (int s = 0; s < 2; ++s) {
      PclFrame& self = frames[static_cast<std::size_t>(s)];
      const PclFrame& other = frames[static_cast<std::size_t>(1 - s)];
      pcl::octree::OctreePointCloudChangeDetector<Point> octree(params.change.octree.resolution);
      octree.setInputCloud(other.cloud, other.inliers);
      octree.addPointsFromInputCloud();
      octree.switchBuffers();
      octree.setInputCloud(self.cloud, self.rest);
      octree.addPointsFromInputCloud();
      pcl::Indices fresh;
      octree.getPointIndicesFromNewVoxels(fresh);
      self.changed.assign(self.cloud->size(), 0);
      for (int i : fresh) self.changed[static_cast<std::size_t>(i)] = 1;
    }
  });
  timed(result.stages, "decision", [&] {
    for (int s = 0; s < 2; ++s) {
      const PclFrame& f = frames[static_cast<std::size_t>(s)];
      auto& labels = result.labels[static_cast<std::size_t>(s)];
      labels.assign(f.cloud->size(), static_cast<std::uint8_t>(PointLabel::Noise));
      for (int i : f.ground)
        labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(PointLabel::Ground);
      for (const auto& c : f.clusters) {
        const auto label = clusterChanged(c.indices, f.changed, params.decision.evidence)
                               ? PointLabel::Dynamic
                               : PointLabel::Static;
        for (int i : c.indices) labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(label);
      }
    }
  });
  return result;
}

}  // namespace dor::bench
