#include "dor/core/Stages.hpp"

#include "dor/core/PointIndex.hpp"

#include <pcl/common/transforms.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/octree/octree_search.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cmath>

namespace dor {

Cloud::Ptr transformCloud(const Cloud& cloud, const Eigen::Matrix4d& transform) {
  auto out = std::make_shared<Cloud>();
  pcl::transformPointCloud(cloud, *out, transform.cast<float>(), true);
  return out;
}

Indices finiteIndices(const Cloud& cloud) {
  Indices indices;
  indices.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (pcl::isFinite(cloud[i])) indices.push_back(static_cast<int>(i));
  return indices;
}

OutlierResult removeOutliers(const Cloud& cloud, const Indices& indices, const OutlierParams& params) {
  OutlierResult result;
  if (!params.enabled || indices.size() <= static_cast<std::size_t>(params.k)) {
    result.inliers = indices;
    return result;
  }
  pcl::StatisticalOutlierRemoval<Point> sor(true);
  sor.setInputCloud(cloud.makeShared());
  sor.setIndices(std::make_shared<pcl::Indices>(indices.begin(), indices.end()));
  sor.setMeanK(params.k);
  sor.setStddevMulThresh(params.stddev_mul);
  pcl::Indices inliers;
  sor.filter(inliers);
  result.inliers.assign(inliers.begin(), inliers.end());
  const auto removed = sor.getRemovedIndices();
  result.outliers.assign(removed->begin(), removed->end());
  return result;
}

GroundResult removeGround(const Cloud& cloud, const Indices& indices, const GroundParams& params,
                          const Eigen::Vector3f& up) {
  GroundResult result;
  result.rest = indices;
  if (!params.enabled || params.max_planes == 0) return result;
  const auto shared = cloud.makeShared();
  pcl::SACSegmentation<Point> seg;
  seg.setOptimizeCoefficients(true);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(params.distance_threshold);
  seg.setMaxIterations(params.max_iterations);
  if (params.horizontal_only) {
    seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    seg.setAxis(up);
    seg.setEpsAngle(params.max_tilt_deg * M_PI / 180.0);
  } else {
    seg.setModelType(pcl::SACMODEL_PLANE);
  }
  seg.setInputCloud(shared);
  std::vector<char> isGround(cloud.size(), 0);
  for (int plane = 0; plane < params.max_planes; ++plane) {
    if (result.rest.size() < static_cast<std::size_t>(params.min_plane_points)) break;
    // RANSAC finds the plane on an even sample; every point is then tested against it and the
    // plane refitted to all its inliers. Scoring hypotheses on every point would cost ~10x more
    // for the same plane.
    constexpr std::size_t kSample = 20000;
    const std::size_t stride = std::max<std::size_t>(1, result.rest.size() / kSample);
    auto sample = std::make_shared<pcl::Indices>();
    for (std::size_t k = 0; k < result.rest.size(); k += stride) sample->push_back(result.rest[k]);
    seg.setIndices(sample);
    pcl::PointIndices sampleInliers;
    pcl::ModelCoefficients coefficients;
    seg.segment(sampleInliers, coefficients);
    if (coefficients.values.size() != 4) break;
    Eigen::Vector4f model(coefficients.values[0], coefficients.values[1], coefficients.values[2],
                          coefficients.values[3]);
    pcl::SampleConsensusModelPlane<Point> planeModel(shared, false);
    auto inliers = std::make_shared<pcl::Indices>();
    for (int pass = 0; pass < 2; ++pass) {
      inliers->clear();
      for (int i : result.rest)
        if (std::abs(model.head<3>().dot(cloud[static_cast<std::size_t>(i)].getVector3fMap()) + model[3]) <=
            params.distance_threshold)
          inliers->push_back(i);
      if (pass == 1 || inliers->size() < 3) break;
      Eigen::VectorXf refined;
      planeModel.optimizeModelCoefficients(*inliers, model, refined);
      model = refined.head<4>();
    }
    if (inliers->size() < static_cast<std::size_t>(params.min_plane_points)) break;
    result.planes.push_back(model);
    for (int i : *inliers) isGround[static_cast<std::size_t>(i)] = 1;
    Indices rest;
    rest.reserve(result.rest.size() - inliers->size());
    for (int i : result.rest) (isGround[static_cast<std::size_t>(i)] ? result.ground : rest).push_back(i);
    result.rest.swap(rest);
  }
  if (result.planes.empty()) result.warnings.push_back("no ground plane found");
  return result;
}

std::vector<Indices> extractClusters(const Cloud& cloud, const Indices& indices,
                                     const ClusterParams& params) {
  std::vector<Indices> clusters;
  if (indices.empty()) return clusters;
  const auto shared = cloud.makeShared();
  const auto subset = std::make_shared<pcl::Indices>(indices.begin(), indices.end());
  auto tree = std::make_shared<pcl::search::KdTree<Point>>();
  tree->setInputCloud(shared, subset);
  pcl::EuclideanClusterExtraction<Point> ec;
  ec.setClusterTolerance(params.tolerance);
  ec.setMinClusterSize(params.min_size);
  ec.setMaxClusterSize(params.max_size);
  ec.setSearchMethod(tree);
  ec.setInputCloud(shared);
  ec.setIndices(subset);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  clusters.reserve(found.size());
  for (const auto& c : found) clusters.emplace_back(c.indices.begin(), c.indices.end());
  return clusters;
}

namespace {

// Outside the judged range: beyond max_range, or so near that it is the vehicle itself.
bool outsideJudgedRange(const Point& p, const Eigen::Vector3f& origin, const ChangeParams& params) {
  const double range2 = (p.getVector3fMap() - origin).squaredNorm();
  return range2 < params.min_range * params.min_range ||
         (params.max_range > 0 && range2 > params.max_range * params.max_range);
}

}  // namespace

std::vector<Evidence> octreeChange(const Cloud& cloud, const Indices& query, const Cloud& reference,
                                   const Indices& referenceIndices, const ChangeParams& params,
                                   const Eigen::Vector3f& queryOrigin) {
  std::vector<Evidence> result(query.size(), Evidence::Vacated);
  pcl::octree::OctreePointCloudSearch<Point> octree(params.octree.resolution);
  if (!referenceIndices.empty()) {
    octree.setInputCloud(reference.makeShared(),
                         std::make_shared<pcl::Indices>(referenceIndices.begin(), referenceIndices.end()));
    octree.addPointsFromInputCloud();
  }
  const double r = params.octree.resolution;
  const int span = params.octree.neighbour_voxels ? 1 : 0;
  for (std::size_t q = 0; q < query.size(); ++q) {
    const auto& p = cloud[static_cast<std::size_t>(query[q])];
    if (outsideJudgedRange(p, queryOrigin, params)) {
      result[q] = Evidence::NotJudged;
      continue;
    }
    if (referenceIndices.empty()) continue;
    bool occupied = false;
    for (int dx = -span; dx <= span && !occupied; ++dx)
      for (int dy = -span; dy <= span && !occupied; ++dy)
        for (int dz = -span; dz <= span && !occupied; ++dz)
          occupied = octree.isVoxelOccupiedAtPoint(p.x + dx * r, p.y + dy * r, p.z + dz * r);
    if (occupied) result[q] = Evidence::Matched;
  }
  return result;
}

ClusterMotion registerCluster(const Cloud& fromCloud, const Indices& from, const Cloud& toCloud,
                              const Indices& to, float inlierDistance, double minGain) {
  ClusterMotion best;
  if (from.empty() || to.empty()) return best;
  // An evenly strided sample is enough to register a rigid object and bounds the cost.
  constexpr std::size_t kSample = 64;
  Indices sample;
  const std::size_t stride = std::max<std::size_t>(1, from.size() / kSample);
  for (std::size_t k = 0; k < from.size(); k += stride) sample.push_back(from[k]);
  const PointIndex target(toCloud, to);
  auto centroid = [](const Cloud& c, const Indices& idx) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (int i : idx) sum += c[static_cast<std::size_t>(i)].getVector3fMap();
    return Eigen::Vector3f(sum / static_cast<float>(idx.size()));
  };
  auto align = [&](Eigen::Vector3f t) {
    for (int iteration = 0; iteration < 15; ++iteration) {
      const float gate = iteration < 5 ? 1.0f : 0.4f;
      Eigen::Vector3f shift = Eigen::Vector3f::Zero();
      int used = 0;
      for (int i : sample) {
        const Eigen::Vector3f p = fromCloud[static_cast<std::size_t>(i)].getVector3fMap() + t;
        const PointIndex::Neighbour n = target.nearestWithin(p, gate);
        if (n.index < 0) continue;
        shift += toCloud[static_cast<std::size_t>(n.index)].getVector3fMap() - p;
        ++used;
      }
      if (used == 0) break;
      shift /= static_cast<float>(used);
      t += shift;
      if (shift.norm() < 1e-3f) break;
    }
    return t;
  };
  auto score = [&](const Eigen::Vector3f& t) {
    ClusterMotion m;
    m.translation = t;
    double sum = 0;
    int inliers = 0;
    for (int i : sample) {
      const PointIndex::Neighbour n =
          target.nearestWithin(fromCloud[static_cast<std::size_t>(i)].getVector3fMap() + t, inlierDistance);
      if (n.index < 0) continue;
      sum += n.distance2;
      ++inliers;
    }
    m.inlier_share = static_cast<double>(inliers) / static_cast<double>(sample.size());
    m.rmse = inliers ? std::sqrt(sum / inliers) : 0;
    return m;
  };
  // Staying put is the null hypothesis: a shift must align clearly more points than none does.
  const ClusterMotion still = score(Eigen::Vector3f::Zero());
  best = still;
  for (const Eigen::Vector3f& start : {Eigen::Vector3f(Eigen::Vector3f::Zero()),
                                       Eigen::Vector3f(centroid(toCloud, to) - centroid(fromCloud, from))}) {
    const ClusterMotion moved = score(align(start));
    const bool alignsMore = moved.inlier_share > std::max(best.inlier_share, still.inlier_share + minGain);
    // A slow mover shifts by less than the inlier distance: staying put aligns its points too,
    // only worse.
    const bool alignsTighter = moved.inlier_share >= std::max(best.inlier_share, still.inlier_share) &&
                               moved.rmse < 0.5 * still.rmse;
    if (alignsMore || alignsTighter) best = moved;
  }
  return best;
}

