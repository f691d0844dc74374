#include "ClusterJudging.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "dor/core/Decision.hpp"
#include "dor/core/FastStages.hpp"
#include "dor/core/Growth.hpp"

namespace dor {
namespace {

std::vector<Evidence> membersEvidence(const Indices& members, const std::vector<Evidence>& evidenceOf) {
  std::vector<Evidence> out;
  out.reserve(members.size());
  for (int i : members) out.push_back(evidenceOf[static_cast<std::size_t>(i)]);
  return out;
}

// The evidence of each member's place as the other frame gives it within `coverage` (finer than
// the match tolerance): a place matched with no return of the other frame that near is judged
// along the other frame's rays (seen through, hidden or unobserved), and gives none where seen
// there only along them (as in sweptEvidencePerPoint in Pipeline.cpp).
std::vector<Evidence> fineEvidence(const FrameStages& self, const FrameStages& other, const Indices& members,
                                   std::vector<Evidence> evidence, float coverage,
                                   const PipelineParams& params) {
  if (!other.image) return evidence;
  Indices query;
  std::vector<std::size_t> at;
  for (std::size_t k = 0; k < members.size(); ++k) {
    if (evidence[k] != Evidence::Matched) continue;
    const Eigen::Vector3f p = (*self.judged)[static_cast<std::size_t>(members[k])].getVector3fMap();
    if (other.image->hasPointWithin(p, coverage)) continue;
    query.push_back(members[k]);
    at.push_back(k);
  }
  if (query.empty()) return evidence;
  const std::vector<Evidence> judged =
      visibilityEvidence(*self.judged, query, std::vector<char>(query.size(), 0), *other.image, params.change,
                         self.judgedSensors, self.image.get());
  for (std::size_t q = 0; q < at.size(); ++q)
    evidence[at[q]] = judged[q] == Evidence::Matched ? Evidence::NotJudged : judged[q];
  return evidence;
}

// The track of a part split from cluster k (see splitByMotion), in place of k's.
struct PartTrack {
  int partner = -1;       // cluster of the other frame, -1 for none
  ClusterMotion forward;  // the part onto the partner
  ClusterMotion back;     // the partner onto the part
};

// The points that a cluster's tracked translation carries: `members`, and the clusters of its
// frame within a vehicle's extent whose own tracks agree with it within the match tolerance. An
// object the clustering cut in two (a car's bumper, its lower body's top too grazing to be seen,
// apart from its rear window) fills with one part places the other part left.
Indices carriedWith(const ClusterSet& self, std::size_t k, const Indices& members,
                    const Eigen::Vector3f& translation, const PipelineParams& params) {
  Indices carried = members;
  const auto tolerance = static_cast<float>(params.change.visibility.match_tolerance);
  if (translation.norm() <= tolerance) return carried;  // no place left to ask about
  const ClusterTrack& own = self.tracks[k];
  const auto reach = static_cast<float>(params.change.tracking.max_extent);
  for (std::size_t j = 0; j < self.tracks.size(); ++j) {
    const ClusterTrack& t = self.tracks[j];
    if (j == k || t.partner < 0 || (t.motion.translation - translation).head<2>().norm() > tolerance ||
        (t.centroid - own.centroid).head<2>().norm() > reach)
      continue;
    carried.insert(carried.end(), self.clusters[j].begin(), self.clusters[j].end());
  }
  return carried;
}

// What the decision weighs for cluster k of `fs` (or for a part of it, with `part`).
ClusterEvidence gatherEvidence(const Cluster& c, const ClusterSet& self, const ClusterSet& other, bool fromA,
                               std::size_t k, const std::vector<Evidence>& sweptEvidenceOf,
                               const std::vector<Evidence>& otherSweptEvidenceOf,
                               const BackgroundMotion& background, double gap, const PipelineParams& params,
                               const PartTrack* part = nullptr) {
  ClusterEvidence e;
  e.points = static_cast<int>(c.indices.size());
  e.observed = c.observed;
  e.vacated = c.vacated;
  e.occluded = c.occluded;
  e.unobserved = c.unobserved;
  e.gap = gap;
  e.transform_error = background.shift.norm();
  e.match_tolerance = params.change.visibility.match_tolerance;
  const TrackingParams& t = params.change.tracking;
  const FrameStages& fs = self.frame;
  const ClusterTrack& track = self.tracks[k];
  const int partnerOf = part ? part->partner : track.partner;
  e.tracked = partnerOf >= 0;
  if (!e.tracked) {
    const Eigen::Vector3f extent = c.max - c.min;
    e.untracked = e.points < self.min_points ? "fewer than " + std::to_string(self.min_points) + " points"
                  : extent.head<2>().maxCoeff() > t.max_extent
                      ? "larger than " + std::to_string(static_cast<int>(t.max_extent)) + " m"
                      : "no partner in the other frame";
    return e;
  }
  const ClusterMotion& motion = part ? part->forward : track.motion;
  const Eigen::Vector3f& translation = motion.translation;  // maps this frame onto the other
  // As a motion from A to B, against the background's.
  e.shift = (fromA ? translation : Eigen::Vector3f(-translation)).head<2>() - background.shift;
  e.aligned_share = motion.inlier_share;
  // (A part's own shape is not measured: its motion counts whole, as far as its swept places confirm.)
  e.face_normal = part ? Eigen::Vector2f::Zero() : track.face_normal;
  // A part split from its cluster is checked by its partner registered back onto it.
  e.mutual = part || mutualPartner(self.tracks, other.tracks, k);
  if (e.mutual) {
    const ClusterMotion& reverse =
        part ? part->back : other.tracks[static_cast<std::size_t>(track.partner)].motion;
    e.reverse_error = (translation + reverse.translation).head<2>().norm();
    e.reverse_aligned_share = reverse.inlier_share;
  }
  // The smallest measurable shift: the sample spacing at the cluster's range (for a slice one or
  // two scan lines tall, whose place on the object changes with the viewpoint, the line
  // spacing), the registration noise of the scene, and twice the background's own shift (a
  // registration may miss it, on an object sliding along itself).
  const auto sensor = static_cast<std::size_t>(fs.judgedSensors.dominant(c.indices));
  const ScanResolution& resolution = fs.resolution[sensor];
  const Eigen::Vector3f d = c.centroid - fs.judgedSensors.origins[sensor];
  const double range = d.norm();
  const double lineSpacing = resolution.lineSpacingAt(d);
  const double sampleSpacing =
      std::max(range * resolution.azimuth_rad, c.max.z() - c.min.z() < 2 * lineSpacing ? lineSpacing : 0.0);
  const double noise = std::max(params.decision.motion.noise_factor * background.spread,
                                2 * static_cast<double>(background.shift.norm()));
  // The places its registered translation left, and where its partner's did: the evidence was
  // taken through the same B-to-A transform, so the translation to test is the registered one,
  // background included. A face's motion along itself is seen only there (see decideCluster), and
  // one sliding less than the match tolerance still leaves its trailing samples: for a face, a
  // place counts as left beyond two samples along the scan line (or the noise).
  const auto tolerance = static_cast<float>(params.change.visibility.match_tolerance);
  const float coverage =
      e.face_normal.isZero()
          ? tolerance
          : std::min(tolerance, static_cast<float>(std::max(noise, 2 * range * resolution.azimuth_rad)));
  e.registered_shift = translation.head<2>().norm();
  const auto placesLeft = [&](const ClusterSet& from, const ClusterSet& onto, std::size_t j,
                              const Indices& members, const std::vector<Evidence>& evidenceOf,
                              const Eigen::Vector3f& shift, int partner) {
    // A place the other frame sees held by a point of another object than the partner, one
    // tracked standing (its shift against the background within the match tolerance), says what
    // stood there stands, as far as that object's registration is trusted; not where the partner
    // hides the place from the other frame's sensor (an approaching car's own body, seen behind
    // it where its front was).
    const bool ontoIsA = (&onto == &self) == fromA;
    std::unique_ptr<SensorImages> partnerSeen;  // built at the first place asked about
    const auto standsThere = [&](int i, const Eigen::Vector3f& place) {
      const int holder = onto.clusterOf[static_cast<std::size_t>(i)];
      if (holder < 0 || holder == partner) return 0.0;
      const ClusterTrack& h = onto.tracks[static_cast<std::size_t>(holder)];
      const Eigen::Vector3f towardsB =
          ontoIsA ? h.motion.translation : Eigen::Vector3f(-h.motion.translation);
      if (h.partner < 0 || (towardsB.head<2>() - background.shift).norm() > tolerance) return 0.0;
      if (!partnerSeen)
        partnerSeen = std::make_unique<SensorImages>(*onto.frame.judged,
                                                     onto.clusters[static_cast<std::size_t>(partner)],
                                                     onto.frame.judgedSensors, onto.frame.resolution);
      for (const RangeImage& image : partnerSeen->images())
        if (image.nearestAround(place, 1, tolerance) < image.rangeTo(place) - tolerance) return 0.0;
      return alignmentTrust(h.motion.inlier_share, params.decision.motion);
    };
    const std::vector<Evidence> evidence = membersEvidence(members, evidenceOf);
    const Eigen::Vector3f normal(e.face_normal.x(), e.face_normal.y(), 0.f);
    const Eigen::Vector3f slide = shift - shift.dot(normal) * normal;  // along the face
    const bool slideLeavesPlaces = coverage < tolerance && slide.norm() > coverage;
    return sweptPoints(*from.frame.judged, members, evidence,
                       slideLeavesPlaces
                           ? fineEvidence(from.frame, onto.frame, members, evidence, coverage, params)
                           : std::vector<Evidence>(),
                       carriedWith(from, j, members, shift, params), shift, slide, coverage, tolerance,
                       *onto.frame.judged, *onto.frame.restIndex, standsThere);
  };
  const SweptPoints left = placesLeft(self, other, k, c.indices, sweptEvidenceOf, translation, partnerOf);
  e.swept_observed = left.observed;
  e.swept_vacated = left.vacated;
  e.swept_held = left.held;
  // (Where a split part's partner arrived is not asked: the partner may hold more than the part.)
  if (e.mutual && !part) {
    const auto partner = static_cast<std::size_t>(track.partner);
    const SweptPoints arrived =
        placesLeft(other, self, partner, other.clusters[partner], otherSweptEvidenceOf,
                   other.tracks[partner].motion.translation, static_cast<int>(k));
    e.arrival_observed = arrived.observed;
    e.arrival_vacated = arrived.vacated;
    e.arrival_held = arrived.held;
  }
  e.min_shift = std::max(noise, sampleSpacing);
  e.min_shift_along = std::max(noise, range * resolution.azimuth_rad);
  return e;
}

// For each cluster of `fs`, the parts (of fs.parts) it holds.
std::vector<std::vector<std::size_t>> partsOfClusters(const FrameStages& fs, std::size_t points) {
  std::vector<std::vector<std::size_t>> partsOf(fs.clusters.size());
  if (fs.parts.empty()) return partsOf;
  const std::vector<int> clusterOf = clusterOfPoints(fs.clusters, points);
  // Parts refine clusters: a part lies in one cluster or, cut below cluster.min_size, in none.
  for (std::size_t p = 0; p < fs.parts.size(); ++p) {
    const int k = clusterOf[static_cast<std::size_t>(fs.parts[p].front())];
    if (k >= 0) partsOf[static_cast<std::size_t>(k)].push_back(p);
  }
  return partsOf;
}

// The points of a split cluster that no part holds (pieces below cluster.min_size) go with the
// part whose centroid is nearest, after the parts were judged: each part's reason says how many.
void addFragments(std::vector<JudgedCluster>& parts, const Indices& whole, const Cloud& cloud) {
  std::vector<char> inPart(cloud.size(), 0);
  for (const auto& j : parts)
    for (int i : j.cluster.indices) inPart[static_cast<std::size_t>(i)] = 1;
  std::vector<std::size_t> added(parts.size(), 0);
  for (int i : whole) {
    if (inPart[static_cast<std::size_t>(i)]) continue;
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
    auto nearest =
        std::min_element(parts.begin(), parts.end(), [&](const JudgedCluster& x, const JudgedCluster& y) {
          return (x.cluster.centroid - p).squaredNorm() < (y.cluster.centroid - p).squaredNorm();
        });
    nearest->cluster.indices.push_back(i);
    ++added[static_cast<std::size_t>(nearest - parts.begin())];
  }
  for (std::size_t k = 0; k < parts.size(); ++k)
    if (added[k] > 0)
      parts[k].cluster.reason +=
          "; judged on its " + std::to_string(parts[k].cluster.indices.size() - added[k]) +
          " points, then joined by " + std::to_string(added[k]) + " of pieces below cluster.min_size";
}

// The spacing of the scan lines on a cluster at `centroid`: its sensors' lines interleave on it,
// so that of the sensors measuring `minPoints` of its points or more together, one over the sum
// of their line densities there (a single sensor's own spacing; the dominant sensor's when none
// measured that many).
double rigLineSpacing(const FrameStages& fs, const Indices& members, const Eigen::Vector3f& centroid,
                      std::size_t minPoints) {
  const FrameSensors& sensors = fs.judgedSensors;
  const auto dominant = static_cast<std::size_t>(sensors.dominant(members));
  const auto spacingOf = [&](std::size_t sensor) {
    return fs.resolution[sensor].lineSpacingAt(centroid - sensors.origins[sensor]);
  };
  if (sensors.count() == 1) return spacingOf(dominant);
  const std::vector<Indices> bySensor = sensors.split(members);
  double density = 0;  // lines per metre
  for (std::size_t sensor = 0; sensor < bySensor.size(); ++sensor)
    if (bySensor[sensor].size() >= minPoints) density += 1 / spacingOf(sensor);
  return density > 0 ? 1 / density : spacingOf(dominant);
}

// The judging of one frame's clusters (f: 0 for A, 1 for B) against the other frame's.
class FrameJudge {
 public:
  FrameJudge(int f, const JudgingInputs& in)
      : f_(f),
        in_(in),
        params_(in.params),
        self_(in.frames[static_cast<std::size_t>(f)]),
        other_(in.frames[static_cast<std::size_t>(1 - f)]),
        tolerance_(static_cast<float>(in.params.change.visibility.match_tolerance)),
        otherClusterOf_(clusterOfPoints(other_.clusters, other_.cloud->size())) {}

