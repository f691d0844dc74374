#include "dor/core/Decision.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace dor {
namespace {

std::string fixed(double v, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}
std::string percent(double share) {
  return fixed(100 * share, 0) + "%";
}
std::string signedScore(double v) {
  return (v >= 0 ? "+" : "") + fixed(v, 2);
}

double clamp1(double v) {
  return std::clamp(v, -1.0, 1.0);
}
// 0 at `from`, 1 at `to`, linear between.
double ramp(double v, double from, double to) {
  return to > from ? std::clamp((v - from) / (to - from), 0.0, 1.0) : (v >= to ? 1.0 : 0.0);
}

// The evidence was taken through the B-to-A transform: its error (the background's apparent
// shift) makes static surfaces look vacated, so evidence counts less as that error nears the
// match tolerance.
double transformTrust(const ClusterEvidence& e) {
  return std::clamp(1 - e.transform_error / e.match_tolerance, 0.0, 1.0);
}
std::string trustNote(const ClusterEvidence& e) {
  return ", x" + fixed(transformTrust(e), 2) + " for the transform's error of " +
         fixed(100 * e.transform_error, 0) + " cm";
}

}  // namespace

Cue vacatedCue(const ClusterEvidence& e, const EvidenceParams& p, bool trackedMotionCounts) {
  Cue cue;
  cue.name = "vacated";
  const double share = e.observed > 0 ? static_cast<double>(e.vacated) / e.observed : 0.0;
  const double observedShare = static_cast<double>(e.observed) / std::max(1, e.points);
  const double halfWidth = std::min(p.vacated_share, 1 - p.vacated_share) / 2;
  cue.vote = clamp1((share - p.vacated_share) / std::max(halfWidth, 1e-3) + 1e-9);
  cue.weight = e.observed > 0 ? ramp(observedShare, p.min_observed_share / 2, p.min_observed_share) : 0.0;
  cue.text = "vacated " + percent(share) + " of the " + percent(observedShare) + " observed (" +
             std::to_string(e.occluded) + " occluded, " + std::to_string(e.unobserved) + " unobserved)";
  if (transformTrust(e) < 1) {
    cue.weight *= transformTrust(e);
    cue.text += trustNote(e);
  }
  // A tracked object that slides along itself or moves less than the match tolerance leaves few
  // points vacated: few vacated is no evidence against it (the swept points tell instead).
  if (trackedMotionCounts && cue.vote < 0) {
    cue.vote = 0;
    cue.text += "; few vacated is no evidence against a tracked motion";
  }
  return cue;
}

double alignmentTrust(double share, const MotionParams& params) {
  return ramp(share, params.min_aligned_share - 0.25, params.min_aligned_share);
}