RangeImage::RangeImage(const Cloud& cloud, const Indices& indices, const Eigen::Vector3f& origin,
                       double azimuthDeg, double elevationDeg)
    : origin_(origin), azRes_(azimuthDeg * M_PI / 180), elRes_(elevationDeg * M_PI / 180) {
  cols_ = static_cast<int>(std::ceil(2 * M_PI / azRes_));
  rows_ = static_cast<int>(std::ceil(M_PI / elRes_)) + 1;
  nearest_.assign(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), INFINITY);
  for (int i : indices) {
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
    int row, col;
    if (!cellOf(p, row, col)) continue;
    float& cell = nearest_[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols_) +
                           static_cast<std::size_t>(col)];
    cell = std::min(cell, rangeTo(p));
  }
}

bool RangeImage::cellOf(const Eigen::Vector3f& p, int& row, int& col) const {
  const Eigen::Vector3f d = p - origin_;
  const float horizontal = std::hypot(d.x(), d.y());
  if (horizontal < 1e-6f && std::abs(d.z()) < 1e-6f) return false;
  const double azimuth = std::atan2(d.y(), d.x()) + M_PI;             // [0, 2pi]
  const double elevation = std::atan2(d.z(), horizontal) + M_PI / 2;  // [0, pi]
  col = static_cast<int>(azimuth / azRes_) % cols_;
  row = std::min(static_cast<int>(elevation / elRes_), rows_ - 1);
  return true;
}