  std::vector<JudgedCluster> judgeAll() const {
    std::vector<JudgedCluster> judged;
    const TrackingParams& t = params_.change.tracking;
    const std::vector<int> selfClusterOf = clusterOfPoints(self_.clusters, self_.cloud->size());
    const std::vector<int> selfPartOf = clusterOfPoints(self_.parts, self_.cloud->size());
    const std::vector<int> otherPartOf = clusterOfPoints(other_.parts, other_.cloud->size());
    const ClusterSet whole{self_, self_.clusters, self_.tracks, t.min_points, selfClusterOf},
        otherWhole{other_, other_.clusters, other_.tracks, t.min_points, otherClusterOf_};
    const ClusterSet parts{self_, self_.parts, self_.partTracks, t.min_part_points, selfPartOf},
        otherParts{other_, other_.parts, other_.partTracks, t.min_part_points, otherPartOf};
    const auto partsOf = partsOfClusters(self_, self_.cloud->size());
    for (std::size_t k = 0; k < self_.clusters.size(); ++k) {
      JudgedCluster all = judge(whole, otherWhole, k);
      std::vector<JudgedCluster> split;
      if (params_.change.visibility.enabled && partsOf[k].size() >= 2)
        for (std::size_t part : partsOf[k]) split.push_back(judge(parts, otherParts, part));
      // Cut where its parts clearly disagree: a mover touching a wall, a hedge or a parked car.
      // A part is cut out as a mover only when it is seen moving (see seenMoving); another stays
      // behind as static when larger than a vehicle, or when its own registration found no
      // motion and the motion of every part seen moving, where the decision gave it weight, does
      // not carry it: the rest of a vehicle slides along itself with it (a truck's side, seen
      // apart, looks still), and the parts of a car 3 m away register a little apart, so that one
      // part's motion may carry it where another's does not.
      bool anyMover = false;
      // A motion the decision gave no weight (a slice registered onto another object) says
      // nothing of what it would carry.
      std::vector<const JudgedCluster*> weighedMovers;
      for (const JudgedCluster& j : split)
        if (seenMoving(j.cluster)) {
          anyMover = true;
          if (motionWeighed(j.cluster)) weighedMovers.push_back(&j);
        }
      const bool cut = anyMover && std::any_of(split.begin(), split.end(), [&](const JudgedCluster& j) {
                         return staysBehind(j, weighedMovers);
                       });
      if (!cut) {
        std::vector<JudgedCluster> byMotion = splitByMotion(whole, otherWhole, k, all);
        if (byMotion.empty()) byMotion = splitByVacated(whole, otherWhole, k, all);
        if (byMotion.empty()) {
          judged.push_back(std::move(all));
        } else {
          for (JudgedCluster& j : byMotion) judged.push_back(std::move(j));
        }
        continue;
      }
      addFragments(split, all.cluster.indices, *self_.judged);
      char why[160];
      std::snprintf(why, sizeof why, "split from a cluster of %zu points whose parts %.2f m apart disagree: ",
                    all.cluster.indices.size(), params_.cluster.split_tolerance);
      for (JudgedCluster& j : split) {
        j.cluster.reason = why + j.cluster.reason;
        judged.push_back(std::move(j));
      }
    }
    return judged;
  }

