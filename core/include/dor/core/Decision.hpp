#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dor/core/Params.hpp"

// The per-cluster decision: a pure function of the evidence the change stage gathered.
namespace dor {

// What the other frame and the tracking say about one cluster.
struct ClusterEvidence {
  int points = 0;  // in the cluster
  // Its points as the other frame saw them (observed = matched + vacated).
  int observed = 0, vacated = 0, occluded = 0, unobserved = 0;

  // Tracking. `untracked` says why not when there is no registered partner.
  bool tracked = false;
  std::string untracked;
  Eigen::Vector2f shift = Eigen::Vector2f::Zero();  // m, horizontal, against the static background
  double registered_shift = 0;                      // m, horizontal, as registered: background included
  double aligned_share = 0;                         // points the registration aligned, [0, 1]
  bool mutual = false;       // the partner chose this cluster too (then the reverse_ values are known)
  double reverse_error = 0;  // m, |forward + backward translation|: 0 when both agree
  double reverse_aligned_share = 0;  // the partner's points its registration back aligned, [0, 1]
  Eigen::Vector2f face_normal = Eigen::Vector2f::Zero();  // of a thin cluster (a face), else zero
  // The observed points its registered translation leaves behind, of those the vacated and the
  // held (seen at a standing object's point, not its partner's); the same for its partner's
  // points, where it arrived, when the two chose each other.
  int swept_observed = 0, swept_vacated = 0;
  int arrival_observed = 0, arrival_vacated = 0;
  double swept_held = 0, arrival_held = 0;  // each place as far as its holder was registered standing

  double gap = 0.1;  // s between the frames
  // m, the smallest shift measurable here: the sampling at the cluster's range, the registration
  // noise of the scene, the background's apparent shift (see gatherEvidence in ClusterJudging.cpp).
  double min_shift = 0;
  // m, the same along a face, without the line spacing: a slice's place on the object moves
  // across the face with the viewpoint, not along it. 0: min_shift.
  double min_shift_along = 0;
  // m, the static background's apparent shift: an error of the B-to-A transform, through which
  // the vacated evidence was taken.
  double transform_error = 0;
  double match_tolerance = 0.3;  // m
};

// One piece of evidence, weighed: its vote from -1 (static) to +1 (dynamic) counts `weight`
// (0 to 1, how much this cue can tell here) in the cluster's score.
struct Cue {
  std::string name;  // "vacated", "motion", "swept"
  double vote = 0;
  double weight = 0;
  std::string text;  // the measurement and why it weighs what it does
  double score() const { return vote * weight; }
};

struct ClusterDecision {
  bool dynamic = false;
  // The strongest cues disagree, or the score is within decision.ambiguity of zero: `dynamic`
  // is the side it was put on.
  bool ambiguous = false;
  double score = 0;  // the sum of the cues' scores; > 0 removes the cluster
  std::vector<Cue> cues;
  std::string rule;    // what decided: "weighed evidence", "too small to judge", ...
  std::string reason;  // the verdict, the rule and every cue with its value, for reports and the GUI
  double speed = 0;    // m/s, of the tracked shift
};

// Paper-faithful when the motion cue is off: the vacated share alone, removed from
// decision.evidence.vacated_share up. With it, a tracked shift counts as far as the registration
// is trusted and, when it exceeds the match tolerance, as far as the places it left (or reached)
// were seen empty: such a shift always leaves some, unless they are hidden.
ClusterDecision decideCluster(const ClusterEvidence& evidence, const DecisionParams& params);

// The vacated cue: the share of the cluster's observed points the other frame left empty, against
// evidence.vacated_share (a share at the threshold counts as vacated, as in the paper), weighed by
// the share the other frame observed (full from min_observed_share) and the transform's error.
// With `trackedMotionCounts`, few vacated is no evidence against it (an object sliding along
// itself or moving less than the match tolerance leaves few).
Cue vacatedCue(const ClusterEvidence& evidence, const EvidenceParams& params, bool trackedMotionCounts);

// How far a registration that aligned `share` of its points is trusted: not at all below
// motion.min_aligned_share - 0.25, fully from min_aligned_share, linear between.
double alignmentTrust(double share, const MotionParams& params);

}  // namespace dor
