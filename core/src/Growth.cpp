#include "dor/core/Growth.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <optional>
#include <unordered_map>

#include "dor/core/CellKey.hpp"
#include "dor/core/PointIndex.hpp"

namespace dor {

void describePoints(Cluster& c, const Cloud& cloud, const std::vector<Evidence>& evidenceOf) {
  c.centroid = Eigen::Vector3f::Zero();
  c.min = Eigen::Vector3f::Constant(INFINITY);
  c.max = Eigen::Vector3f::Constant(-INFINITY);
  c.observed = c.vacated = c.occluded = c.unobserved = 0;
  for (int i : c.indices) {
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
    c.centroid += p;
    c.min = c.min.cwiseMin(p);
    c.max = c.max.cwiseMax(p);
    switch (evidenceOf[static_cast<std::size_t>(i)]) {
      case Evidence::Matched:
        ++c.observed;
        break;
      case Evidence::Vacated:
        ++c.observed, ++c.vacated;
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
  c.centroid /= static_cast<float>(c.indices.size());
  c.vacated_share = c.observed > 0 ? static_cast<double>(c.vacated) / c.observed : 0.0;
  c.observed_share = static_cast<double>(c.observed) / static_cast<double>(c.indices.size());
}

const Cue* findCue(const Cluster& c, const std::string& name) {
  const auto cue = std::find_if(c.cues.begin(), c.cues.end(), [&](const Cue& q) { return q.name == name; });
  return cue == c.cues.end() ? nullptr : &*cue;
}

namespace {

// The space a removed cluster hides from its sensor: its azimuths (widened by `lateral` metres),
// from its nearest point to `shadow_depth` behind its farthest, up to `shadow_above` over its
// top. Other parts of the same object that the clustering cut off are in there (a car's roof set
// back from its rear face, a truck's underside).
class Shadow {
 public:
  Shadow(const Cluster& c, const Cloud& cloud, const Eigen::Vector3f& origin, const GrowthParams& d,
         float lateral)
      : origin_(origin.head<2>()), lateral_(lateral), top_(c.max.z() + static_cast<float>(d.shadow_above)) {
    azimuth_ = azimuthOf(c.centroid.head<2>() - origin_);
    for (int i : c.indices) {
      const Eigen::Vector2f p = cloud[static_cast<std::size_t>(i)].getVector3fMap().head<2>() - origin_;
      halfWidth_ = std::max(halfWidth_, std::abs(angleFromCentre(p)));
      nearest_ = std::min(nearest_, p.norm());
      farthest_ = std::max(farthest_, p.norm());
    }
    farthest_ += static_cast<float>(d.shadow_depth);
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

// Its registration found it in place, and could have seen it move: a slice of one or two scan
// lines looks still on a surface moving under it (the lines stay where the beams are).
bool heldInPlace(const Cluster& c, const GrowthFrame& fs) {
  const auto sensor = static_cast<std::size_t>(fs.sensors.dominant(c.indices));
  const double lineSpacing =
      fs.resolution[sensor].lineSpacingAt(Eigen::Vector3f(c.centroid - fs.sensors.origins[sensor]));
  if (c.max.z() - c.min.z() < 2 * lineSpacing) return false;
  const Cue* motion = findCue(c, "motion");
  return motion && motion->score() < 0;
}

// Its registration's shift, from its own frame's time to the other's: the displacement, which
// leaves out the background's shift, with it.
Eigen::Vector3f registeredShift(const Cluster& c, const Eigen::Vector2f& backgroundShift) {
  Eigen::Vector3f shift = c.displacement;
  shift.head<2>() += backgroundShift;
  return c.frame == 1 ? Eigen::Vector3f(-shift) : shift;
}

void markDynamic(Cluster& c, const Indices& points, FrameLabels& out) {
  for (int i : points) {
    out.labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(PointLabel::Dynamic);
    out.cluster[static_cast<std::size_t>(i)] = c.id;
  }
}

}  // namespace

void growDynamicClusters(std::vector<Cluster>& clusters, std::size_t first, std::size_t last,
                         const GrowthFrame& fs, FrameLabels& out, float tolerance,
                         const GrowthParams& params) {
  // Per cluster and sensor, built when first asked for.
  const std::size_t sensors = fs.sensors.count();
  std::vector<std::optional<Shadow>> shadows((last - first) * sensors);
  auto shadowOf = [&](std::size_t k, int sensor) -> const Shadow& {
    auto& shadow = shadows[(k - first) * sensors + static_cast<std::size_t>(sensor)];
    if (!shadow)
      shadow.emplace(clusters[k], fs.cloud, fs.sensors.origins[static_cast<std::size_t>(sensor)], params,
                     tolerance);
    return *shadow;
  };
  auto inShadow = [&](std::size_t k, int i) {
    return shadowOf(k, fs.sensors.sensorOf(i))
        .contains(fs.cloud[static_cast<std::size_t>(i)].getVector3fMap());
  };
  std::vector<std::size_t> owners;
  for (std::size_t k = first; k < last; ++k)
    if (clusters[k].dynamic) owners.push_back(k);
  for (std::size_t k = first; k < last; ++k) {
    Cluster& c = clusters[k];
    if (c.dynamic) continue;
    // Registered in place itself, it is an object of its own behind a removed one (a parked car
    // behind a passing truck), and one as large as a removed one may be; either is a part of it
    // when its motion, one the decision weighed, carries it onto the other frame's points better
    // than staying put does. The first removed cluster hiding it that takes it has it.
    const bool held = heldInPlace(c, fs);
    std::string refused;  // why the first removed cluster hiding it did not take it
    double still = -1;    // share of its points on the other frame's in place, once asked
    for (std::size_t owner : owners) {
      const Cluster& o = clusters[owner];
      const bool hidden =
          std::all_of(c.indices.begin(), c.indices.end(), [&](int i) { return inShadow(owner, i); });
      if (!hidden) continue;
      const std::string notPart =
          "; in the shadow of removed cluster " + std::to_string(o.id) +
          " but not part of it: " + (held ? "its own registration holds it in place" : "as large as it");
      std::string carried;
      if (held || c.indices.size() >= o.indices.size()) {
        if (!motionWeighed(o)) {
          if (refused.empty()) refused = notPart;
          continue;
        }
        if (still < 0)
          still = alignedShare(fs.cloud, c.indices, fs.other, Eigen::Vector3f::Zero(), fs.match_tolerance);
        const double moved = alignedShare(fs.cloud, c.indices, fs.other,
                                          registeredShift(o, fs.background_shift), fs.match_tolerance);
        char shares[128];
        std::snprintf(shares, sizeof shares,
                      "%.0f%% of its points on the other frame's moved with it, %.0f%% in place", 100 * moved,
                      100 * still);
        if (moved - still < fs.min_gain) {
          if (refused.empty()) refused = notPart + ", and its motion does not carry it (" + shares + ")";
          continue;
        }
        carried = std::string(", carried by its motion (") + shares + ")";
      }
      c.dynamic = true;
      c.part_of = o.id;
      c.rule = "in the shadow of a removed cluster";
      c.reason = "removed: in the shadow of removed cluster " + std::to_string(o.id) +
                 ", part of the same object" + carried + " (its own evidence: " + c.reason + ")";
      markDynamic(c, c.indices, out);
      break;
    }
    if (!c.dynamic) c.reason += refused;
  }

  const float minHeight = static_cast<float>(params.object_min_height);
  const auto noise = static_cast<std::uint8_t>(PointLabel::Noise);
  const auto ground = static_cast<std::uint8_t>(PointLabel::Ground);
  for (std::size_t k = first; k < last; ++k) {
    Cluster& c = clusters[k];
    if (!c.dynamic) continue;
    const Indices& core = c.indices;
    std::vector<std::pair<int, PointLabel>> taken;
    for (int i : fs.ground) {
      if (out.labels[static_cast<std::size_t>(i)] != ground) continue;  // another object took it
      const Eigen::Vector3f p = fs.cloud[static_cast<std::size_t>(i)].getVector3fMap();
      const bool underneath =
          p.x() >= c.min.x() && p.y() >= c.min.y() && p.x() <= c.max.x() && p.y() <= c.max.y();
      if (!underneath) continue;
      float height = INFINITY;
      for (const auto& plane : fs.planes)
        height = std::min(height, std::abs(plane.head<3>().dot(p) + plane[3]));
      if (height >= minHeight) taken.emplace_back(i, PointLabel::Ground);
    }
    const Eigen::Vector3f lo = c.min.array() - tolerance, hi = c.max.array() + tolerance;
    for (int i : fs.finite) {
      if (out.labels[static_cast<std::size_t>(i)] != noise) continue;
      const Eigen::Vector3f p = fs.cloud[static_cast<std::size_t>(i)].getVector3fMap();
      if (inShadow(k, i)) {
        taken.emplace_back(i, PointLabel::Noise);
        continue;
      }
      if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
      const bool beside = std::any_of(core.begin(), core.end(), [&](int j) {
        return (fs.cloud[static_cast<std::size_t>(j)].getVector3fMap() - p).squaredNorm() <=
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

bool motionWeighed(const Cluster& c) {
  const Cue* motion = findCue(c, "motion");
  return motion && motion->weight > 0;
}

bool seenMoving(const Cluster& c) {
  const Cue *motion = findCue(c, "motion"), *swept = findCue(c, "swept"), *vacated = findCue(c, "vacated");
  return c.dynamic && !c.ambiguous && motion && motion->vote > 0 &&
         ((swept && swept->score() > 0) || (vacated && vacated->score() > 0));
}

bool showsItsMatch(const Cluster& c, const DecisionParams& params) {
  return seenMoving(c) && c.part_of < 0 && c.match >= 0 && c.aligned_share >= params.motion.min_aligned_share;
}

void removeWhereMoversWere(std::vector<Cluster>& clusters, FrameLabels& a, FrameLabels& b,
                           const DecisionParams& params, const StayedPoints& stayed, double transformError,
                           double matchTolerance) {
  std::vector<int> movers;  // decided before any match is changed
  for (const Cluster& c : clusters)
    if (showsItsMatch(c, params)) movers.push_back(c.id);
  for (int id : movers) {
    const Cluster& mover = clusters[static_cast<std::size_t>(id)];
    Cluster& match = clusters[static_cast<std::size_t>(mover.match)];
    if (match.dynamic) continue;
    // It was tracked too, its own registration does not hold it in place, and the other frame did
    // not see its points stay: matched by something it kept.
    const Cue* own = findCue(match, "motion");
    if (!own || own->score() < -params.ambiguity) continue;
    ClusterEvidence seen;
    seen.points = static_cast<int>(match.indices.size());
    seen.vacated = match.vacated;
    seen.observed = match.vacated + (match.observed > match.vacated ? stayed(match) : 0);
    seen.occluded = match.occluded;
    seen.unobserved = match.unobserved;
    seen.transform_error = transformError;
    seen.match_tolerance = matchTolerance;
    const Cue vacated = vacatedCue(seen, params.evidence, own->vote > 0 && own->weight > 0);
    if (vacated.score() < -params.ambiguity) continue;
    match.dynamic = true;
    match.rule = "where a mover of the other frame is";
    match.reason = "removed: where cluster " + std::to_string(mover.id) +
                   " of the other frame, removed as moving, registered onto it (" +
                   std::to_string(static_cast<int>(std::lround(100 * mover.aligned_share))) +
                   "% aligned; counting what the other frame kept, " + vacated.text +
                   "); its own evidence: " + match.reason;
    markDynamic(match, match.indices, match.frame == 0 ? a : b);
  }
}

void cutOutMovers(std::vector<Cluster>& clusters, FrameLabels& a, FrameLabels& b,
                  const FootprintFrame& frameA, const FootprintFrame& frameB, const DecisionParams& params,
                  const Eigen::Vector2f& backgroundShift, const Eigen::Vector3f& origin, float distance,
                  float connect, std::size_t minPoints) {
  const std::size_t before = clusters.size();
  for (std::size_t m = 0; m < before; ++m) {
    const Cluster& mover = clusters[m];
    if (!showsItsMatch(mover, params)) continue;
    const Cluster& match = clusters[static_cast<std::size_t>(mover.match)];
    if (match.dynamic) continue;
    const FootprintFrame& self = mover.frame == 0 ? frameA : frameB;
    const FootprintFrame& there = mover.frame == 0 ? frameB : frameA;
    const Eigen::Vector3f shift = registeredShift(mover, backgroundShift);
    const PointIndex mine(self.cloud, mover.indices);
    // Seeded where its points, carried, lie (each vacated point carried back onto them), grown
    // through the vacated points within `connect` of one another: a registration onto a cluster
    // holding more than the mover is off by a fraction. Of the points the other frame could not
    // see (a mover coming towards the sensor hides its own place), those it carries onto the
    // mover are taken too when the decision weighed its motion: only a mutual, consistent
    // registration speaks for points that nothing saw.
    const bool weighed = motionWeighed(mover);
    Indices vacated, hidden;
    for (int i : match.indices) {
      const Evidence e = there.evidence[static_cast<std::size_t>(i)];
      if (e == Evidence::Vacated) vacated.push_back(i);
      if (weighed && (e == Evidence::Occluded || e == Evidence::Unobserved)) hidden.push_back(i);
    }
    const auto at = [&](int i) { return there.cloud[static_cast<std::size_t>(i)].getVector3fMap(); };
    const auto carriedOntoMover = [&](int i) {
      return mine.nearestWithin(at(i) - shift, distance).index >= 0;
    };
    std::vector<char> taken(vacated.size(), 0);
    std::vector<std::size_t> front;
    for (std::size_t k = 0; k < vacated.size(); ++k)
      if (carriedOntoMover(vacated[k])) taken[k] = 1, front.push_back(k);
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;  // of `connect`, across the ground
    if (connect > 0)
      for (std::size_t k = 0; k < vacated.size(); ++k)
        cells[cellKey(at(vacated[k]).x(), at(vacated[k]).y(), connect)].push_back(k);
    while (!front.empty() && connect > 0) {
      const Eigen::Vector3f p = at(vacated[front.back()]);
      front.pop_back();
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          const auto cell = cells.find(cellKey(p.x() + dx * connect, p.y() + dy * connect, connect));
          if (cell == cells.end()) continue;
          for (std::size_t k : cell->second)
            if (!taken[k] && (at(vacated[k]) - p).squaredNorm() <= connect * connect)
              taken[k] = 1, front.push_back(k);
        }
    }
    Indices cut;
    for (std::size_t k = 0; k < vacated.size(); ++k)
      if (taken[k]) cut.push_back(vacated[k]);
    const std::size_t seenThrough = cut.size();
    std::copy_if(hidden.begin(), hidden.end(), std::back_inserter(cut), carriedOntoMover);
    std::sort(cut.begin(), cut.end());
    if (cut.size() < minPoints || cut.size() == match.indices.size()) continue;
    Cluster part;
    part.id = static_cast<int>(clusters.size());
    part.frame = match.frame;
    part.indices = cut;
    describePoints(part, there.cloud, there.evidence);
    part.range = (part.centroid - origin).norm();
    part.match = mover.id;
    part.displacement = mover.displacement;
    part.speed = mover.speed;
    part.motion = mover.motion;
    part.dynamic = true;
    part.rule = "the place a mover left";
    char why[200];
    std::snprintf(why, sizeof why,
                  "removed: cut out of cluster %d, where cluster %d of the other frame, removed as moving "
                  "(%.1f m/s), was at this frame's time: %zu points the other frame saw through",
                  match.id, mover.id, mover.speed, seenThrough);
    part.reason = why;
    if (cut.size() > seenThrough)
      part.reason += ", " + std::to_string(cut.size() - seenThrough) +
                     " it could not see that the mover's motion carries onto it";
    Cluster& rest = clusters[static_cast<std::size_t>(mover.match)];
    std::vector<char> isCut(there.evidence.size(), 0);
    for (int i : cut) isCut[static_cast<std::size_t>(i)] = 1;
    rest.indices.erase(std::remove_if(rest.indices.begin(), rest.indices.end(),
                                      [&](int i) { return isCut[static_cast<std::size_t>(i)] != 0; }),
                       rest.indices.end());
    describePoints(rest, there.cloud, there.evidence);
    rest.range = (rest.centroid - origin).norm();
    rest.reason += "; " + std::to_string(cut.size()) + " points cut out as cluster " +
                   std::to_string(part.id) + ", where cluster " + std::to_string(mover.id) +
                   " of the other frame was";
    markDynamic(part, part.indices, part.frame == 0 ? a : b);
    clusters.push_back(std::move(part));
  }
}

}  // namespace dor