 private:
  // Cluster k of `self` decided (or its points `members`, tracked by `part`).
  JudgedCluster judge(const ClusterSet& self, const ClusterSet& other, std::size_t k,
                      const Indices* members = nullptr, const PartTrack* part = nullptr) const {
    JudgedCluster j;
    Cluster& c = j.cluster;
    const auto& evidenceOf = in_.evidence[static_cast<std::size_t>(f_)];
    c.indices = members ? *members : self.clusters[k];
    describePoints(c, *self.frame.judged, evidenceOf);
    c.range = (c.centroid - in_.frames[0].origin).norm();
    const ClusterEvidence e = gatherEvidence(
        c, self, other, f_ == 0, k, in_.sweptEvidence[static_cast<std::size_t>(f_)],
        in_.sweptEvidence[static_cast<std::size_t>(1 - f_)], in_.background, in_.gap, params_, part);
    if (e.tracked) {
      const int partner = part ? part->partner : self.tracks[k].partner;
      const ClusterMotion& motion = part ? part->forward : self.tracks[k].motion;
      j.partnerPoint = other.clusters[static_cast<std::size_t>(partner)].front();
      j.translation = motion.translation;
      c.displacement = f_ == 0 ? motion.translation : Eigen::Vector3f(-motion.translation);
      c.displacement.head<2>() -= in_.background.shift;
      c.aligned_share = motion.inlier_share;
    }
    ClusterDecision decision = decideCluster(e, params_.decision);
    c.speed = decision.speed;
    if (e.tracked) {
      const MotionParams& m = params_.decision.motion;
      c.motion = c.speed < m.stationary_speed ? MotionClass::Stationary
                 : c.speed < m.fast_speed     ? MotionClass::SlowMoving
                                              : MotionClass::FastMoving;
    }
    c.dynamic = decision.dynamic;
    c.ambiguous = decision.ambiguous;
    c.score = decision.score;
    c.cues = std::move(decision.cues);
    c.rule = std::move(decision.rule);
    c.reason = std::move(decision.reason);
    return j;
  }

