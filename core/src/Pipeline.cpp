#include "dor/core/Pipeline.hpp"

#include <pcl/common/point_tests.h>

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <utility>

#include "dor/core/Decision.hpp"
#include "dor/core/FastStages.hpp"
#include "dor/core/GroundAlignment.hpp"
#include "dor/core/Growth.hpp"
#include "dor/core/PointIndex.hpp"
#include "dor/core/RangeImage.hpp"
#include "dor/core/ScanResolution.hpp"
#include "dor/core/Stages.hpp"
#include "dor/core/Tracking.hpp"

namespace dor {

const char* labelName(PointLabel label) {
  switch (label) {
    case PointLabel::Static:
      return "static";
    case PointLabel::Ground:
      return "ground";
    case PointLabel::Noise:
      return "noise";
    case PointLabel::Dynamic:
      return "dynamic";
  }
  return "?";
}

const char* motionClassName(MotionClass motion) {
  switch (motion) {
    case MotionClass::Unknown:
      return "unknown";
    case MotionClass::Stationary:
      return "stationary";
    case MotionClass::SlowMoving:
      return "slow-moving";
    case MotionClass::FastMoving:
      return "fast-moving";
  }
  return "?";
}

std::size_t PipelineResult::count(const FrameLabels& f, PointLabel label) const {
  return static_cast<std::size_t>(
      std::count(f.labels.begin(), f.labels.end(), static_cast<std::uint8_t>(label)));
}

namespace {

Cloud::Ptr selectByLabel(const Frame& a, const FrameLabels& labels, bool wantStatic, bool keepNoise) {
  auto out = std::make_shared<Cloud>();
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto label = static_cast<PointLabel>(labels.labels[i]);
    const bool removed = label == PointLabel::Dynamic || (!keepNoise && label == PointLabel::Noise);
    if (removed != wantStatic && pcl::isFinite((*a.cloud)[i])) out->push_back((*a.cloud)[i]);
  }
  return out;
}

}  // namespace

Cloud::Ptr PipelineResult::staticScene(const Frame& a, bool keepNoise) const {
  return selectByLabel(a, this->a, true, keepNoise);
}

Cloud::Ptr PipelineResult::removedPoints(const Frame& a, bool keepNoise) const {
  return selectByLabel(a, this->a, false, keepNoise);
}

// Per-frame output of each stage, in the working cloud's indices (= original indices, since the
// working cloud keeps every input point; non-finite ones are never selected).
struct FrameStages {
  Cloud::Ptr cloud;  // in A's frame
  Eigen::Vector3f origin =
      Eigen::Vector3f::Zero();            // the frame's reference point (a rig's: between its sensors)
  FrameSensors sensors;                   // each sensor's origin, each point's sensor
  std::vector<ScanResolution> estimated;  // per sensor, from its own points
  Indices finite;
  OutlierResult outliers;
  GroundResult ground;
  std::vector<Indices> clusters;
  // The change stage's view: the cloud, sensors and ground planes after the correction of the
  // B-to-A transform from the static background (the same as above for A, or without one).
  Cloud::Ptr judged;
  FrameSensors judgedSensors;
  std::vector<Eigen::Vector4f> judgedPlanes;
  std::vector<ScanResolution> resolution;  // per sensor, what the change stage used (estimate or parameters)
  std::shared_ptr<const SensorImages> image;  // of `judged`'s inliers: what the other frame is judged against
  std::vector<char> matched;       // per point of `ground.rest`: the other frame has one within the tolerance
  std::vector<Evidence> evidence;  // per point of `ground.rest`, by position
  std::shared_ptr<const PointIndex> restIndex;  // of `judged`'s `ground.rest`: nearest-point questions
  std::vector<ClusterTrack> tracks;             // per cluster
  // The clusters cut at cluster.split_tolerance (none when it is 0), and their tracks.
  std::vector<Indices> parts;
  std::vector<ClusterTrack> partTracks;
};

// One frame's clusters at one scale (whole clusters or their parts) with their tracks.
struct ClusterSet {
  const FrameStages& frame;
  const std::vector<Indices>& clusters;
  const std::vector<ClusterTrack>& tracks;
};

struct IncrementalPipeline::State {
  std::shared_ptr<const FramePair> pair;
  std::array<FrameStages, 2> frames;
  std::optional<PipelineParams> done;  // parameters the cached stages were computed with
  int validStages = 0;                 // stages [0, validStages) are cached
  // The change parameters the change stage's images, matches and tracks were computed with;
  // unset when the stages before changed or the change stage did not finish.
  std::optional<ChangeParams> changeDone;
  std::vector<StageStats> stats = std::vector<StageStats>(kStages.size());
  std::vector<std::string> recomputed;
  Eigen::Matrix4d correction = Eigen::Matrix4d::Identity();  // of B, found by the change stage
};

IncrementalPipeline::IncrementalPipeline(std::shared_ptr<const FramePair> pair)
    : state_(std::make_unique<State>()) {
  state_->pair = std::move(pair);
}
IncrementalPipeline::~IncrementalPipeline() = default;
IncrementalPipeline::IncrementalPipeline(IncrementalPipeline&&) noexcept = default;
IncrementalPipeline& IncrementalPipeline::operator=(IncrementalPipeline&&) noexcept = default;

const std::vector<std::string>& IncrementalPipeline::lastRecomputed() const {
  return state_->recomputed;
}
const FramePair& IncrementalPipeline::pair() const {
  return *state_->pair;
}

