#include "dor/core/Pipeline.hpp"

#include <pcl/common/point_tests.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "dor/core/FastStages.hpp"
#include "dor/core/PointIndex.hpp"
#include "dor/core/Stages.hpp"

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
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  Indices finite;
  OutlierResult outliers;
  GroundResult ground;
  std::vector<Indices> clusters;
  std::vector<Evidence> evidence;     // per point of `ground.rest`, by position
  std::vector<int> partner;           // per cluster: the other frame's cluster it matches, or -1
  std::vector<ClusterMotion> motion;  // per cluster: its translation onto that partner
  // Per cluster, how much of that translation is evidence of motion. A thin cluster that is long
  // (a face of a wall or a car) slides along itself, so only its motion across the face counts;
  // a short one (a cyclist from the side) has ends that pin it, but less sharply than a thick
  // object, so along itself it must move more than the match tolerance. Unit normal of a thin
  // cluster, zero for a thick one.
  std::vector<Eigen::Vector2f> faceNormal;
  std::vector<char> longFace;
};

struct IncrementalPipeline::State {
  std::shared_ptr<const FramePair> pair;
  std::array<FrameStages, 2> frames;
  std::optional<PipelineParams> done;  // parameters the cached stages were computed with
  int validStages = 0;                 // stages [0, validStages) are cached
  std::vector<StageStats> stats = std::vector<StageStats>(kStages.size());
  std::vector<std::string> recomputed;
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
  if (a["change"] != b["change"]) return 4;
  if (a != b) return 5;
  return static_cast<int>(IncrementalPipeline::kStages.size());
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

Eigen::Vector3f centroidOf(const Cloud& cloud, const Indices& members) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int i : members) sum += cloud[static_cast<std::size_t>(i)].getVector3fMap();
  return sum / static_cast<float>(members.size());
}