  // Cluster k judged in two parts: `carried` registered onto its partner from `start` and back,
  // `stays` in place onto the other frame's cluster `staysBy` (-1: by no cluster's points). The
  // split stands when the carried part is seen moving and the rest is not (both moved: one
  // object, its parts seen differently); both reasons then start with `why`, both rules with
  // `rule`.
  std::vector<JudgedCluster> judgeSplit(const ClusterSet& self, const ClusterSet& other, std::size_t k,
                                        Indices carried, Indices stays, int carriedOnto,
                                        const Eigen::Vector3f& start, int staysBy, const std::string& why,
                                        const std::string& rule) const {
    std::sort(carried.begin(), carried.end());
    std::sort(stays.begin(), stays.end());
    const Cloud& cloud = *self.frame.judged;
    const Cloud& otherCloud = *other.frame.judged;
    const Indices& partnerMembers = other.clusters[static_cast<std::size_t>(carriedOnto)];
    const ClusteredFrame selfFrame{cloud, self.clusters, self.frame.judgedSensors, self.frame.resolution};
    const ClusteredFrame otherFrame{otherCloud, other.clusters, other.frame.judgedSensors,
                                    other.frame.resolution};
    const TrackingParams& t = params_.change.tracking;
    PartTrack moving;
    moving.partner = carriedOnto;
    moving.forward = registerClusterFrom(selfFrame, carried, otherCloud, partnerMembers, start, t);
    moving.back =
        registerClusterFrom(otherFrame, partnerMembers, cloud, carried, -moving.forward.translation, t);
    JudgedCluster mover = judge(self, other, k, &carried, &moving);
    if (!seenMoving(mover.cluster)) return {};
    PartTrack inPlace;
    inPlace.partner = staysBy;
    if (staysBy >= 0) {
      const Indices& by = other.clusters[static_cast<std::size_t>(staysBy)];
      inPlace.forward = registerClusterFrom(selfFrame, stays, otherCloud, by, Eigen::Vector3f::Zero(), t);
      inPlace.back = registerClusterFrom(otherFrame, by, cloud, stays, -inPlace.forward.translation, t);
    }
    JudgedCluster rest = judge(self, other, k, &stays, &inPlace);
    if (rest.cluster.dynamic) return {};
    for (JudgedCluster* j : {&mover, &rest}) {
      j->cluster.rule = rule + ", " + j->cluster.rule;
      j->cluster.reason = why + j->cluster.reason;
    }
    return {std::move(mover), std::move(rest)};
  }

