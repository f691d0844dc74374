#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "dor/core/Decision.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/PointIndex.hpp"
#include "dor/core/SensorRig.hpp"
#include "dor/core/Stages.hpp"

// Whole objects: what a removed cluster takes along.
namespace dor {

// One frame as growth reads it (A's coordinates). A point is in a cluster's shadow as its own
// sensor sees it.
struct GrowthFrame {
  const Cloud& cloud;
  const FrameSensors& sensors;
  const Indices& ground;
  const std::vector<Eigen::Vector4f>& planes;  // of the ground, in this cloud's coordinates
  const Indices& finite;
  const std::vector<ScanResolution>& resolution;  // per sensor
  // The other frame's non-ground points, and what tells a part carried by a removed cluster's
  // motion from an object held in place behind it (see growDynamicClusters).
  const PointIndex& other;
  Eigen::Vector2f background_shift;  // m, A to B (PipelineResult::background_shift)
  float match_tolerance;             // m, change.visibility.match_tolerance
  double min_gain;                   // change.tracking.min_gain
};

// A removed object goes whole. The kept clusters in its shadow as seen from the sensor go with
// it (a car's roof set back from its rear face, a truck's underside: growth.shadow_depth and
// shadow_above), except those that their own registration holds in place (a parked car behind a
// passing truck; a slice of one or two scan lines cannot tell) or as large as it: these go only
// when its motion, one the decision weighed, carries min_gain more of their points onto the other
// frame's than staying put does (a follower's windscreen registered in place onto the rear of its
// roof in the other frame). Then the ground points standing growth.object_min_height above the
// plane in its footprint (wheels) and the noise points beside it (within `tolerance`) or in its
// shadow. Works on clusters[first, last) of one frame; their labels in `out` follow.
void growDynamicClusters(std::vector<Cluster>& clusters, std::size_t first, std::size_t last,
                         const GrowthFrame& frame, FrameLabels& out, float tolerance,
                         const GrowthParams& params);

// The cluster's centroid, extent and evidence counts (and shares), from its indices into
// `cloud` and each point's evidence.
void describePoints(Cluster& c, const Cloud& cloud, const std::vector<Evidence>& evidenceOf);

// The cluster's cue named `name` ("vacated", "motion", "swept"), or none.
const Cue* findCue(const Cluster& c, const std::string& name);

// Its motion cue has weight in the decision: a registration mutual and consistent both ways,
// confirmed by its swept places where it shifted beyond the match tolerance.
bool motionWeighed(const Cluster& c);

// Removed as moving on the evidence of both frames: not ambiguous, its registration found it moved
// (its motion cue votes moving, however little that registration is trusted: a slice's partner in
// the other frame may be another slice) and the other frame saw it gone from where it was (its
// swept or vacated cue scores moving).
bool seenMoving(const Cluster& c);

// Seen moving, and its registration onto its match in the other frame (not a part taken in a
// shadow) aligned at least motion.min_aligned_share of its points: the match is where the same
// object is in the other frame.
bool showsItsMatch(const Cluster& c, const DecisionParams& params);

// Where a cluster shows its match (showsItsMatch), a kept match is removed too when it was tracked,
// and neither its own registration holds it in place nor the other frame saw its points stay (its
// motion cue, and its vacated cue counted with the points the other frame matched by a point it
// kept, score no lower than -decision.ambiguity). An object seen from behind the place it left (a
// car following the ego) leaves nothing seen vacated in one frame, while the other frame sees the
// place it came to empty; and what it matched there is mostly itself, arrived over its own length.
// Both frames' labels follow. `stayed(match)`: how many of the match's observed points the other
// frame matched with a point it kept: neither removed as moving (the mover, another view of a
// mover) nor the ground. `transformError` (m): the static background's apparent shift, against
// `matchTolerance` (m): the vacated evidence counts less as it grows.
using StayedPoints = std::function<int(const Cluster& match)>;
void removeWhereMoversWere(std::vector<Cluster>& clusters, FrameLabels& a, FrameLabels& b,
                           const DecisionParams& params, const StayedPoints& stayed, double transformError,
                           double matchTolerance);

// A mover that shows its match (showsItsMatch) shows where it was at the other frame's time: its
// points carried there by its tracked motion. Of its match, when kept, the points the other frame
// saw through (vacated) within `distance` (m) of them, and those within `connect` (m) of one of
// these in turn, are the mover in that frame, clustered with what it touched (a cyclist passing a
// parked truck); so are those it could not see (occluded or unobserved: an oncoming car hides
// its own place) within `distance` of them, when the decision weighed the mover's motion. They
// become a removed cluster of their own, appended to `clusters`, when there are `minPoints` of
// them (what tracking needs to follow a cluster). Per frame: `cloud` (A's coordinates, as the
// change stage judged it) and `evidence` (per point, see visibilityEvidence); `backgroundShift`
// (m) is what Cluster::displacement leaves out; `origin`: A's sensor, for the clusters' range.
struct FootprintFrame {
  const Cloud& cloud;
  const std::vector<Evidence>& evidence;
};
void cutOutMovers(std::vector<Cluster>& clusters, FrameLabels& a, FrameLabels& b,
                  const FootprintFrame& frameA, const FootprintFrame& frameB, const DecisionParams& params,
                  const Eigen::Vector2f& backgroundShift, const Eigen::Vector3f& origin, float distance,
                  float connect, std::size_t minPoints);

}  // namespace dor