ClusterDecision decideCluster(const ClusterEvidence& e, const DecisionParams& params) {
  ClusterDecision d;
  if (e.points < params.evidence.min_cluster_points) {
    d.rule = "too small to judge";
    d.reason = "kept: too small to judge (" + std::to_string(e.points) + " < " +
               std::to_string(params.evidence.min_cluster_points) + " points)";
    return d;
  }
  const MotionParams& m = params.motion;
  const bool tracked = m.enabled && e.tracked;
  d.speed = tracked ? e.shift.norm() / e.gap : 0.0;

  Cue motion, swept;
  if (tracked) {
    // The places the shift left, and where it arrived: the other frame saw through them when the
    // object really moved, still sees something there when the registration slid (a wall seen
    // over different lengths). The weight grows with their number, half at min_cluster_points.
    swept.name = "swept";
    const int observed = e.swept_observed + e.arrival_observed;
    const int vacated = e.swept_vacated + e.arrival_vacated;
    if (observed > 0) {
      const double share = static_cast<double>(vacated) / observed;
      swept.vote = clamp1((share - 0.5) / 0.25);
      swept.weight = observed / (observed + static_cast<double>(params.evidence.min_cluster_points));
    }
    swept.text = "of the places it left " + std::to_string(e.swept_vacated) + " of " +
                 std::to_string(e.swept_observed) + " seen empty, of where it arrived " +
                 std::to_string(e.arrival_vacated) + " of " + std::to_string(e.arrival_observed);
    // A place held by another object, one standing, says the cluster stayed and its partner is
    // another object that moved beside it: such places weigh against the seen-empty ones of
    // their side alone, however many the other side has.
    const double pooled = swept.vote;
    for (const auto& [empty, held, side] :
         {std::tuple<int, double, const char*>{e.swept_vacated, e.swept_held, "left"},
          {e.arrival_vacated, e.arrival_held, "arrived at"}}) {
      if (held <= 0) continue;
      const double n = empty + held;
      const double vote = clamp1((empty / n - 0.5) / 0.25);
      if (vote >= pooled) continue;
      swept.vote =
          std::min(swept.vote, pooled + n / (n + params.evidence.min_cluster_points) * (vote - pooled));
      swept.text += "; " + fixed(held, 0) + " of the places it " + side + " held by a standing object, " +
                    std::to_string(empty) + " seen empty";
    }

    // The tracked shift against the smallest measurable one. A face's motion along itself is
    // not seen in its own points (aperture): it counts as far as the swept places confirm it.
    motion.name = "motion";
    const double confirmed = std::max(0.0, swept.score());
    const double floor = std::max({e.min_shift, m.moving_speed * e.gap, 1e-3});
    double observable = e.shift.norm();
    double ratio = observable / floor;  // of the shift to the smallest measurable one
    std::string note;
    if (!e.face_normal.isZero()) {
      const double across = std::abs(e.shift.dot(e.face_normal));
      const double along =
          std::sqrt(std::max(0.0, static_cast<double>(e.shift.squaredNorm()) - across * across));
      const double floorAlong =
          e.min_shift_along > 0 ? std::max({e.min_shift_along, m.moving_speed * e.gap, 1e-3}) : floor;
      observable = std::hypot(across, confirmed * along);
      ratio = std::hypot(across / floor, confirmed * along / floorAlong);
      note = ", a face: " + fixed(100 * across, 0) + " cm across it, " + fixed(100 * along, 0) +
             " cm along it counted x" + fixed(confirmed, 2);
      if (floorAlong != floor) note += " against " + fixed(100 * floorAlong, 0) + " cm";
    }
    motion.vote = clamp1(std::log2(std::max(ratio, 1e-6)));
    // Registered the other way, a real motion comes out reversed; a fit to noise does not.
    const double reverse = e.reverse_error / std::max(static_cast<double>(e.shift.norm()), floor);
    const double consistent = e.mutual ? ramp(1 - reverse, 0.0, 0.5) : 0.0;
    // Where the two agree, the better aligned way counts: part of an object one frame saw may
    // be out of the other's view, which lowers that way's share without making the motion doubtful.
    const double alignedShare =
        e.mutual ? std::max(e.aligned_share, e.reverse_aligned_share) : e.aligned_share;
    const double aligned = alignmentTrust(alignedShare, m);
    // A registered translation beyond the match tolerance left places that were seen empty,
    // unless hidden; with none seen, the registration alone is not enough.
    const bool leaves = e.registered_shift > e.match_tolerance;
    motion.weight = aligned * consistent * (leaves ? confirmed : 1.0);
    motion.text =
        "tracked " + fixed(d.speed, 1) + " m/s (" + fixed(100 * observable, 0) + " cm against " +
        fixed(100 * floor, 0) + " cm measurable" + note + "), " + percent(e.aligned_share) + " aligned" +
        (e.mutual ? " (" + percent(e.reverse_aligned_share) + " the other way)" : std::string()) + ", " +
        (e.mutual ? "reverse registration " + (consistent >= 1
                                                   ? std::string("agrees")
                                                   : "off by " + fixed(100 * e.reverse_error, 0) + " cm")
                  : std::string("partner not mutual"));
    if (leaves) motion.text += ", x" + fixed(confirmed, 2) + " as the swept places confirm it";
  }

  d.cues.push_back(vacatedCue(e, params.evidence, tracked && motion.vote > 0 && motion.weight > 0));
  if (tracked) {
    // Seen empty through an erring transform, the swept places confirm the registration (above)
    // but say less about a motion of the cluster's own.
    if (transformTrust(e) < 1) {
      swept.weight *= transformTrust(e);
      swept.text += trustNote(e);
    }
    d.cues.push_back(motion);
    d.cues.push_back(swept);
  }
  double strongestFor = 0, strongestAgainst = 0;
  for (const Cue& c : d.cues) {
    d.score += c.score();
    strongestFor = std::max(strongestFor, c.score());
    strongestAgainst = std::min(strongestAgainst, c.score());
  }
  d.dynamic = d.score > 0;
  d.ambiguous = std::abs(d.score) < params.ambiguity || (strongestFor >= 0.5 && strongestAgainst <= -0.5);
  d.rule = "weighed evidence";
  d.reason = std::string(d.dynamic ? "removed" : "kept") + (d.ambiguous ? ", ambiguous" : "") +
             ": evidence " + signedScore(d.score);
  for (const Cue& c : d.cues)
    d.reason += "; " + c.name + " " + signedScore(c.vote) + " x " + fixed(c.weight, 2) + ": " + c.text;
  if (m.enabled && !e.tracked) d.reason += "; not tracked: " + e.untracked;
  return d;
}

}  // namespace dor