  // A kept cluster whose registration carries part of it onto its partner while the rest stays
  // by points of the other frame where it is: a mover touching a parked car or a wall in this
  // frame, beside which its partner holds something else, or holds the same parked car (merged
  // with the mover in both frames). A point as near the partner carried as a point of the other
  // frame unmoved (a mover sliding along itself) goes with the carried part. Each part is
  // registered on its own, the carried one onto the partner and back, the rest in place onto the
  // cluster holding the points it stays by; where the carried part is then seen moving and the
  // rest is not, the cluster is split in two.
  std::vector<JudgedCluster> splitByMotion(const ClusterSet& self, const ClusterSet& other, std::size_t k,
                                           const JudgedCluster& all) const {
    const ClusterTrack& track = self.tracks[k];
    if (!params_.change.visibility.enabled || all.cluster.dynamic || track.partner < 0 ||
        track.motion.translation.head<2>().norm() <= tolerance_)
      return {};
    const Cloud& cloud = *self.frame.judged;
    const Cloud& otherCloud = *other.frame.judged;
    const Indices& members = self.clusters[k];
    const Indices& partnerMembers = other.clusters[static_cast<std::size_t>(track.partner)];
    const PointIndex partner(otherCloud, partnerMembers);
    // What stays is looked for among all the other frame's non-ground points (its rest index).
    const PointIndex& besides = *other.frame.restIndex;
    // Each point with the hypothesis that puts it nearer a point of the other frame.
    Indices carried, stays, neither;
    std::map<int, int> byCluster;  // points of `stays` by the other frame's cluster they stay by
    for (int i : members) {
      const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
      const PointIndex::Neighbour moved = partner.nearestWithin(p + track.motion.translation, tolerance_);
      const PointIndex::Neighbour still = besides.nearestWithin(p, tolerance_);
      if (moved.index >= 0 && (still.index < 0 || moved.distance2 <= still.distance2)) {
        carried.push_back(i);
      } else if (still.index >= 0) {
        stays.push_back(i);
        ++byCluster[otherClusterOf_[static_cast<std::size_t>(still.index)]];
      } else {
        neither.push_back(i);
      }
    }
    // Each part is judged by its own registration: as large as tracking takes.
    const auto minPoints = static_cast<std::size_t>(params_.change.tracking.min_points);
    if (carried.size() < minPoints || stays.size() < minPoints) return {};
    // What neither explains goes with the nearer part.
    {
      const PointIndex carriedIndex(cloud, carried), staysIndex(cloud, stays);
      for (int i : neither) {
        const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
        const float toCarried = carriedIndex.nearestWithin(p, INFINITY).distance2;
        const float toStays = staysIndex.nearestWithin(p, INFINITY).distance2;
        (toCarried <= toStays ? carried : stays).push_back(i);
      }
    }
    const int staysBy =
        std::max_element(byCluster.begin(), byCluster.end(), [](const auto& x, const auto& y) {
          return x.second < y.second;
        })->first;
    char why[240];
    std::snprintf(
        why, sizeof why,
        "split from a cluster of %zu points: %zu its registration carries onto its partner, %zu stay "
        "by points of the other frame where they are; ",
        members.size(), carried.size(), stays.size());
    return judgeSplit(self, other, k, std::move(carried), std::move(stays), track.partner,
                      track.motion.translation, staysBy, why, "split by motion");
  }

