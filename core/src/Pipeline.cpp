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

#include "ClusterJudging.hpp"
#include "FrameStages.hpp"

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

// Members ascending, clusters by their first member: tracking samples members in order, so the
// parallel clustering's order must not change a result.
std::vector<Indices> inCanonicalOrder(std::vector<Indices> clusters) {
  for (auto& c : clusters) std::sort(c.begin(), c.end());
  std::sort(clusters.begin(), clusters.end(),
            [](const Indices& x, const Indices& y) { return x.front() < y.front(); });
  return clusters;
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
    // Of every return, the outliers too: the ray stopped there whether or not the point is judged.
    // Without them a thin pole the outlier filter dropped in one frame looks seen through from the other.
    auto imageOf = [&](const FrameStages& f) {
      return std::make_shared<const SensorImages>(*f.judged, f.finite, f.judgedSensors, f.resolution);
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
      if (c.visibility.enabled && !self.parts.empty()) {
        ChangeParams forParts = c;
        forParts.tracking.min_points = c.tracking.min_part_points;
        self.partTracks = trackClusters({*self.judged, self.parts, self.judgedSensors, self.resolution},
                                        {*other.judged, other.parts, other.judgedSensors, other.resolution},
                                        maxShift, forParts);
      } else {
        self.partTracks.clear();
      }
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
    const JudgingInputs inputs{s.frames, evidence, sweptEvidence, background, gap, params};
    std::array<std::vector<JudgedCluster>, 2> judged = {judgeClusters(0, inputs), judgeClusters(1, inputs)};
    const auto tolerance = static_cast<float>(params.change.visibility.match_tolerance);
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
      for (JudgedCluster& j : judged[static_cast<std::size_t>(f)]) {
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
            {*fs.judged, fs.judgedSensors, fs.ground.ground, fs.judgedPlanes, fs.finite, fs.resolution,
             *s.frames[static_cast<std::size_t>(1 - f)].restIndex, background.shift,
             static_cast<float>(params.change.visibility.match_tolerance), params.change.tracking.min_gain},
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