// Pairs each cluster with the nearest similar-sized cluster of the other frame and registers
// it there, giving its translation between the frames.
void trackClusters(FrameStages& self, const FrameStages& other, double maxShift, const ChangeParams& params) {
  // Spread across the main horizontal axis (spread < 0: the cluster is not tracked at all) and
  // the direction of that spread.
  struct Shape {
    float spread = -1;
    float length = 0;  // m, along the main horizontal axis (of a uniform segment as long)
    Eigen::Vector2f minorAxis = Eigen::Vector2f::Zero();
  };
  auto shapeOf = [&](const Cloud& cloud, const Indices& members) -> Shape {
    if (static_cast<int>(members.size()) < params.tracking.min_points) return {};
    Eigen::Vector2f lo = Eigen::Vector2f::Constant(INFINITY), hi = -lo, mean = Eigen::Vector2f::Zero();
    for (int i : members) {
      const Eigen::Vector2f p = cloud[static_cast<std::size_t>(i)].getVector3fMap().head<2>();
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p), mean += p;
    }
    if ((hi - lo).maxCoeff() > params.tracking.max_extent) return {};
    mean /= static_cast<float>(members.size());
    Eigen::Matrix2f covariance = Eigen::Matrix2f::Zero();
    for (int i : members) {
      const Eigen::Vector2f d = cloud[static_cast<std::size_t>(i)].getVector3fMap().head<2>() - mean;
      covariance += d * d.transpose();
    }
    covariance /= static_cast<float>(members.size());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2f> solver(covariance);
    return {std::sqrt(std::max(0.f, solver.eigenvalues()(0))),
            std::sqrt(12 * std::max(0.f, solver.eigenvalues()(1))), solver.eigenvectors().col(0)};
  };
  std::vector<char> otherTrackable;
  for (const auto& c : other.clusters) otherTrackable.push_back(shapeOf(*other.cloud, c).spread >= 0);
  std::vector<Eigen::Vector3f> mine, theirs;
  for (const auto& c : self.clusters) mine.push_back(centroidOf(*self.cloud, c));
  for (const auto& c : other.clusters) theirs.push_back(centroidOf(*other.cloud, c));
  self.partner.assign(self.clusters.size(), -1);
  self.motion.assign(self.clusters.size(), ClusterMotion{});
  self.faceNormal.assign(self.clusters.size(), Eigen::Vector2f::Zero());
  self.longFace.assign(self.clusters.size(), 0);
  // Which cluster of the other frame holds the points right where this cluster's points are.
  Indices clustered;
  for (const auto& c : other.clusters) clustered.insert(clustered.end(), c.begin(), c.end());
  const PointIndex index(*other.cloud, clustered);
  std::vector<int> clusterOf(other.cloud->size(), -1);
  for (std::size_t j = 0; j < other.clusters.size(); ++j)
    for (int i : other.clusters[j]) clusterOf[static_cast<std::size_t>(i)] = static_cast<int>(j);
  const auto tolerance = static_cast<float>(params.visibility.match_tolerance);
  auto inPlacePartner = [&](const Indices& members) {
    std::map<int, int> votes;
    for (int i : members) {
      const PointIndex::Neighbour n =
          index.nearestWithin((*self.cloud)[static_cast<std::size_t>(i)].getVector3fMap(), tolerance);
      if (n.index >= 0) ++votes[clusterOf[static_cast<std::size_t>(n.index)]];
    }
    int best = -1, bestVotes = 0;
    for (const auto& [j, n] : votes)
      if (n > bestVotes) best = j, bestVotes = n;
    return 2 * bestVotes >= static_cast<int>(members.size()) ? best : -1;
  };
  for (std::size_t k = 0; k < self.clusters.size(); ++k) {
    const Shape shape = shapeOf(*self.cloud, self.clusters[k]);
    if (shape.spread < 0) continue;
    if (shape.spread < params.tracking.min_thickness) {
      self.faceNormal[k] = shape.minorAxis;
      // A planar one (a fragment of a wall cut off by occlusion) is a face whatever its length.
      self.longFace[k] =
          shape.length >= params.tracking.min_face_length || shape.spread < params.tracking.min_thickness / 4;
    }
    // Mostly still in place: register against what is there (an object sliding along itself,
    // or the same object clustered differently); otherwise the nearest similar cluster.
    self.partner[k] = inPlacePartner(self.clusters[k]);
    double best = self.partner[k] >= 0 ? -1 : maxShift;
    for (std::size_t j = 0; j < other.clusters.size(); ++j) {
      if (!otherTrackable[j]) continue;
      const double ratio =
          static_cast<double>(other.clusters[j].size()) / static_cast<double>(self.clusters[k].size());
      const double distance = (theirs[j] - mine[k]).norm();
      if (ratio < 0.25 || ratio > 4 || distance >= best) continue;
      best = distance;
      self.partner[k] = static_cast<int>(j);
    }
    if (self.partner[k] < 0) continue;
    // Far away the samples are sparse: a point aligns when it is within the spacing of the
    // scan lines there.
    const float range = (mine[k] - self.origin).norm();
    const float inlierDistance =
        std::max(0.15f, range * static_cast<float>(params.visibility.image_elevation_deg * M_PI / 180));
    self.motion[k] =
        registerCluster(*self.cloud, self.clusters[k], *other.cloud,
                        other.clusters[static_cast<std::size_t>(self.partner[k])], inlierDistance);
  }
}

// Cluster k of `self` and its partner chose each other.
bool mutualPartner(const FrameStages& self, const FrameStages& other, std::size_t k) {
  const int j = self.partner[k];
  return j >= 0 && other.partner[static_cast<std::size_t>(j)] == static_cast<int>(k);
}