  // A kept cluster that its registration holds in place, while the other frame saw through part
  // of it: a mover touching something larger (a cyclist riding 0.16 m from a parked truck), the
  // whole registered as the larger one. Cut at 1.5 sample spacings at its range (a rig's lines
  // taken together, see rigLineSpacing; the pieces of one surface stay whole, as
  // joinAcrossScanLines joins lines), the pieces holding tracking.min_points of those vacated
  // places, or mostly vacated (the small pieces of the mover that the cut leaves), are
  // registered on their own onto its partner from no shift (or onto the other frame's mover
  // clustered apart, below), the rest in place; where the pieces are then seen moving and the
  // rest is not, the cluster is split in two, whichever part is larger. Where a sensor's lines are
  // not nearer than cluster.tolerance there (a VLP-16 at 15 m), the cut is along each line only:
  // at 1.5 azimuth samples (a car squeezing past a parked one, 0.3 m from it).
  std::vector<JudgedCluster> splitByVacated(const ClusterSet& self, const ClusterSet& other, std::size_t k,
                                            const JudgedCluster& all) const {
    const ClusterTrack& track = self.tracks[k];
    if (!params_.change.visibility.enabled || all.cluster.dynamic || track.partner < 0 ||
        track.motion.translation.head<2>().norm() > tolerance_)
      return {};
    const auto minPoints = static_cast<std::size_t>(params_.change.tracking.min_points);
    const Indices& members = self.clusters[k];
    const auto& evidenceOf = in_.evidence[static_cast<std::size_t>(f_)];
    std::size_t vacatedCount = 0;
    for (int i : members) vacatedCount += evidenceOf[static_cast<std::size_t>(i)] == Evidence::Vacated;
    if (vacatedCount < minPoints || members.size() < 2 * minPoints) return {};
    const Cloud& cloud = *self.frame.judged;
    const auto sensor = static_cast<std::size_t>(self.frame.judgedSensors.dominant(members));
    const Eigen::Vector3f d = all.cluster.centroid - self.frame.judgedSensors.origins[sensor];
    const ScanResolution& r = self.frame.resolution[sensor];
    ClusterParams fine = params_.cluster;
    const double lineSpacing = rigLineSpacing(self.frame, members, all.cluster.centroid, minPoints);
    fine.tolerance = 1.5 * std::max(lineSpacing, d.norm() * r.azimuth_rad);
    // Lines too far apart to be joined below the clustering's tolerance: the cut is along each line.
    if (fine.tolerance >= params_.cluster.tolerance) fine.tolerance = 1.5 * d.norm() * r.azimuth_rad;
    if (params_.cluster.split_tolerance <= 0 || fine.tolerance >= params_.cluster.tolerance) return {};
    fine.min_size = 1;
    fine.max_size = static_cast<int>(members.size());
    Indices carried, stays;
    for (Indices& piece : extractClustersFast(cloud, members, fine)) {
      std::size_t v = 0;
      for (int i : piece) v += evidenceOf[static_cast<std::size_t>(i)] == Evidence::Vacated;
      Indices& into = v >= minPoints || 2 * v > piece.size() ? carried : stays;
      into.insert(into.end(), piece.begin(), piece.end());
    }
    if (carried.size() < minPoints || stays.size() < minPoints) return {};
    char why[240];
    std::snprintf(
        why, sizeof why,
        "split from a cluster of %zu points held in place: %zu of its points %.2f m apart the other "
        "frame saw through in part, %zu the rest; ",
        members.size(), carried.size(), fine.tolerance, stays.size());
    std::vector<JudgedCluster> split =
        judgeSplit(self, other, k, carried, stays, track.partner, Eigen::Vector3f::Zero(), track.partner, why,
                   "split by vacated places");
    if (!split.empty()) return split;
    // Not in the partner: the mover was clustered apart in the other frame (a cyclist beside a
    // parked truck in one frame only), and left its place there too. The pieces are registered
    // onto the cluster tracking would have paired them with, from the offset of the two; a
    // motion the decision gave no weight does not cut, nor one onto a cluster still in place (an
    // edge of a wall seen through, registered onto another piece of it).
    const OtherClusters& others = otherClusters();
    const Eigen::Vector3f carriedCentroid = centroidOf(cloud, carried);
    std::vector<char> candidate = others.trackable;
    candidate[static_cast<std::size_t>(track.partner)] = 0;
    const int apart =
        nearestSimilarCluster(other.clusters, others.centroids, candidate, carriedCentroid, carried.size(),
                              params_.change.tracking.max_speed * in_.gap, params_.change.tracking);
    if (apart < 0 || !leftItsPlace(other.clusters[static_cast<std::size_t>(apart)])) return {};
    const Eigen::Vector3f offset = others.centroids[static_cast<std::size_t>(apart)] - carriedCentroid;
    split =
        judgeSplit(self, other, k, std::move(carried), std::move(stays), apart, offset, track.partner,
                   why + std::string("the other frame's mover clustered apart; "), "split by vacated places");
    if (split.empty() || !motionWeighed(split.front().cluster)) return {};
    return split;
  }

