#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/RangeImage.hpp"
#include "dor/core/ScanResolution.hpp"
#include "dor/core/SensorRig.hpp"

// The pipeline's stages as free functions. Index lists refer to points of the cloud passed in.
namespace dor {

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
// `up` is the sensor's up axis in the cloud's coordinates; a plane is the ground only when it
// lies below each of `sensorOrigins` (in the cloud's coordinates) by more than its inlier distance.
GroundResult removeGround(const Cloud& cloud, const Indices& indices, const GroundParams& params,
                          const Eigen::Vector3f& up = Eigen::Vector3f::UnitZ(),
                          const std::vector<Eigen::Vector3f>& sensorOrigins = {Eigen::Vector3f::Zero()});

std::vector<Indices> extractClusters(const Cloud& cloud, const Indices& indices, const ClusterParams& params);

// What the other frame says about each query point.
enum class Evidence : std::uint8_t {
  Matched,     // the other frame has a point there (same leaf, or within the match tolerance)
  Vacated,     // it has none, and it saw through that place (its return on that ray is farther,
               // and so is the one interpolated between the beams below and above it)
  Occluded,    // it has none, but its return on that ray is nearer: hidden, no evidence
  Unobserved,  // it has no return on that ray (out of range or field of view)
  NotJudged,   // nearer than min_range or beyond max_range from the query frame's sensor
};

// The paper's octree change detection: a query point is Vacated when its octree leaf (with
// neighbour_voxels, also the 26 around it) holds no point of `reference`, else Matched. The
// judged range is measured from each query point's own sensor.
std::vector<Evidence> octreeChange(const Cloud& cloud, const Indices& query, const Cloud& reference,
                                   const Indices& referenceIndices, const ChangeParams& params,
                                   const FrameSensors& querySensors);

// Visibility-aware change detection: points with no reference point within the match tolerance
// are looked up in a range image of `reference` around `referenceOrigin` (all in one frame),
// sampled as the reference frame's sensor samples.
std::vector<Evidence> visibilityChange(const Cloud& cloud, const Indices& query, const Cloud& reference,
                                       const Indices& referenceIndices, const ChangeParams& params,
                                       const Eigen::Vector3f& queryOrigin,
                                       const Eigen::Vector3f& referenceOrigin,
                                       const ScanResolution& referenceResolution);
// Its two steps, for callers that keep the reference's images and the first step's answers while
// only the margins change: which query points in the judged range (from each one's own sensor)
// have a reference point within the match tolerance, then the evidence of each from those
// answers and the images of the reference's sensors. A place one of them saw right there is
// Matched; else one that saw something nearer (along its own ray) makes it Occluded; else one
// that saw through it Vacated; else it is Unobserved. With `own` (the images of the query's own
// sensors), a place those found narrower than a column is not Vacated (see
// RangeImage::narrowerThanAColumn) but Unobserved.
std::vector<char> matchedPoints(const Cloud& cloud, const Indices& query, const SensorImages& reference,
                                const ChangeParams& params, const FrameSensors& querySensors);
std::vector<Evidence> visibilityEvidence(const Cloud& cloud, const Indices& query,
                                         const std::vector<char>& matched, const SensorImages& reference,
                                         const ChangeParams& params, const FrameSensors& querySensors,
                                         const SensorImages* own = nullptr);

}  // namespace dor
