#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/PointIndex.hpp"
#include "dor/core/SensorRig.hpp"
#include "dor/core/Stages.hpp"

// Cluster tracking between the two frames: each cluster is paired with a cluster of the other
// frame and registered onto it, giving its translation from one frame to the other.
namespace dor {

// Translation of one cluster between the frames by trimmed point-to-point ICP on an even sample
// of tracking.registration_points, tried from no shift and from the centroid shift, and for
// clusters `apart` (a partner found by its centroid, not in place) from each pairing of the
// sides of their horizontal extents: the part of an object that only one frame saw moves its
// centroid (an oncoming truck shows more of its side as it nears), while the sides of its extent
// that both saw (its front) coincide. No shift is
// the null hypothesis: a shift is kept only when it aligns tracking.min_gain more of the points
// (a wall seen over different lengths slides along itself and must not look moving), or at
// least as many with under half the residual (a slow mover, whose points mostly stay within
// `inlierDistance` of where they were). The translation is horizontal and the residual measured
// across the ground: movers move along the ground (the frames' height and tilt are the ground
// alignment's), and a vertical shift would fit one face of an object onto another face of it in
// the other frame (a bumper onto the windscreen above it), or fit the different heights at which
// the scan lines cross a walker.
struct ClusterMotion {
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();  // m, maps `from` onto `to`; z = 0
  double inlier_share = 0;  // points of `from` within `inlier_distance` after alignment
  double rmse = 0;          // m, over those points, of the residual's horizontal part
  // m, where the registration from no shift settles, whether or not that beat staying put: an
  // unbiased estimate of a static cluster's apparent shift (a transform error) where
  // `translation` is pulled to zero.
  Eigen::Vector3f settled = Eigen::Vector3f::Zero();
};
ClusterMotion registerCluster(const Cloud& fromCloud, const Indices& from, const Cloud& toCloud,
                              const Indices& to, float inlierDistance, const TrackingParams& params,
                              bool apart = false);

// One frame's clusters, as tracking reads them (all in A's coordinates): a cluster's samples are
// as far apart as the sensor that measured most of it samples.
struct ClusteredFrame {
  const Cloud& cloud;
  const std::vector<Indices>& clusters;
  const FrameSensors& sensors;
  const std::vector<ScanResolution>& resolutions;  // per sensor
};

// The registration of `from` onto `to` from `start` alone, with the inlier distance trackClusters
// gives `from`: a check of a motion found the other way.
ClusterMotion registerClusterFrom(const ClusteredFrame& fromFrame, const Indices& from, const Cloud& toCloud,
                                  const Indices& to, const Eigen::Vector3f& start,
                                  const TrackingParams& params);

struct ClusterTrack {
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  int partner = -1;      // cluster of the other frame it was registered onto, -1 for none
  ClusterMotion motion;  // onto that partner
  // A thin cluster (spread across its main horizontal axis below tracking.min_thickness) is a
  // face: its unit normal, zero for a thick cluster. Its motion along itself is not seen in its
  // own points; only where it left its old place (its swept points) can show it.
  Eigen::Vector2f face_normal = Eigen::Vector2f::Zero();
};

Eigen::Vector3f centroidOf(const Cloud& cloud, const Indices& members);

// Whether tracking registers the members: tracking.min_points or more, within tracking.max_extent.
bool trackable(const Cloud& cloud, const Indices& members, const TrackingParams& params);

// Of the clusters marked `candidate` (with their `centroids`), the one nearest `centroid` within
// `maxShift` that has between 1/tracking.max_size_ratio and that ratio times `points`; -1: none.
int nearestSimilarCluster(const std::vector<Indices>& clusters, const std::vector<Eigen::Vector3f>& centroids,
                          const std::vector<char>& candidate, const Eigen::Vector3f& centroid,
                          std::size_t points, double maxShift, const TrackingParams& params);

// The cluster of each of `points` points: its index in `clusters`, -1 where none holds it.
std::vector<int> clusterOfPoints(const std::vector<Indices>& clusters, std::size_t points);

// Pairs each cluster of `self` with the cluster of `other` that holds most of its points in
// place, else with the nearest one of similar size within `maxShift`, and registers it there.
std::vector<ClusterTrack> trackClusters(const ClusteredFrame& self, const ClusteredFrame& other,
                                        double maxShift, const ChangeParams& params);

// First, a cluster chosen by clusters of the other frame registers onto each of them too and
// keeps the partner onto which it registers a shift that aligns more of it (tracking.min_gain
// more than it aligns in place, when it stays in place: the null hypothesis, as in
// registerCluster; a parked car must not follow the car passing it for a slightly better fit); with
// `mutualPairsHold`, only a cluster whose own partner did not choose it back. Whole clusters are
// paired by the nearest centroid, which pairs a truck of one frame with the parked car it hides
// in the other when the car's own pick is that truck too; the parts of clusters (faces a few
// scan lines apart) that chose each other are mostly one face, which a larger part's better
// alignment would take away. Then, for two clusters that chose each other but whose registrations disagree
// (one slid back to no shift along a face while the other found the motion), one rigid motion explains both:
// each side's answer is refined on both clusters, and the one that aligns the larger share of the two
// together, if it beats staying put as registerCluster's shifts must, is kept for both.
void reconcileTracks(const ClusteredFrame& a, const ClusteredFrame& b, std::vector<ClusterTrack>& aTracks,
                     std::vector<ClusterTrack>& bTracks, const ChangeParams& params, bool mutualPairsHold);

// Cluster k of one frame and its partner chose each other.
bool mutualPartner(const std::vector<ClusterTrack>& self, const std::vector<ClusterTrack>& other,
                   std::size_t k);

// How the static background appears to move from A to B, from the mutually tracked clusters
// (most of a scene stands still): their median shift per horizontal axis, which an error of the
// B-to-A transform makes non-zero, and the median distance of their shifts from it, the noise a
// real motion must stand out of.
struct BackgroundMotion {
  Eigen::Vector2f shift = Eigen::Vector2f::Zero();  // m
  double spread = 0;                                // m
};
BackgroundMotion backgroundMotion(const std::vector<ClusterTrack>& a, const std::vector<ClusterTrack>& b);

// The rigid motion in the ground plane (x, y and yaw, as a 4x4 transform of B's points in A's
// frame) that brings the static background of B onto A's: a robust fit to the mutually tracked
// clusters whose registration both ways agrees, most of which stand still. Identity when fewer
// than three such clusters are tracked, the shift alone when fewer than eight. `scale` (m) is the residual
// beyond which a cluster counts less (it moved, or its registration failed).
Eigen::Matrix4d backgroundCorrection(const std::vector<ClusterTrack>& a, const std::vector<ClusterTrack>& b,
                                     double scale);

// The points of a cluster that its tracked translation leaves behind (no point of `carried`, the
// cluster and what moves with it, moved by it, within `coverage`), counted by their evidence
// from the other frame. When the cluster really moved, the other frame saw through those places
// (vacated); when the registration slid (a wall seen over different lengths), it still sees them
// (matched).
struct SweptPoints {
  int observed = 0;  // matched or vacated
  int vacated = 0;
  double held = 0;  // matched by a standing object's point, each as far as `standsThere` weighs it
};
// `evidence` holds one entry per member, as judged at the match `tolerance`. A face sliding along
// itself by less than that still leaves its trailing samples: where the caller found that `slide`
// (the translation's part along the face) leaves places beyond `coverage` (below the tolerance),
// it gives `fineEvidence`, one entry per member as judged at the coverage, and those places count
// too; an empty `fineEvidence` asks only about the tolerance. Only matched and vacated
// entries count. A matched place counts only where the nearest point of the other frame
// there (`otherPoints`, of `otherCloud`) is nearer the place than the moved `carried` points: one
// nearer them is the object itself, seen a little short of where the registration put it, no sign
// that it stayed. A matched place counts as held as far as `standsThere(point, place)`, in [0, 1],
// says that point of the other frame seen there is a standing object's other than the partner:
// the cluster is still there.
SweptPoints sweptPoints(const Cloud& cloud, const Indices& members, const std::vector<Evidence>& evidence,
                        const std::vector<Evidence>& fineEvidence, const Indices& carried,
                        const Eigen::Vector3f& translation, const Eigen::Vector3f& slide, float coverage,
                        float tolerance, const Cloud& otherCloud, const PointIndex& otherPoints,
                        const std::function<double(int, const Eigen::Vector3f&)>& standsThere);

}  // namespace dor