  // The other frame's whole clusters as tracking pairs them, measured when first asked for: only
  // the rare cut onto a mover clustered apart needs them.
  struct OtherClusters {
    std::vector<Eigen::Vector3f> centroids;
    std::vector<char> trackable;
  };
  const OtherClusters& otherClusters() const {
    if (!otherClusters_) {
      otherClusters_.emplace();
      for (const Indices& c : other_.clusters) {
        otherClusters_->centroids.push_back(centroidOf(*other_.judged, c));
        otherClusters_->trackable.push_back(trackable(*other_.judged, c, params_.change.tracking));
      }
    }
    return *otherClusters_;
  }

  // Whether the other frame's `members` were seen vacated here, as the vacated cue would vote:
  // more than decision.evidence.vacated_share of those observed.
  bool leftItsPlace(const Indices& members) const {
    const auto& evidenceOf = in_.evidence[static_cast<std::size_t>(1 - f_)];
    std::size_t observed = 0, vacated = 0;
    for (int i : members) {
      const Evidence e = evidenceOf[static_cast<std::size_t>(i)];
      observed += e == Evidence::Matched || e == Evidence::Vacated;
      vacated += e == Evidence::Vacated;
    }
    return observed > 0 && static_cast<double>(vacated) > params_.decision.evidence.vacated_share * observed;
  }