namespace {

// First stage whose own parameter group changed; stages before it can be reused.
int firstChangedStage(const PipelineParams& before, const PipelineParams& after) {
  // Keys that affect neither run are not a change.
  auto relevant = [](const PipelineParams& p) {
    nlohmann::json json = toJson(p);
    for (const auto& key : unusedParams(p)) {
      std::string path = "/" + key;
      std::replace(path.begin(), path.end(), '.', '/');
      const nlohmann::json::json_pointer pointer(path);
      json[pointer.parent_pointer()].erase(pointer.back());
    }
    return json;
  };
  const auto a = relevant(before), b = relevant(after);
  if (a["outliers"] != b["outliers"]) return 1;
  if (a["ground"] != b["ground"]) return 2;
  if (a["cluster"] != b["cluster"]) return 3;
  for (const char* key : {"image_azimuth_deg", "image_elevation_deg"})  // the clusters' scan lines
    if (a["change"]["visibility"][key] != b["change"]["visibility"][key]) return 3;
  if (a["change"] != b["change"]) return 4;
  if (a != b) return 5;
  return static_cast<int>(IncrementalPipeline::kStages.size());
}

// The change parameters the change stage's images, matches, tracks and correction depend on:
// all but the margins of the visibility test (and the octree mode's, which is judged anew).
nlohmann::json matchingKeys(const ChangeParams& c) {
  PipelineParams p;
  p.change = c;
  nlohmann::json keys = toJson(p)["change"];
  keys.erase("octree");
  for (const char* key : {"margin", "margin_per_m", "image_window"}) keys["visibility"].erase(key);
  return keys;
}

template <typename F>
double timed(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

double gapSeconds(const FramePair& pair, const ChangeParams& c) {
  if (pair.a.timestamp && pair.b.timestamp && *pair.b.timestamp != *pair.a.timestamp)
    return std::abs(*pair.b.timestamp - *pair.a.timestamp);
  return c.tracking.default_gap;
}

// The evidence of each point of the frame's input (NotJudged where none was taken).
std::vector<Evidence> evidencePerPoint(const FrameStages& fs, std::size_t points) {
  std::vector<Evidence> of(points, Evidence::NotJudged);
  for (std::size_t k = 0; k < fs.ground.rest.size(); ++k)
    of[static_cast<std::size_t>(fs.ground.rest[k])] = fs.evidence[k];
  return of;
}

// The evidence a place a tracked shift left gives, per point of the frame's input: that of
// evidencePerPoint, but a point the other frame matched only along its ray (its return within the
// margin, no point within the match tolerance) gives none. A mover that went less than the margin
// along the ray shows itself there: that is what its own motion predicts, not a sign it stayed.
std::vector<Evidence> sweptEvidencePerPoint(const FrameStages& fs, std::size_t points) {
  std::vector<Evidence> of = evidencePerPoint(fs, points);
  if (fs.matched.empty()) return of;  // the octree mode
  for (std::size_t k = 0; k < fs.ground.rest.size(); ++k)
    if (fs.evidence[k] == Evidence::Matched && !fs.matched[k])
      of[static_cast<std::size_t>(fs.ground.rest[k])] = Evidence::NotJudged;
  return of;
}

std::vector<Evidence> membersEvidence(const Indices& members, const std::vector<Evidence>& evidenceOf) {
  std::vector<Evidence> out;
  out.reserve(members.size());
  for (int i : members) out.push_back(evidenceOf[static_cast<std::size_t>(i)]);
  return out;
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
    e.untracked = e.points < t.min_points ? "fewer than " + std::to_string(t.min_points) + " points"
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
  // The places its registered translation left, and where its partner's did: the evidence was
  // taken through the same B-to-A transform, so the translation to test is the registered one,
  // background included.
  const auto tolerance = static_cast<float>(params.change.visibility.match_tolerance);
  e.registered_shift = translation.head<2>().norm();
  const SweptPoints left = sweptPoints(*fs.judged, c.indices, membersEvidence(c.indices, sweptEvidenceOf),
                                       carriedWith(self, k, c.indices, translation, params), translation,
                                       tolerance, *other.frame.judged, *other.frame.restIndex);
  e.swept_observed = left.observed;
  e.swept_vacated = left.vacated;
  // (Where a split part's partner arrived is not asked: the partner may hold more than the part.)
  if (e.mutual && !part) {
    const ClusterTrack& partnerTrack = other.tracks[static_cast<std::size_t>(track.partner)];
    const Indices& partner = other.clusters[static_cast<std::size_t>(track.partner)];
    const SweptPoints arrived =
        sweptPoints(*other.frame.judged, partner, membersEvidence(partner, otherSweptEvidenceOf),
                    carriedWith(other, static_cast<std::size_t>(track.partner), partner,
                                partnerTrack.motion.translation, params),
                    partnerTrack.motion.translation, tolerance, *fs.judged, *fs.restIndex);
    e.arrival_observed = arrived.observed;
    e.arrival_vacated = arrived.vacated;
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
  e.min_shift = std::max(noise, sampleSpacing);
  e.min_shift_along = std::max(noise, range * resolution.azimuth_rad);
  return e;
}

// Members ascending, clusters by their first member: tracking samples members in order, so the
// parallel clustering's order must not change a result.
std::vector<Indices> inCanonicalOrder(std::vector<Indices> clusters) {
  for (auto& c : clusters) std::sort(c.begin(), c.end());
  std::sort(clusters.begin(), clusters.end(),
            [](const Indices& x, const Indices& y) { return x.front() < y.front(); });
  return clusters;
}

// The share of `members` within `distance` of a point of `target` once moved by `shift`.
double alignedShare(const Cloud& cloud, const Indices& members, const PointIndex& target,
                    const Eigen::Vector3f& shift, float distance) {
  int aligned = 0;
  for (int i : members)
    aligned +=
        target.nearestWithin(cloud[static_cast<std::size_t>(i)].getVector3fMap() + shift, distance).index >=
        0;
  return members.empty() ? 0.0 : static_cast<double>(aligned) / static_cast<double>(members.size());
}

// For each cluster of `fs`, the parts (of fs.parts) it holds.
std::vector<std::vector<std::size_t>> partsOfClusters(const FrameStages& fs, std::size_t points) {
  std::vector<std::vector<std::size_t>> partsOf(fs.clusters.size());
  if (fs.parts.empty()) return partsOf;
  std::vector<int> clusterOf(points, -1);
  for (std::size_t k = 0; k < fs.clusters.size(); ++k)
    for (int i : fs.clusters[k]) clusterOf[static_cast<std::size_t>(i)] = static_cast<int>(k);
  // Parts refine clusters: a part lies in one cluster or, cut below cluster.min_size, in none.
  for (std::size_t p = 0; p < fs.parts.size(); ++p) {
    const int k = clusterOf[static_cast<std::size_t>(fs.parts[p].front())];
    if (k >= 0) partsOf[static_cast<std::size_t>(k)].push_back(p);
  }
  return partsOf;
}

// The points of a split cluster that no part holds (pieces below cluster.min_size) go with the
// part whose centroid is nearest, after the parts were judged: each part's reason says how many.
template <typename Judged>
void addFragments(std::vector<Judged>& parts, const Indices& whole, const Cloud& cloud) {
  std::vector<char> inPart(cloud.size(), 0);
  for (const auto& j : parts)
    for (int i : j.cluster.indices) inPart[static_cast<std::size_t>(i)] = 1;
  std::vector<std::size_t> added(parts.size(), 0);
  for (int i : whole) {
    if (inPart[static_cast<std::size_t>(i)]) continue;
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
    auto nearest = std::min_element(parts.begin(), parts.end(), [&](const Judged& x, const Judged& y) {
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
}  // namespace

PipelineResult IncrementalPipeline::run(const PipelineParams& params, ProgressObserver* progress) {
  const auto problems = params.validate();
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  State& s = *state_;
  const FramePair& pair = *s.pair;
  int start = s.done ? std::min(s.validStages, firstChangedStage(*s.done, params)) : 0;
  s.recomputed.clear();
  // Invalidate first: a cancelled run leaves only what is consistent.
  s.validStages = start;
  s.done = params;

  auto stage = [&](int index, auto&& body) {
    if (index < start) return;
    if (progress) {
      if (progress->cancelRequested()) throw Cancelled{};
      progress->stageStarted(kStages[static_cast<std::size_t>(index)]);
    }
    StageStats& st = s.stats[static_cast<std::size_t>(index)];
    st.name = kStages[static_cast<std::size_t>(index)];
    st.ms = timed(body);
    s.recomputed.push_back(st.name);
    s.validStages = index + 1;
  };
  auto& A = s.frames[0];
  auto& B = s.frames[1];
  // The frames are independent up to the change stage: each stage runs on both side by side.
  auto forBoth = [&](auto&& perFrame) {
    tbb::parallel_invoke([&] { perFrame(A, pair.a, Eigen::Matrix4d(Eigen::Matrix4d::Identity())); },
                         [&] { perFrame(B, pair.b, pair.b_to_a); });
  };

  stage(0, [&] {
    forBoth([&](FrameStages& f, const Frame& input, const Eigen::Matrix4d& toA) {
      f.cloud = toA.isIdentity() ? input.cloud : transformCloud(*input.cloud, toA);
      f.origin = (toA * input.sensor_origin.cast<double>().homogeneous()).head<3>().cast<float>();
      const FrameSensors own = sensorsOf(input);
      f.sensors = own.transformed(toA);
      f.finite = finiteIndices(*f.cloud);
      // Each sensor's sampling, from its own points in the frame's own coordinates.
      const std::vector<Indices> bySensor = own.split(f.finite);
      f.estimated.clear();
      for (std::size_t k = 0; k < own.count(); ++k)
        f.estimated.push_back(estimateResolution(*input.cloud, bySensor[k], own.origins[k]));
    });
    s.stats[0].points_a = A.finite.size();
    s.stats[0].points_b = B.finite.size();
  });
  stage(1, [&] {
    forBoth([&](FrameStages& f, const Frame&, const Eigen::Matrix4d&) {
      f.outliers = removeOutliersFast(*f.cloud, f.finite, params.outliers);
    });
    s.stats[1].points_a = A.outliers.inliers.size();
    s.stats[1].points_b = B.outliers.inliers.size();
  });
  stage(2, [&] {
    forBoth([&](FrameStages& f, const Frame&, const Eigen::Matrix4d& toA) {
      // The sensor's up axis in A's coordinates.
      const Eigen::Vector3f up = (toA.topLeftCorner<3, 3>() * Eigen::Vector3d::UnitZ()).cast<float>();
      f.ground = removeGround(*f.cloud, f.outliers.inliers, params.ground, up, f.sensors.origins);
    });
    s.stats[2].points_a = A.ground.rest.size();
    s.stats[2].points_b = B.ground.rest.size();
  });
  stage(3, [&] {
    ClusterParams finer = params.cluster;
    finer.tolerance = params.cluster.split_tolerance;
    forBoth([&](FrameStages& f, const Frame&, const Eigen::Matrix4d&) {
      // The sampling every later stage judges the frame with (the change stage too: a change of
      // the image parameters starts from here).
      f.resolution.clear();
      for (const ScanResolution& estimate : f.estimated)
        f.resolution.push_back(resolutionFor(estimate, params.change.visibility));
      // Connected at the tolerance, and across the lines of a scan sparser than it (one cluster
      // per object, not one per line); the paper's mode keeps the plain Euclidean clusters.
      auto clustersAt = [&](const ClusterParams& cluster, bool acrossLines) {
        if (!acrossLines) return inCanonicalOrder(extractClustersFast(*f.cloud, f.ground.rest, cluster));
        ClusterParams pieces = cluster;
        pieces.min_size = 1;
        pieces.max_size = std::max(cluster.max_size, static_cast<int>(f.ground.rest.size()));
        std::vector<Indices> clusters;
        for (Indices& c : joinAcrossScanLines(*f.cloud, extractClustersFast(*f.cloud, f.ground.rest, pieces),
                                              f.sensors, f.resolution, cluster.tolerance))
          if (c.size() >= static_cast<std::size_t>(cluster.min_size) &&
              c.size() <= static_cast<std::size_t>(cluster.max_size))
            clusters.push_back(std::move(c));
        return inCanonicalOrder(std::move(clusters));
      };
      const bool visibility = params.change.visibility.enabled;
      f.clusters = clustersAt(params.cluster, visibility);
      f.parts = finer.tolerance > 0 ? clustersAt(finer, visibility) : std::vector<Indices>{};
    });
    s.stats[3].points_a = A.clusters.size();
    s.stats[3].points_b = B.clusters.size();
  });
  // The change stage in full: each frame judged against the other and its clusters tracked into
  // it; when the static background moved as a whole, everything again through the corrected
  // transform.
  auto judgeChanges = [&](const ChangeParams& c) {
    const double maxShift = c.tracking.max_speed * gapSeconds(pair, c);
    for (auto* f : {&A, &B}) {
      f->judged = f->cloud;
      f->judgedSensors = f->sensors;
      f->judgedPlanes = f->ground.planes;
    }
    auto imageOf = [&](const FrameStages& f) {
      return std::make_shared<const SensorImages>(*f.judged, f.outliers.inliers, f.judgedSensors,
                                                  f.resolution);
    };
    // Each frame against the other: the two halves touch disjoint outputs, so they run side by side.
    auto judge = [&](FrameStages& self, const FrameStages& other) {
      if (c.visibility.enabled) {
        self.matched = matchedPoints(*self.judged, self.ground.rest, *other.image, c, self.judgedSensors);
        self.evidence = visibilityEvidence(*self.judged, self.ground.rest, self.matched, *other.image, c,
                                           self.judgedSensors, self.image.get());
      } else {
        self.evidence = octreeChange(*self.judged, self.ground.rest, *other.judged, other.outliers.inliers, c,
                                     self.judgedSensors);
      }
      self.tracks =
          trackClusters({*self.judged, self.clusters, self.judgedSensors, self.resolution},
                        {*other.judged, other.clusters, other.judgedSensors, other.resolution}, maxShift, c);
      self.partTracks =
          c.visibility.enabled && !self.parts.empty()
              ? trackClusters({*self.judged, self.parts, self.judgedSensors, self.resolution},
                              {*other.judged, other.parts, other.judgedSensors, other.resolution}, maxShift,
                              c)
              : std::vector<ClusterTrack>{};
    };
    auto judgeBoth = [&] {
      tbb::parallel_invoke([&] { judge(A, B); }, [&] { judge(B, A); });
      reconcileTracks({*A.judged, A.clusters, A.judgedSensors, A.resolution},
                      {*B.judged, B.clusters, B.judgedSensors, B.resolution}, A.tracks, B.tracks, c,
                      /*mutualPairsHold=*/false);
      if (!A.partTracks.empty() && !B.partTracks.empty())
        reconcileTracks({*A.judged, A.parts, A.judgedSensors, A.resolution},
                        {*B.judged, B.parts, B.judgedSensors, B.resolution}, A.partTracks, B.partTracks, c,
                        /*mutualPairsHold=*/true);
    };
    // B judged through the B-to-A transform corrected by `correction` (of B's points in A's frame).
    auto correctB = [&](const Eigen::Matrix4d& correction) {
      s.correction = correction;
      const Eigen::Matrix4f f = correction.cast<float>();
      B.judged = transformCloud(*B.cloud, correction);
      B.judgedSensors = B.sensors;
      for (Eigen::Vector3f& origin : B.judgedSensors.origins) origin = (f * origin.homogeneous()).head<3>();
      B.judgedPlanes.clear();
      for (const Eigen::Vector4f& plane : B.ground.planes) {
        const Eigen::Vector3f normal = f.topLeftCorner<3, 3>() * plane.head<3>();
        B.judgedPlanes.emplace_back(normal.x(), normal.y(), normal.z(),
                                    plane[3] - normal.dot(f.block<3, 1>(0, 3)));
      }
    };
    s.correction = Eigen::Matrix4d::Identity();
    // The B-to-A transform was off where the static background moved as a whole: its height and
    // tilt show on the ground both frames saw, its motion in the ground plane on the tracked
    // clusters. Judged through the corrected transform, static surfaces are no longer vacated.
    // (The octree mode is the paper's, taken as it is.)
    const bool correcting = c.visibility.enabled && c.tracking.correct_transform;
    // How far a correction moves a point 20 m from A's sensor (a typical range of the tracked
    // clusters), in the direction where it moves most. One that moves it by more than a tenth of
    // the match tolerance is applied: static clusters would register that far off, near the
    // smallest measurable shift.
    auto reach = [&](const Eigen::Matrix4d& correction) {
      double most = 0;
      for (const Eigen::Vector2d& d : {Eigen::Vector2d(20, 0), Eigen::Vector2d(0, 20),
                                       Eigen::Vector2d(-20, 0), Eigen::Vector2d(0, -20)}) {
        const Eigen::Vector4d p(A.origin.x() + d.x(), A.origin.y() + d.y(), A.origin.z(), 1);
        most = std::max(most, (correction * p - p).norm());
      }
      return most;
    };
    const double tolerance = c.visibility.match_tolerance;
    if (correcting && !A.ground.planes.empty() && !B.ground.planes.empty()) {
      Eigen::Vector4f plane = A.ground.planes.front();
      if (plane.head<3>().dot(A.origin) + plane[3] < 0) plane = -plane;  // its normal up, to the sensor
      const GroundAlignment ground =
          alignGround(*A.cloud, A.ground.ground, *B.cloud, B.ground.ground, plane, A.origin,
                      c.tracking.ground_cell, params.ground.distance_threshold);
      if (reach(ground.correction) > tolerance / 10) correctB(ground.correction);
    }
    if (c.visibility.enabled)
      tbb::parallel_invoke([&] { A.image = imageOf(A); }, [&] { B.image = imageOf(B); });
    judgeBoth();
    if (correcting) {
      const Eigen::Matrix4d correction = backgroundCorrection(A.tracks, B.tracks, tolerance);
      if (reach(correction) > tolerance / 10) {
        correctB(correction * s.correction);
        B.image = imageOf(B);  // A's stands: A did not move
        judgeBoth();
      }
    }
    tbb::parallel_invoke([&] { A.restIndex = std::make_shared<const PointIndex>(*A.judged, A.ground.rest); },
                         [&] { B.restIndex = std::make_shared<const PointIndex>(*B.judged, B.ground.rest); });
  };

  if (start < 4) s.changeDone.reset();
  stage(4, [&] {
    // Each frame's non-ground points against everything the other frame saw (ground included).
    const ChangeParams& c = params.change;
    const std::optional<ChangeParams> before = std::exchange(s.changeDone, std::nullopt);
    if (before && c.visibility.enabled && matchingKeys(*before) == matchingKeys(c)) {
      // Only a margin changed: the images, matches, tracks and correction stand.
      forBoth([&](FrameStages& self, const Frame&, const Eigen::Matrix4d&) {
        const FrameStages& other = &self == &A ? B : A;
        self.evidence = visibilityEvidence(*self.judged, self.ground.rest, self.matched, *other.image, c,
                                           self.judgedSensors, self.image.get());
      });
    } else {
      judgeChanges(c);
    }
    s.changeDone = c;
    auto vacated = [](const std::vector<Evidence>& e) {
      return static_cast<std::size_t>(std::count(e.begin(), e.end(), Evidence::Vacated));
    };
    s.stats[4].points_a = vacated(A.evidence);
    s.stats[4].points_b = vacated(B.evidence);
  });

  PipelineResult result;
  stage(5, [] {});  // timed below; the decision is cheap and always rebuilt into the result
  const double decisionMs = timed([&] {
    const double gap = gapSeconds(pair, params.change);
    const BackgroundMotion background = backgroundMotion(A.tracks, B.tracks);
    result.background_shift = background.shift;
    const std::array<std::vector<Evidence>, 2> evidence = {evidencePerPoint(A, pair.a.size()),
                                                           evidencePerPoint(B, pair.b.size())};
    const std::array<std::vector<Evidence>, 2> sweptEvidence = {sweptEvidencePerPoint(A, pair.a.size()),
                                                                sweptEvidencePerPoint(B, pair.b.size())};
    // A decided cluster, with the first point of the cluster it was tracked onto (-1: none).
    struct Judged {
      Cluster cluster;
      int partnerPoint = -1;
      Eigen::Vector3f translation = Eigen::Vector3f::Zero();  // registered onto the other frame
    };
    auto judge = [&](int f, const ClusterSet& self, const ClusterSet& other, std::size_t k,
                     const Indices* members = nullptr, const PartTrack* part = nullptr) {
      Judged j;
      Cluster& c = j.cluster;
      const auto& evidenceOf = evidence[static_cast<std::size_t>(f)];
      c.indices = members ? *members : self.clusters[k];
      describePoints(c, *self.frame.judged, evidenceOf);
      c.range = (c.centroid - A.origin).norm();
      const ClusterEvidence e =
          gatherEvidence(c, self, other, f == 0, k, sweptEvidence[static_cast<std::size_t>(f)],
                         sweptEvidence[static_cast<std::size_t>(1 - f)], background, gap, params, part);
      if (e.tracked) {
        const int partner = part ? part->partner : self.tracks[k].partner;
        const ClusterMotion& motion = part ? part->forward : self.tracks[k].motion;
        j.partnerPoint = other.clusters[static_cast<std::size_t>(partner)].front();
        j.translation = motion.translation;
        c.displacement = f == 0 ? motion.translation : Eigen::Vector3f(-motion.translation);
        c.displacement.head<2>() -= background.shift;
        c.aligned_share = motion.inlier_share;
      }
      ClusterDecision decision = decideCluster(e, params.decision);
      c.speed = decision.speed;
      if (e.tracked) {
        const MotionParams& m = params.decision.motion;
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
    };
    // Per frame, the cluster of each point (-1: none).
    std::array<std::vector<int>, 2> clusterOf;
    for (int f = 0; f < 2; ++f) {
      const FrameStages& fs = s.frames[static_cast<std::size_t>(f)];
      clusterOf[static_cast<std::size_t>(f)].assign(fs.cloud->size(), -1);
      for (std::size_t c = 0; c < fs.clusters.size(); ++c)
        for (int i : fs.clusters[c])
          clusterOf[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)] = static_cast<int>(c);
    }
    // Cluster k judged in two parts: `carried` registered onto its partner from `start` and back,
    // `stays` in place onto the other frame's cluster `staysBy` (-1: by no cluster's points). The
    // split stands when the carried part is seen moving and the rest is not (both moved: one
    // object, its parts seen differently); both reasons then start with `why`, both rules with
    // `rule`.
    auto judgeSplit = [&](int f, const ClusterSet& self, const ClusterSet& other, std::size_t k,
                          Indices carried, Indices stays, const Eigen::Vector3f& start, int staysBy,
                          const std::string& why, const std::string& rule) -> std::vector<Judged> {
      std::sort(carried.begin(), carried.end());
      std::sort(stays.begin(), stays.end());
      const ClusterTrack& track = self.tracks[k];
      const Cloud& cloud = *self.frame.judged;
      const Cloud& otherCloud = *other.frame.judged;
      const Indices& partnerMembers = other.clusters[static_cast<std::size_t>(track.partner)];
      const ClusteredFrame selfFrame{cloud, self.clusters, self.frame.judgedSensors, self.frame.resolution};
      const ClusteredFrame otherFrame{otherCloud, other.clusters, other.frame.judgedSensors,
                                      other.frame.resolution};
      const TrackingParams& t = params.change.tracking;
      PartTrack moving;
      moving.partner = track.partner;
      moving.forward = registerClusterFrom(selfFrame, carried, otherCloud, partnerMembers, start, t);
      moving.back =
          registerClusterFrom(otherFrame, partnerMembers, cloud, carried, -moving.forward.translation, t);
      Judged mover = judge(f, self, other, k, &carried, &moving);
      if (!seenMoving(mover.cluster)) return {};
      PartTrack inPlace;
      inPlace.partner = staysBy;
      if (staysBy >= 0) {
        const Indices& by = other.clusters[static_cast<std::size_t>(staysBy)];
        inPlace.forward = registerClusterFrom(selfFrame, stays, otherCloud, by, Eigen::Vector3f::Zero(), t);
        inPlace.back = registerClusterFrom(otherFrame, by, cloud, stays, -inPlace.forward.translation, t);
      }
      Judged rest = judge(f, self, other, k, &stays, &inPlace);
      if (rest.cluster.dynamic) return {};
      for (Judged* j : {&mover, &rest}) {
        j->cluster.rule = rule + ", " + j->cluster.rule;
        j->cluster.reason = why + j->cluster.reason;
      }
      return {std::move(mover), std::move(rest)};
    };
    // A kept cluster whose registration carries part of it onto its partner while the rest stays
    // by points of the other frame where it is: a mover touching a parked car or a wall in this
    // frame, beside which its partner holds something else, or holds the same parked car (merged
    // with the mover in both frames). A point as near the partner carried as a point of the other
    // frame unmoved (a mover sliding along itself) goes with the carried part. Each part is
    // registered on its own, the carried one onto the partner and back, the rest in place onto the
    // cluster holding the points it stays by; where the carried part is then seen moving and the
    // rest is not, the cluster is split in two.
    const auto tolerance = static_cast<float>(params.change.visibility.match_tolerance);
    auto splitByMotion = [&](int f, const ClusterSet& self, const ClusterSet& other, std::size_t k,
                             const Judged& all) -> std::vector<Judged> {
      const ClusterTrack& track = self.tracks[k];
      if (!params.change.visibility.enabled || all.cluster.dynamic || track.partner < 0 ||
          track.motion.translation.head<2>().norm() <= tolerance)
        return {};
      const Cloud& cloud = *self.frame.judged;
      const Cloud& otherCloud = *other.frame.judged;
      const Indices& members = self.clusters[k];
      const Indices& partnerMembers = other.clusters[static_cast<std::size_t>(track.partner)];
      const PointIndex partner(otherCloud, partnerMembers);
      // What stays is looked for among all the other frame's non-ground points (its rest index).
      const PointIndex& besides = *other.frame.restIndex;
      const std::vector<int>& otherClusterOf = clusterOf[static_cast<std::size_t>(1 - f)];
      // Each point with the hypothesis that puts it nearer a point of the other frame.
      Indices carried, stays, neither;
      std::map<int, int> byCluster;  // points of `stays` by the other frame's cluster they stay by
      for (int i : members) {
        const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
        const PointIndex::Neighbour moved = partner.nearestWithin(p + track.motion.translation, tolerance);
        const PointIndex::Neighbour still = besides.nearestWithin(p, tolerance);
        if (moved.index >= 0 && (still.index < 0 || moved.distance2 <= still.distance2)) {
          carried.push_back(i);
        } else if (still.index >= 0) {
          stays.push_back(i);
          ++byCluster[otherClusterOf[static_cast<std::size_t>(still.index)]];
        } else {
          neither.push_back(i);
        }
      }
      // Each part is judged by its own registration: as large as tracking takes.
      const auto minPoints = static_cast<std::size_t>(params.change.tracking.min_points);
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
      return judgeSplit(f, self, other, k, std::move(carried), std::move(stays), track.motion.translation,
                        staysBy, why, "split by motion");
    };
    // A kept cluster that its registration holds in place, while the other frame saw through part
    // of it: a mover touching something larger (a cyclist riding 0.16 m from a parked truck), the
    // whole registered as the larger one. Cut at 1.5 sample spacings of its sensor at its range
    // (the pieces of one surface stay whole, as joinAcrossScanLines joins lines), the pieces
    // holding tracking.min_points of those vacated places, or mostly vacated (the small pieces of
    // the mover that the cut leaves), are registered on their own onto its partner from no shift,
    // the rest in place; where the pieces are then seen moving and the rest is not, the cluster
    // is split in two, whichever part is larger. A sensor whose spacing there is not below
    // cluster.tolerance cuts nothing the clustering did not.
    auto splitByVacated = [&](int f, const ClusterSet& self, const ClusterSet& other, std::size_t k,
                              const Judged& all) -> std::vector<Judged> {
      const ClusterTrack& track = self.tracks[k];
      if (!params.change.visibility.enabled || all.cluster.dynamic || track.partner < 0 ||
          track.motion.translation.head<2>().norm() > tolerance)
        return {};
      const auto minPoints = static_cast<std::size_t>(params.change.tracking.min_points);
      const Indices& members = self.clusters[k];
      const auto& evidenceOf = evidence[static_cast<std::size_t>(f)];
      std::size_t vacatedCount = 0;
      for (int i : members) vacatedCount += evidenceOf[static_cast<std::size_t>(i)] == Evidence::Vacated;
      if (vacatedCount < minPoints || members.size() < 2 * minPoints) return {};
      const Cloud& cloud = *self.frame.judged;
      const auto sensor = static_cast<std::size_t>(self.frame.judgedSensors.dominant(members));
      const Eigen::Vector3f d = all.cluster.centroid - self.frame.judgedSensors.origins[sensor];
      const ScanResolution& r = self.frame.resolution[sensor];
      ClusterParams fine = params.cluster;
      fine.tolerance = 1.5 * std::max(r.lineSpacingAt(d), d.norm() * r.azimuth_rad);
      if (params.cluster.split_tolerance <= 0 || fine.tolerance >= params.cluster.tolerance) return {};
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
      return judgeSplit(f, self, other, k, std::move(carried), std::move(stays), Eigen::Vector3f::Zero(),
                        track.partner, why, "split by vacated places");
    };
    std::array<std::vector<Judged>, 2> judged;
    for (int f = 0; f < 2; ++f) {
      const FrameStages& fs = s.frames[static_cast<std::size_t>(f)];
      const FrameStages& other = s.frames[static_cast<std::size_t>(1 - f)];
      const ClusterSet whole{fs, fs.clusters, fs.tracks}, otherWhole{other, other.clusters, other.tracks};
      const ClusterSet parts{fs, fs.parts, fs.partTracks}, otherParts{other, other.parts, other.partTracks};
      const auto partsOf = partsOfClusters(fs, fs.cloud->size());
      for (std::size_t k = 0; k < fs.clusters.size(); ++k) {
        Judged all = judge(f, whole, otherWhole, k);
        std::vector<Judged> split;
        if (params.change.visibility.enabled && partsOf[k].size() >= 2)
          for (std::size_t part : partsOf[k]) split.push_back(judge(f, parts, otherParts, part));
        // Cut where its parts clearly disagree: a mover touching a wall, a hedge or a parked car.
        // A part is cut out as a mover only when it is seen moving (see seenMoving); another stays
        // behind as static when larger than a vehicle, or when its own registration found no
        // motion and the mover's motion, one the decision gave weight, does not carry it: the
        // rest of a vehicle slides along itself with it (a truck's side, seen apart, looks still).
        auto staysBehind = [&](const Judged& j, const Judged& mover) {
          if (j.cluster.dynamic || j.cluster.ambiguous || -j.cluster.score < params.decision.ambiguity)
            return false;
          if ((j.cluster.max - j.cluster.min).head<2>().maxCoeff() > params.change.tracking.max_extent)
            return true;
          const Cue* motion = findCue(j.cluster, "motion");
          if (!motion || motion->vote >= 0) return false;
          // A motion the decision gave no weight (a slice registered onto another object) says
          // nothing of what it would carry.
          const Cue* moverMotion = findCue(mover.cluster, "motion");
          if (!moverMotion || !(moverMotion->weight > 0)) return false;
          const auto tolerance = static_cast<float>(params.change.visibility.match_tolerance);
          const double still = alignedShare(*fs.judged, j.cluster.indices, *other.restIndex,
                                            Eigen::Vector3f::Zero(), tolerance);
          const double carried =
              alignedShare(*fs.judged, j.cluster.indices, *other.restIndex, mover.translation, tolerance);
          return still - carried >= params.change.tracking.min_gain;
        };
        const bool cut = std::any_of(split.begin(), split.end(), [&](const Judged& mover) {
          return seenMoving(mover.cluster) && std::any_of(split.begin(), split.end(), [&](const Judged& j) {
                   return staysBehind(j, mover);
                 });
        });
        if (!cut) {
          std::vector<Judged> byMotion = splitByMotion(f, whole, otherWhole, k, all);
          if (byMotion.empty()) byMotion = splitByVacated(f, whole, otherWhole, k, all);
          if (byMotion.empty()) {
            judged[static_cast<std::size_t>(f)].push_back(std::move(all));
          } else {
            for (Judged& j : byMotion) judged[static_cast<std::size_t>(f)].push_back(std::move(j));
          }
          continue;
        }
        addFragments(split, all.cluster.indices, *fs.judged);
        char why[160];
        std::snprintf(why, sizeof why,
                      "split from a cluster of %zu points whose parts %.2f m apart disagree: ",
                      all.cluster.indices.size(), params.cluster.split_tolerance);
        for (Judged& j : split) {
          j.cluster.reason = why + j.cluster.reason;
          judged[static_cast<std::size_t>(f)].push_back(std::move(j));
        }
      }
    }
    int nextId = 0;
    std::vector<int> partnerPoints;  // per cluster of the result
    std::size_t firstOfB = 0;
    for (int f = 0; f < 2; ++f) {
      const FrameStages& fs = s.frames[static_cast<std::size_t>(f)];
      FrameLabels& out = f == 0 ? result.a : result.b;
      const std::size_t n = f == 0 ? pair.a.size() : pair.b.size();
      out.labels.assign(n, static_cast<std::uint8_t>(PointLabel::Noise));
      out.cluster.assign(n, -1);
      for (int i : fs.ground.ground)
        out.labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(PointLabel::Ground);
      if (f == 1) firstOfB = result.clusters.size();
      for (Judged& j : judged[static_cast<std::size_t>(f)]) {
        Cluster& c = j.cluster;
        c.id = nextId++;
        c.frame = f;
        const auto label = static_cast<std::uint8_t>(c.dynamic ? PointLabel::Dynamic : PointLabel::Static);
        for (int i : c.indices) {
          out.labels[static_cast<std::size_t>(i)] = label;
          out.cluster[static_cast<std::size_t>(i)] = c.id;
        }
        partnerPoints.push_back(j.partnerPoint);
        result.clusters.push_back(std::move(c));
      }
    }
    // Tracked onto: the result's cluster that holds the partner's first point.
    for (std::size_t k = 0; k < result.clusters.size(); ++k) {
      if (partnerPoints[k] < 0) continue;
      const FrameLabels& other = result.clusters[k].frame == 0 ? result.b : result.a;
      result.clusters[k].match = other.cluster[static_cast<std::size_t>(partnerPoints[k])];
    }
    // Of a match's matched points, those a point the other frame kept is within the match
    // tolerance of: not one removed as moving (the mover, another view of a mover), nor the ground,
    // which lies under an object whether it moved or not.
    auto stayed = [&](const Cluster& match) {
      const FrameStages& self = s.frames[static_cast<std::size_t>(match.frame)];
      const FrameStages& other = s.frames[static_cast<std::size_t>(1 - match.frame)];
      const FrameLabels& otherLabels = match.frame == 0 ? result.b : result.a;
      const Eigen::Vector3f low = match.min.array() - tolerance, high = match.max.array() + tolerance;
      Indices near;
      for (int i : other.outliers.inliers) {
        const Eigen::Vector3f p = (*other.judged)[static_cast<std::size_t>(i)].getVector3fMap();
        const auto label = static_cast<PointLabel>(otherLabels.labels[static_cast<std::size_t>(i)]);
        if (label != PointLabel::Dynamic && label != PointLabel::Ground && (p.array() >= low.array()).all() &&
            (p.array() <= high.array()).all())
          near.push_back(i);
      }
      if (near.empty()) return 0;
      const PointIndex index(*other.judged, near);
      const auto& evidenceOf = evidence[static_cast<std::size_t>(match.frame)];
      int count = 0;
      for (int i : match.indices)
        count += evidenceOf[static_cast<std::size_t>(i)] == Evidence::Matched &&
                 index.nearestWithin((*self.judged)[static_cast<std::size_t>(i)].getVector3fMap(), tolerance)
                         .index >= 0;
      return count;
    };
    removeWhereMoversWere(result.clusters, result.a, result.b, params.decision, stayed,
                          background.shift.norm(), params.change.visibility.match_tolerance);
    if (params.decision.growth.enabled)
      for (int f = 0; f < 2; ++f) {
        const FrameStages& fs = s.frames[static_cast<std::size_t>(f)];
        growDynamicClusters(
            result.clusters, f == 0 ? 0 : firstOfB, f == 0 ? firstOfB : result.clusters.size(),
            {*fs.judged, fs.judgedSensors, fs.ground.ground, fs.judgedPlanes, fs.finite, fs.resolution},
            f == 0 ? result.a : result.b, static_cast<float>(params.cluster.tolerance),
            params.decision.growth);
      }
    cutOutMovers(result.clusters, result.a, result.b, {*A.judged, evidence[0]}, {*B.judged, evidence[1]},
                 params.decision, background.shift.cast<float>(), pair.a.sensor_origin, tolerance,
                 static_cast<float>(params.cluster.split_tolerance),
                 static_cast<std::size_t>(params.change.tracking.min_points));
  });
  s.stats[5].name = kStages[5];
  s.stats[5].ms = decisionMs;
  s.stats[5].points_a = result.count(result.a, PointLabel::Dynamic);
  s.stats[5].points_b = result.count(result.b, PointLabel::Dynamic);
  if (s.recomputed.empty() || s.recomputed.back() != kStages[5]) s.recomputed.push_back(kStages[5]);

  result.stages = s.stats;
  result.b_to_a = s.correction * pair.b_to_a;
  result.transform_correction = s.correction;
  result.b_in_a = B.judged;
  result.resolution = {A.resolution.front(), B.resolution.front()};
  result.sensor_resolution = {A.resolution, B.resolution};
  result.warnings = pair.warnings;
  if (!s.correction.isIdentity()) {
    const Eigen::Matrix3d rotation = s.correction.topLeftCorner<3, 3>();
    const double cm = 100 * s.correction.block<2, 1>(0, 3).norm(), up = 100 * s.correction(2, 3);
    const double yaw = std::atan2(rotation(1, 0), rotation(0, 0)) * 180 / M_PI;
    const double tilt = std::acos(std::clamp(rotation(2, 2), -1.0, 1.0)) * 180 / M_PI;
    char text[300];
    std::snprintf(text, sizeof text,
                  "the static background moved by %.0f cm and %.2f deg in the ground plane, %.0f cm up and "
                  "%.2f deg of tilt between the frames: the B-to-A transform was off, and was corrected "
                  "from the ground and the tracked clusters",
                  cm, yaw, up, tilt);
    result.warnings.push_back(text);
  }
  if (result.background_shift.norm() > params.change.visibility.match_tolerance / 2)
    result.warnings.push_back(
        "the clusters tracked between the frames moved by a median " +
        std::to_string(static_cast<int>(std::lround(100 * result.background_shift.norm()))) +
        " cm: the B-to-A transform looks off and static objects may be removed (try --align refine)");
  for (const auto& w : A.ground.warnings) result.warnings.push_back("A: " + w);
  for (const auto& w : B.ground.warnings) result.warnings.push_back("B: " + w);
  return result;
}

PipelineResult runPipeline(const FramePair& pair, const PipelineParams& params, ProgressObserver* progress) {
  IncrementalPipeline pipeline(std::make_shared<const FramePair>(pair));
  return pipeline.run(params, progress);
}

}  // namespace dor