float RangeImage::nearestAround(const Eigen::Vector3f& p, int window) const {
  int row, col;
  if (!cellOf(p, row, col)) return INFINITY;
  float nearest = INFINITY;
  for (int r = std::max(0, row - window); r <= std::min(rows_ - 1, row + window); ++r)
    for (int dc = -window; dc <= window; ++dc) {
      const int c = (col + dc + cols_) % cols_;
      nearest = std::min(nearest, nearest_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) +
                                           static_cast<std::size_t>(c)]);
    }
  return nearest;
}

std::vector<Evidence> visibilityChange(const Cloud& cloud, const Indices& query, const Cloud& reference,
                                       const Indices& referenceIndices, const ChangeParams& params,
                                       const Eigen::Vector3f& queryOrigin,
                                       const Eigen::Vector3f& referenceOrigin) {
  std::vector<Evidence> result(query.size(), Evidence::Unobserved);
  const PointIndex index(reference, referenceIndices);
  const RangeImage image(reference, referenceIndices, referenceOrigin, params.visibility.image_azimuth_deg,
                         params.visibility.image_elevation_deg);
  const auto tolerance = static_cast<float>(params.visibility.match_tolerance);
  for (std::size_t q = 0; q < query.size(); ++q) {
    const auto& p = cloud[static_cast<std::size_t>(query[q])];
    if (outsideJudgedRange(p, queryOrigin, params)) {
      result[q] = Evidence::NotJudged;
      continue;
    }
    if (referenceIndices.empty()) continue;
    if (index.nearestWithin(p.getVector3fMap(), tolerance).index >= 0) {
      result[q] = Evidence::Matched;
      continue;
    }
    const float range = image.rangeTo(p.getVector3fMap());
    const float seen = image.nearestAround(p.getVector3fMap(), params.visibility.image_window);
    const float margin =
        static_cast<float>(params.visibility.margin + params.visibility.margin_per_m * range);
    if (!std::isfinite(seen))
      result[q] = Evidence::Unobserved;
    else if (seen > range + margin)
      result[q] = Evidence::Vacated;
    else if (seen < range - margin)
      result[q] = Evidence::Occluded;
    else
      result[q] = Evidence::Matched;  // the other frame's return on this ray is right here
  }
  return result;
}

}  // namespace dor
