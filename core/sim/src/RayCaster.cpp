#include "dor/sim/RayCaster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dor/sim/Labels.hpp"

namespace dor::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kAnglePad = 1e-6;  // rad, keeps bucketing conservative against rounding

double wrapPi(double a) {
  while (a > M_PI) a -= kTwoPi;
  while (a <= -M_PI) a += kTwoPi;
  return a;
}

// Lines of the street generator's road layout (street frame, m): a solid centre line, dashed
// lane dividers at +-3.5 and solid parking-lane lines at +-7.
bool onLaneMarking(const Eigen::Vector3d& p) {
  const double y = std::abs(p.y());
  if (y < 0.08) return true;
  if (std::abs(y - 7.0) < 0.075) return true;
  if (std::abs(y - 3.5) < 0.075) {
    const double phase = p.x() - 9.0 * std::floor(p.x() / 9.0);
    return phase < 3.0;
  }
  return false;
}

}  // namespace

RayCaster::RayCaster(std::vector<WorldPart> parts, const Eigen::Vector3d& origin, int azimuth_bins)
    : parts_(std::move(parts)),
      origin_(origin),
      bins_(static_cast<std::size_t>(std::max(1, azimuth_bins))),
      bin_width_(kTwoPi / static_cast<double>(std::max(1, azimuth_bins))) {
  const int n_bins = static_cast<int>(bins_.size());
  for (int i = 0; i < static_cast<int>(parts_.size()); ++i) {
    const Aabb& box = parts_[i].box;
    if (box.infinite) {
      unbounded_.push_back(i);
      continue;
    }
    const Eigen::Vector3d lo = box.lo - origin_, hi = box.hi - origin_;
    const double dx = std::max({lo.x(), -hi.x(), 0.0}), dy = std::max({lo.y(), -hi.y(), 0.0});
    const double dz = std::max({lo.z(), -hi.z(), 0.0});
    const double h_min = std::hypot(dx, dy);
    const double h_max = std::hypot(std::max(std::abs(lo.x()), std::abs(hi.x())),
                                    std::max(std::abs(lo.y()), std::abs(hi.y())));
    Candidate c;
    c.distance = std::sqrt(h_min * h_min + dz * dz);
    c.elevation_hi = std::atan2(hi.z(), hi.z() > 0 ? h_min : h_max) + kAnglePad;
    c.elevation_lo = std::atan2(lo.z(), lo.z() < 0 ? h_min : h_max) - kAnglePad;
    c.part = i;

    int first = 0, last = n_bins - 1;
    if (h_min > 0.0) {
      // Outside the footprint: the azimuth span (< pi) is bounded by the footprint corners.
      const double centre = std::atan2(0.5 * (lo.y() + hi.y()), 0.5 * (lo.x() + hi.x()));
      double span_lo = kInf, span_hi = -kInf;
      for (const double x : {lo.x(), hi.x()}) {
        for (const double y : {lo.y(), hi.y()}) {
          const double d = wrapPi(std::atan2(y, x) - centre);
          span_lo = std::min(span_lo, d);
          span_hi = std::max(span_hi, d);
        }
      }
      first = static_cast<int>(std::floor((centre + span_lo - kAnglePad) / bin_width_));
      last = static_cast<int>(std::floor((centre + span_hi + kAnglePad) / bin_width_));
    }
    for (int b = first; b <= last; ++b)
      bins_[static_cast<std::size_t>(((b % n_bins) + n_bins) % n_bins)].push_back(c);
  }
  for (auto& bin : bins_)
    std::sort(bin.begin(), bin.end(), [](const Candidate& a, const Candidate& b) {
      return a.distance < b.distance || (a.distance == b.distance && a.part < b.part);
    });
}

std::optional<Hit> RayCaster::cast(const Eigen::Vector3d& dir) const {
  double best = kInf;
  int best_part = -1;
  Eigen::Vector3d best_normal, normal;
  for (const int i : unbounded_) {
    const double t = intersect(parts_[i].primitive, origin_, dir, &normal);
    if (t < best) best = t, best_part = i, best_normal = normal;
  }
  double azimuth = std::atan2(dir.y(), dir.x());
  if (azimuth < 0) azimuth += kTwoPi;
  const auto b = std::min(bins_.size() - 1, static_cast<std::size_t>(azimuth / bin_width_));
  const double elevation = std::asin(std::clamp(dir.z(), -1.0, 1.0));
  for (const auto& c : bins_[b]) {
    if (c.distance >= best) break;
    if (elevation < c.elevation_lo || elevation > c.elevation_hi) continue;
    const double t = intersect(parts_[c.part].primitive, origin_, dir, &normal);
    if (t < best || (t == best && c.part < best_part)) best = t, best_part = c.part, best_normal = normal;
  }
  if (best_part < 0) return std::nullopt;
  return finish(best_part, best, dir, best_normal);
}

std::optional<Hit> RayCaster::castBruteForce(const Eigen::Vector3d& dir) const {
  double best = kInf;
  int best_part = -1;
  Eigen::Vector3d best_normal, normal;
  for (int i = 0; i < static_cast<int>(parts_.size()); ++i) {
    const double t = intersect(parts_[i].primitive, origin_, dir, &normal);
    if (t < best) best = t, best_part = i, best_normal = normal;
  }
  if (best_part < 0) return std::nullopt;
  return finish(best_part, best, dir, best_normal);
}

std::optional<Hit> RayCaster::finish(int part, double range, const Eigen::Vector3d& dir,
                                     const Eigen::Vector3d& normal) const {
  const WorldPart& w = parts_[part];
  Hit hit;
  hit.range = range;
  hit.point = origin_ + range * dir;
  hit.normal = normal;
  hit.label = w.label;
  hit.reflectivity = w.reflectivity;
  hit.part = part;
  if (w.pattern == Pattern::LaneMarkings && onLaneMarking(w.primitive.pose.inverse() * hit.point)) {
    hit.label = label::pack(label::kLaneMarking, 0);
    hit.reflectivity = 0.75f;
  }
  return hit;
}

}  // namespace dor::sim