// How the static background appears to move between the frames, from the mutually tracked
// clusters (most of a scene stands still): their median shift from A to B per horizontal axis,
// which an error of the B-to-A transform makes non-zero, and the median distance of their shifts
// from it, the noise a real motion must stand out of.
struct BackgroundMotion {
  Eigen::Vector2f shift = Eigen::Vector2f::Zero();
  double spread = 0;
};
BackgroundMotion backgroundMotion(const FrameStages& a, const FrameStages& b) {
  std::vector<Eigen::Vector2f> shifts;
  for (const auto* f : {&a, &b})
    for (std::size_t k = 0; k < f->clusters.size(); ++k)
      if (mutualPartner(*f, f == &a ? b : a, k))
        shifts.push_back(f->motion[k].translation.head<2>() * (f == &a ? 1.f : -1.f));
  BackgroundMotion m;
  if (shifts.empty()) return m;
  auto median = [](std::vector<float> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::vector<float> values(shifts.size());
  for (int d = 0; d < 2; ++d) {
    for (std::size_t i = 0; i < shifts.size(); ++i) values[i] = shifts[i][d];
    m.shift[d] = median(values);
  }
  for (std::size_t i = 0; i < shifts.size(); ++i) values[i] = (shifts[i] - m.shift).norm();
  m.spread = median(values);
  return m;
}

// The space a removed cluster hides from its sensor: its azimuths (widened by `lateral` metres),
// from its nearest point to `shadow_depth` behind its farthest, up to `shadow_above` over its
// top. Other parts of the same object that the clustering cut off are in there (a car's roof set
// back from its rear face, a truck's underside).
class Shadow {
 public:
  Shadow(const Cluster& c, const Cloud& cloud, const Eigen::Vector3f& origin, const DecisionParams& d,
         float lateral)
      : origin_(origin.head<2>()),
        lateral_(lateral),
        top_(c.max.z() + static_cast<float>(d.growth.shadow_above)) {
    azimuth_ = azimuthOf(c.centroid.head<2>() - origin_);
    for (int i : c.indices) {
      const Eigen::Vector2f p = cloud[static_cast<std::size_t>(i)].getVector3fMap().head<2>() - origin_;
      halfWidth_ = std::max(halfWidth_, std::abs(angleFromCentre(p)));
      nearest_ = std::min(nearest_, p.norm());
      farthest_ = std::max(farthest_, p.norm());
    }
    farthest_ += static_cast<float>(d.growth.shadow_depth);
    nearest_ -= lateral;
  }
  bool contains(const Eigen::Vector3f& point) const {
    if (point.z() > top_) return false;
    const Eigen::Vector2f p = point.head<2>() - origin_;
    const float range = p.norm();
    return range >= nearest_ && range <= farthest_ &&
           std::abs(angleFromCentre(p)) * range <= halfWidth_ * range + lateral_;
  }

 private:
  static float azimuthOf(const Eigen::Vector2f& p) { return std::atan2(p.y(), p.x()); }
  float angleFromCentre(const Eigen::Vector2f& p) const {
    return std::remainder(azimuthOf(p) - azimuth_, 2.0f * static_cast<float>(M_PI));
  }
  Eigen::Vector2f origin_;
  float lateral_, top_, azimuth_ = 0, halfWidth_ = 0, nearest_ = INFINITY, farthest_ = 0;
};

void markDynamic(Cluster& c, const Indices& points, FrameLabels& out) {
  for (int i : points) {
    out.labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(PointLabel::Dynamic);
    out.cluster[static_cast<std::size_t>(i)] = c.id;
  }
}

// A removed object goes whole. The kept clusters in its shadow go with it, then the ground points
// standing above the plane in its footprint or shadow (wheels, underside) and the noise points
// beside it or in its shadow.
void growDynamicClusters(std::vector<Cluster>& clusters, std::size_t first, const FrameStages& fs,
                         FrameLabels& out, const PipelineParams& params) {
  const float tolerance = static_cast<float>(params.cluster.tolerance);
  std::vector<std::optional<Shadow>> shadows(clusters.size() - first);
  auto shadowOf = [&](std::size_t k) -> const Shadow& {
    auto& shadow = shadows[k - first];
    if (!shadow) shadow.emplace(clusters[k], *fs.cloud, fs.origin, params.decision, tolerance);
    return *shadow;
  };
  std::vector<std::size_t> owners;
  for (std::size_t k = first; k < clusters.size(); ++k)
    if (clusters[k].dynamic) owners.push_back(k);
  for (std::size_t k = first; k < clusters.size(); ++k) {
    Cluster& c = clusters[k];
    if (c.dynamic) continue;
    for (std::size_t owner : owners) {
      if (clusters[owner].indices.size() <= c.indices.size()) continue;
      const Shadow& shadow = shadowOf(owner);
      const bool hidden = std::all_of(c.indices.begin(), c.indices.end(), [&](int i) {
        return shadow.contains((*fs.cloud)[static_cast<std::size_t>(i)].getVector3fMap());
      });
      if (!hidden) continue;
      c.dynamic = true;
      c.part_of = clusters[owner].id;
      c.reason =
          "in the shadow of removed cluster " + std::to_string(clusters[owner].id) + " (" + c.reason + ")";
      markDynamic(c, c.indices, out);
      break;
    }
  }

  const float minHeight = static_cast<float>(params.decision.growth.object_min_height);
  const auto noise = static_cast<std::uint8_t>(PointLabel::Noise);
  const auto ground = static_cast<std::uint8_t>(PointLabel::Ground);
  for (std::size_t k = first; k < clusters.size(); ++k) {
    Cluster& c = clusters[k];
    if (!c.dynamic) continue;
    const Shadow& shadow = shadowOf(k);
    const Indices& core = c.indices;
    std::vector<std::pair<int, PointLabel>> taken;
    for (int i : fs.ground.ground) {
      if (out.labels[static_cast<std::size_t>(i)] != ground) continue;  // another object took it
      const Eigen::Vector3f p = (*fs.cloud)[static_cast<std::size_t>(i)].getVector3fMap();
      const bool underneath =
          p.x() >= c.min.x() && p.y() >= c.min.y() && p.x() <= c.max.x() && p.y() <= c.max.y();
      if (!underneath) continue;
      float height = INFINITY;
      for (const auto& plane : fs.ground.planes)
        height = std::min(height, std::abs(plane.head<3>().dot(p) + plane[3]));
      if (height >= minHeight) taken.emplace_back(i, PointLabel::Ground);
    }
    const Eigen::Vector3f lo = c.min.array() - tolerance, hi = c.max.array() + tolerance;
    for (int i : fs.finite) {
      if (out.labels[static_cast<std::size_t>(i)] != noise) continue;
      const Eigen::Vector3f p = (*fs.cloud)[static_cast<std::size_t>(i)].getVector3fMap();
      if (shadow.contains(p)) {
        taken.emplace_back(i, PointLabel::Noise);
        continue;
      }
      if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
      const bool beside = std::any_of(core.begin(), core.end(), [&](int j) {
        return ((*fs.cloud)[static_cast<std::size_t>(j)].getVector3fMap() - p).squaredNorm() <=
               tolerance * tolerance;
      });
      if (beside) taken.emplace_back(i, PointLabel::Noise);
    }
    for (const auto& [i, before] : taken) {
      out.labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(PointLabel::Dynamic);
      out.cluster[static_cast<std::size_t>(i)] = c.id;
    }
    c.taken_along.insert(c.taken_along.end(), taken.begin(), taken.end());
    if (!taken.empty())
      c.reason += "; " + std::to_string(taken.size()) + " ground or stray points taken along";
  }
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

  stage(0, [&] {
    A.cloud = pair.a.cloud;
    A.origin = pair.a.sensor_origin;
    B.cloud = transformCloud(*pair.b.cloud, pair.b_to_a);
    B.origin = (pair.b_to_a * pair.b.sensor_origin.cast<double>().homogeneous()).head<3>().cast<float>();
    A.finite = finiteIndices(*A.cloud);
    B.finite = finiteIndices(*B.cloud);
    s.stats[0].points_a = A.finite.size();
    s.stats[0].points_b = B.finite.size();
  });
  stage(1, [&] {
    for (auto* f : {&A, &B}) f->outliers = removeOutliersFast(*f->cloud, f->finite, params.outliers);
    s.stats[1].points_a = A.outliers.inliers.size();
    s.stats[1].points_b = B.outliers.inliers.size();
  });
  stage(2, [&] {
    // The up axis of each frame in A's coordinates.
    const Eigen::Vector3f upB = (pair.b_to_a.topLeftCorner<3, 3>() * Eigen::Vector3d::UnitZ()).cast<float>();
    A.ground = removeGround(*A.cloud, A.outliers.inliers, params.ground, Eigen::Vector3f::UnitZ());
    B.ground = removeGround(*B.cloud, B.outliers.inliers, params.ground, upB);
    s.stats[2].points_a = A.ground.rest.size();
    s.stats[2].points_b = B.ground.rest.size();
  });
  stage(3, [&] {
    for (auto* f : {&A, &B}) f->clusters = extractClustersFast(*f->cloud, f->ground.rest, params.cluster);
    s.stats[3].points_a = A.clusters.size();
    s.stats[3].points_b = B.clusters.size();
  });
  stage(4, [&] {
    // Each frame's non-ground points against everything the other frame saw (ground included).
    const ChangeParams& c = params.change;
    const double maxShift = c.tracking.max_speed * gapSeconds(pair, c);
    // Each frame against the other: the two halves touch disjoint outputs, so they run side by side.
    auto judge = [&](FrameStages& self, const FrameStages& other) {
      self.evidence = c.visibility.enabled
                          ? visibilityChange(*self.cloud, self.ground.rest, *other.cloud,
                                             other.outliers.inliers, c, self.origin, other.origin)
                          : octreeChange(*self.cloud, self.ground.rest, *other.cloud, other.outliers.inliers,
                                         c, self.origin);
      trackClusters(self, other, maxShift, c);
    };
    auto judgeB = std::async(std::launch::async, [&] { judge(B, A); });
    judge(A, B);
    judgeB.get();
    auto vacated = [](const std::vector<Evidence>& e) {
      return static_cast<std::size_t>(std::count(e.begin(), e.end(), Evidence::Vacated));
    };
    s.stats[4].points_a = vacated(A.evidence);
    s.stats[4].points_b = vacated(B.evidence);
  });

  PipelineResult result;
  stage(5, [] {});  // timed below; the decision is cheap and always rebuilt into the result
  const double decisionMs = timed([&] {
    int nextId = 0;
    const double gap = gapSeconds(pair, params.change);
    const BackgroundMotion background = backgroundMotion(A, B);
    const bool transformOff = background.shift.norm() > params.change.visibility.match_tolerance / 2;
    result.background_shift = background.shift;
    for (int f = 0; f < 2; ++f) {
      const FrameStages& fs = s.frames[static_cast<std::size_t>(f)];
      const FrameStages& other = s.frames[static_cast<std::size_t>(1 - f)];
      FrameLabels& out = f == 0 ? result.a : result.b;
      const std::size_t n = f == 0 ? pair.a.size() : pair.b.size();
      out.labels.assign(n, static_cast<std::uint8_t>(PointLabel::Noise));
      out.cluster.assign(n, -1);
      // Working position of each non-ground point, to find its evidence.
      std::vector<int> restPos(n, -1);
      for (std::size_t k = 0; k < fs.ground.rest.size(); ++k)
        restPos[static_cast<std::size_t>(fs.ground.rest[k])] = static_cast<int>(k);
      for (int i : fs.ground.ground)
        out.labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(PointLabel::Ground);
      const int otherFirstId = f == 0 ? static_cast<int>(fs.clusters.size()) : 0;
      const std::size_t firstCluster = result.clusters.size();
      for (std::size_t k = 0; k < fs.clusters.size(); ++k) {
        const Indices& members = fs.clusters[k];
        Cluster c;
        c.id = nextId++;
        c.frame = f;
        c.indices = members;
        c.min = Eigen::Vector3f::Constant(INFINITY);
        c.max = Eigen::Vector3f::Constant(-INFINITY);
        for (int i : members) {
          const Eigen::Vector3f p = (*fs.cloud)[static_cast<std::size_t>(i)].getVector3fMap();
          c.centroid += p;
          c.min = c.min.cwiseMin(p);
          c.max = c.max.cwiseMax(p);
          switch (fs.evidence[static_cast<std::size_t>(restPos[static_cast<std::size_t>(i)])]) {
            case Evidence::Matched:
              ++c.judged;
              break;
            case Evidence::Vacated:
              ++c.judged, ++c.displaced;
              break;
            case Evidence::Occluded:
              ++c.occluded;
              break;
            case Evidence::Unobserved:
              ++c.unobserved;
              break;
            case Evidence::NotJudged:
              break;
          }
        }
        c.centroid /= static_cast<float>(members.size());
        c.range = (c.centroid - A.origin).norm();
        c.displaced_share = c.judged > 0 ? static_cast<double>(c.displaced) / c.judged : 0.0;
        c.observed_share = static_cast<double>(c.judged) / static_cast<double>(members.size());
        const auto percent = [](double share) {
          return std::to_string(static_cast<int>(std::lround(100 * share))) + "%";
        };
        const DecisionParams& d = params.decision;
        const ClusterMotion& motion = fs.motion[k];
        if (fs.partner[k] >= 0) {
          c.match = otherFirstId + fs.partner[k];
          c.displacement = f == 0 ? motion.translation : Eigen::Vector3f(-motion.translation);
          c.displacement.head<2>() -= background.shift;
          c.speed = c.displacement.head<2>().norm() / gap;
          c.aligned_share = motion.inlier_share;
          c.motion = c.speed < d.motion.stationary_speed ? MotionClass::Stationary
                     : c.speed < d.motion.fast_speed     ? MotionClass::SlowMoving
                                                         : MotionClass::FastMoving;
        }
        const Eigen::Vector2f shift = c.displacement.head<2>();
        const Eigen::Vector2f& normal = fs.faceNormal[k];
        const double across = std::abs(shift.dot(normal));
        const double along =
            std::sqrt(std::max(0.0, static_cast<double>(shift.squaredNorm()) - across * across));
        const bool thin = !normal.isZero();
        const double observableShift =
            !thin || (!fs.longFace[k] && along > params.change.visibility.match_tolerance) ? shift.norm()
                                                                                           : across;
        const double observableSpeed = observableShift / gap;
        // A face that moved across itself by more than the match tolerance left its old place,
        // so most of it cannot still be matched.
        const double matchedShare =
            static_cast<double>(c.judged - c.displaced) / static_cast<double>(members.size());
        const bool faceLeft =
            !fs.longFace[k] ||
            std::abs((shift + background.shift).dot(normal)) <= params.change.visibility.match_tolerance ||
            matchedShare <= 1 - d.evidence.vacated_share;
        // A shift below the spacing of the sensor's samples at that range is not measurable.
        // A cluster only a scan line or two tall is a slice whose place on the object changes with
        // the viewpoint: its shift is not measurable below the spacing of the lines either.
        const double lineSpacing = c.range * params.change.visibility.image_elevation_deg * M_PI / 180;
        const double sampleSpacing =
            std::max(c.range * params.change.visibility.image_azimuth_deg * M_PI / 180,
                     c.max.z() - c.min.z() < 2 * lineSpacing ? lineSpacing : 0.0);
        // Moving farther than the match tolerance leaves some observed point vacated; a cluster
        // mostly observed with none is in place and its registration slid.
        // (The evidence was taken through the B-to-A transform, so the shift to test is the
        // registered one, background included.)
        const Eigen::Vector2f registeredShift = shift + background.shift;
        const bool contradicted = registeredShift.norm() > params.change.visibility.match_tolerance &&
                                  2 * static_cast<std::size_t>(c.judged) > members.size() && c.displaced == 0;
        // Registered both ways, a real motion comes out the same, reversed; a fit to noise does not.
        const bool consistent =
            mutualPartner(fs, other, k) &&
            (motion.translation + other.motion[static_cast<std::size_t>(fs.partner[k])].translation)
                    .head<2>()
                    .norm() <= 0.5 * motion.translation.head<2>().norm();
        // A registration may miss the background's shift (an object sliding along itself), so a
        // real motion must also stand out of that shift itself.
        const double minShift = std::max({d.motion.noise_factor * background.spread, sampleSpacing,
                                          2 * static_cast<double>(background.shift.norm())});
        const bool registered = consistent && motion.inlier_share >= d.motion.min_aligned_share;
        // Shifted as the static background did: what an error of the B-to-A transform does.
        const bool withBackground =
            registered && shift.norm() < std::max(d.motion.moving_speed * gap, minShift);
        const bool trackedMoving = !contradicted && d.motion.enabled && registered &&
                                   observableSpeed >= d.motion.moving_speed && observableShift >= minShift &&
                                   faceLeft;
        if (static_cast<int>(members.size()) < d.evidence.min_cluster_points) {
          c.reason = "too small to judge";
        } else if (trackedMoving) {
          c.dynamic = true;
          c.reason = "tracked moving at " + std::to_string(observableSpeed).substr(0, 4) + " m/s" +
                     (observableShift < shift.norm() ? " across its face" : "") + " (" +
                     percent(motion.inlier_share) + " of points aligned)";
        } else if (c.judged == 0 || c.observed_share < d.evidence.min_observed_share) {
          c.reason = "not enough observed by the other frame (" + percent(c.observed_share) + " < " +
                     percent(d.evidence.min_observed_share) + "; " + std::to_string(c.occluded) +
                     " occluded, " + std::to_string(c.unobserved) + " unobserved)";
        } else if (c.displaced_share >= d.evidence.vacated_share && transformOff && withBackground) {
          c.reason =
              "vacated " + percent(c.displaced_share) +
              " of observed points, but moved as the static background did (the B-to-A transform's error)";
        } else if (c.displaced_share >= d.evidence.vacated_share) {
          c.dynamic = true;
          c.reason = "vacated " + percent(c.displaced_share) +
                     " of observed points >= " + percent(d.evidence.vacated_share);
        } else {
          c.reason = "vacated " + percent(c.displaced_share) + " of observed points < " +
                     percent(d.evidence.vacated_share);
        }
        const auto label = static_cast<std::uint8_t>(c.dynamic ? PointLabel::Dynamic : PointLabel::Static);
        for (int i : members) {
          out.labels[static_cast<std::size_t>(i)] = label;
          out.cluster[static_cast<std::size_t>(i)] = c.id;
        }
        result.clusters.push_back(std::move(c));
      }
      if (params.decision.growth.enabled) growDynamicClusters(result.clusters, firstCluster, fs, out, params);
    }
  });
  s.stats[5].name = kStages[5];
  s.stats[5].ms = decisionMs;
  s.stats[5].points_a = result.count(result.a, PointLabel::Dynamic);
  s.stats[5].points_b = result.count(result.b, PointLabel::Dynamic);
  if (s.recomputed.empty() || s.recomputed.back() != kStages[5]) s.recomputed.push_back(kStages[5]);

  result.stages = s.stats;
  result.b_to_a = pair.b_to_a;
  result.b_in_a = B.cloud;
  result.warnings = pair.warnings;
  if (result.background_shift.norm() > params.change.visibility.match_tolerance / 2)  // as transformOff above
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