  // Whether part `j` of a cluster stays behind the motion of its parts seen moving, of which
  // `weighedMovers` are those whose motion the decision weighed (see judgeAll).
  bool staysBehind(const JudgedCluster& j, const std::vector<const JudgedCluster*>& weighedMovers) const {
    if (j.cluster.dynamic || j.cluster.ambiguous || -j.cluster.score < params_.decision.ambiguity)
      return false;
    if ((j.cluster.max - j.cluster.min).head<2>().maxCoeff() > params_.change.tracking.max_extent)
      return true;
    const Cue* motion = findCue(j.cluster, "motion");
    if (!motion || motion->vote >= 0 || weighedMovers.empty()) return false;
    const double still = alignedShare(*self_.judged, j.cluster.indices, *other_.restIndex,
                                      Eigen::Vector3f::Zero(), tolerance_);
    return std::all_of(weighedMovers.begin(), weighedMovers.end(), [&](const JudgedCluster* mover) {
      const double carried =
          alignedShare(*self_.judged, j.cluster.indices, *other_.restIndex, mover->translation, tolerance_);
      return still - carried >= params_.change.tracking.min_gain;
    });
  }

  int f_;
  const JudgingInputs& in_;
  const PipelineParams& params_;
  const FrameStages& self_;
  const FrameStages& other_;
  float tolerance_;                  // m, change.visibility.match_tolerance
  std::vector<int> otherClusterOf_;  // the other frame's cluster of each of its points, -1: none
  mutable std::optional<OtherClusters> otherClusters_;  // see otherClusters
};

}  // namespace

std::vector<JudgedCluster> judgeClusters(int f, const JudgingInputs& in) {
  return FrameJudge(f, in).judgeAll();
}

}  // namespace dor
