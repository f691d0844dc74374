#include "dor/core/Stages.hpp"

#include <pcl/common/transforms.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/octree/octree_search.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "dor/core/CellKey.hpp"

namespace dor {

namespace {

// PCL's classes take their input by shared pointer; this one borrows the caller's cloud
// instead of copying it (makeShared copies every point).
Cloud::ConstPtr borrow(const Cloud& cloud) {
  return Cloud::ConstPtr(&cloud, [](const Cloud*) {});
}

// The lowest point (along `up`) of `indices` in each square cell of `cell` m across `up`.
pcl::Indices lowestPerCell(const Cloud& cloud, const Indices& indices, const Eigen::Vector3f& up,
                           float cell) {
  const Eigen::Vector3f u = up.unitOrthogonal(), v = up.cross(u);
  std::unordered_map<std::uint64_t, int> lowest;
  for (int i : indices) {
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
    const auto [it, inserted] = lowest.emplace(cellKey(u.dot(p), v.dot(p), cell), i);
    if (!inserted && up.dot(p) < up.dot(cloud[static_cast<std::size_t>(it->second)].getVector3fMap()))
      it->second = i;
  }
  pcl::Indices sample;
  sample.reserve(lowest.size());
  for (const auto& [key, i] : lowest) sample.push_back(i);
  std::sort(sample.begin(), sample.end());  // the same sample whatever the map's order
  return sample;
}

}  // namespace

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
  sor.setInputCloud(borrow(cloud));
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
                          const Eigen::Vector3f& up, const std::vector<Eigen::Vector3f>& sensorOrigins) {
  GroundResult result;
  result.rest = indices;
  if (!params.enabled || params.max_planes == 0) return result;
  const auto shared = borrow(cloud);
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
  // The ground lies below every sensor: most of a plane's points do, by more than its inlier
  // distance. The band of returns a sensor's near-horizontal beams draw on whatever they hit at
  // its own height (a truck alongside fills a wide one) fits a plane too, as does a ceiling.
  const auto belowEverySensor = [&](const pcl::Indices& inliers) {
    std::vector<float> heights(inliers.size());
    return !inliers.empty() &&
           std::all_of(sensorOrigins.begin(), sensorOrigins.end(), [&](const Eigen::Vector3f& o) {
             for (std::size_t k = 0; k < inliers.size(); ++k)
               heights[k] = up.dot(cloud[static_cast<std::size_t>(inliers[k])].getVector3fMap() - o);
             const auto median = heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2);
             std::nth_element(heights.begin(), median, heights.end());
             return *median < -params.distance_threshold;
           });
  };
  for (int plane = 0; plane < params.max_planes; ++plane) {
    if (result.rest.size() < static_cast<std::size_t>(params.min_plane_points)) break;
    // RANSAC finds the plane on a sample, the lowest point of each cell of the plane across `up`:
    // mostly ground wherever the sensor saw it, however much of a scene is walls (one try in
    // three finds a ground of 15 % of the points by sampling at random). Every point is then
    // tested against the plane and the plane refitted to all its inliers.
    auto sample = std::make_shared<pcl::Indices>(
        lowestPerCell(cloud, result.rest, up, static_cast<float>(params.seed_cell)));
    Eigen::Vector4f model;
    bool found = false;
    // A plane that is not the ground leaves the sample and the search goes on in what is left:
    // at most each sensor's horizon band and a ceiling are passed over.
    const std::size_t attempts = sensorOrigins.size() + 2;
    for (std::size_t attempt = 0; attempt < attempts; ++attempt) {
      if (sample->size() < 3) break;
      seg.setIndices(sample);
      pcl::PointIndices sampleInliers;
      pcl::ModelCoefficients coefficients;
      seg.segment(sampleInliers, coefficients);
      if (coefficients.values.size() != 4) break;
      model = Eigen::Vector4f(coefficients.values[0], coefficients.values[1], coefficients.values[2],
                              coefficients.values[3]);
      found = belowEverySensor(sampleInliers.indices);
      if (found) break;
      std::vector<char> drop(cloud.size(), 0);
      for (int i : sampleInliers.indices) drop[static_cast<std::size_t>(i)] = 1;
      sample->erase(std::remove_if(sample->begin(), sample->end(),
                                   [&](int i) { return drop[static_cast<std::size_t>(i)] != 0; }),
                    sample->end());
    }
    if (!found) break;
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
  const auto shared = borrow(cloud);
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
                                   const FrameSensors& querySensors) {
  std::vector<Evidence> result(query.size(), Evidence::Vacated);
  pcl::octree::OctreePointCloudSearch<Point> octree(params.octree.resolution);
  if (!referenceIndices.empty()) {
    octree.setInputCloud(borrow(reference),
                         std::make_shared<pcl::Indices>(referenceIndices.begin(), referenceIndices.end()));
    octree.addPointsFromInputCloud();
  }
  const double r = params.octree.resolution;
  const int span = params.octree.neighbour_voxels ? 1 : 0;
  for (std::size_t q = 0; q < query.size(); ++q) {
    const auto& p = cloud[static_cast<std::size_t>(query[q])];
    if (outsideJudgedRange(p, querySensors.originOf(query[q]), params)) {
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

std::vector<char> matchedPoints(const Cloud& cloud, const Indices& query, const SensorImages& reference,
                                const ChangeParams& params, const FrameSensors& querySensors) {
  std::vector<char> matched(query.size(), 0);
  const auto tolerance = static_cast<float>(params.visibility.match_tolerance);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, query.size(), 1024), [&](const auto& range) {
    for (std::size_t q = range.begin(); q < range.end(); ++q) {
      const auto& p = cloud[static_cast<std::size_t>(query[q])];
      matched[q] = !outsideJudgedRange(p, querySensors.originOf(query[q]), params) &&
                   reference.hasPointWithin(p.getVector3fMap(), tolerance);
    }
  });
  return matched;
}

std::vector<Evidence> visibilityEvidence(const Cloud& cloud, const Indices& query,
                                         const std::vector<char>& matched, const SensorImages& reference,
                                         const ChangeParams& params, const FrameSensors& querySensors,
                                         const SensorImages* own) {
  std::vector<Evidence> result(query.size());
  // What one sensor of the reference saw along its own ray to p, ranked: a return right there
  // outweighs one nearer (the place hidden from that sensor), which outweighs a ray through the
  // place: seen through only when no sensor saw anything up to it.
  enum Seen { Nothing, Through, Nearer, There };
  const auto seenBy = [&](const RangeImage& image, const Eigen::Vector3f& p) {
    const float range = image.rangeTo(p);
    const float seen = image.nearestAround(p, params.visibility.image_window,
                                           static_cast<float>(params.visibility.match_tolerance));
    const float margin =
        static_cast<float>(params.visibility.margin + params.visibility.margin_per_m * range);
    if (!std::isfinite(seen)) return Nothing;
    if (seen > range + margin)
      return image.rangeBetweenBeams(p, params.visibility.image_window) > range + margin ? Through : Nothing;
    if (seen < range - margin) return Nearer;
    return There;
  };
  const auto judge = [&](std::size_t q) {
    const auto& p = cloud[static_cast<std::size_t>(query[q])];
    if (outsideJudgedRange(p, querySensors.originOf(query[q]), params)) return Evidence::NotJudged;
    if (matched[q]) return Evidence::Matched;
    Seen best = Nothing;
    for (const RangeImage& image : reference.images())
      best = std::max(best, seenBy(image, p.getVector3fMap()));
    // What the query's own sensor saw beside a place its rays found narrower than a column, or
    // above and below one narrower than a row that the other scan's ray missed p's own sample by
    // more than half a sample (a sparse scanner's beam over a canopy from another viewpoint): that
    // another scan's rays passed by it, not through it.
    if (best == Through && own) {
      const RangeImage& mine = own->images()[static_cast<std::size_t>(querySensors.sensorOf(query[q]))];
      const Eigen::Vector3f x = p.getVector3fMap();
      const auto margin =
          static_cast<float>(params.visibility.margin + params.visibility.margin_per_m * mine.rangeTo(x));
      // Of the nearest ray of a sensor that saw through; asked only of the rare places narrower
      // than a row.
      const auto throughOffset = [&] {
        float offset = INFINITY;
        for (const RangeImage& image : reference.images())
          if (seenBy(image, x) == Through)
            offset = std::min(offset, image.nearestRayOffset(x, params.visibility.image_window));
        return offset;
      };
      if (mine.narrowerThanAColumn(x, margin) ||
          (mine.narrowerThanARow(x, margin) && throughOffset() > 0.5f * mine.sampleWidthAt(x)))
        best = Nothing;
    }
    switch (best) {
      case Nothing:
        return Evidence::Unobserved;
      case Nearer:
        return Evidence::Occluded;
      case Through:
        return Evidence::Vacated;
      case There:
        break;
    }
    return Evidence::Matched;  // the other frame's return on this ray is right here
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, query.size(), 1024), [&](const auto& range) {
    for (std::size_t q = range.begin(); q < range.end(); ++q) result[q] = judge(q);
  });
  return result;
}

std::vector<Evidence> visibilityChange(const Cloud& cloud, const Indices& query, const Cloud& reference,
                                       const Indices& referenceIndices, const ChangeParams& params,
                                       const Eigen::Vector3f& queryOrigin,
                                       const Eigen::Vector3f& referenceOrigin,
                                       const ScanResolution& referenceResolution) {
  // One image of the reference answers both questions: a counterpart within the tolerance (its
  // cells around the direction to the point), and what the reference saw along that ray.
  FrameSensors queryFrom, referenceFrom;
  queryFrom.origins = {queryOrigin};
  referenceFrom.origins = {referenceOrigin};
  const SensorImages image(reference, referenceIndices, referenceFrom, {referenceResolution});
  const auto matched = matchedPoints(cloud, query, image, params, queryFrom);
  return visibilityEvidence(cloud, query, matched, image, params, queryFrom);
}

}  // namespace dor
