#include "dor/core/ScanResolution.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace dor {
namespace {

constexpr double kDeg = M_PI / 180;
constexpr float kMinRange = 5;  // m: nearer, the lasers' own offsets blur the beams' elevations

struct Ray {
  double elevation, azimuth;
};

// Sorts `rays` as std::sort with "by key, then by less" would (rays equal under both may come in
// another order): a counting sort by the integer key, then small sorts within each key. The keys
// here are floors of angles over a step, so there are few of them and each holds few rays.
template <typename Key, typename Less>
void sortByKey(std::vector<Ray>& rays, const Key& key, const Less& less) {
  if (rays.empty()) return;
  std::vector<std::int64_t> keys(rays.size());
  for (std::size_t k = 0; k < rays.size(); ++k) keys[k] = static_cast<std::int64_t>(key(rays[k]));
  const auto [lo, hi] = std::minmax_element(keys.begin(), keys.end());
  const std::int64_t first = *lo;
  std::vector<std::size_t> start(static_cast<std::size_t>(*hi - first) + 2, 0);
  for (const std::int64_t k : keys) ++start[static_cast<std::size_t>(k - first) + 1];
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  std::vector<Ray> sorted(rays.size());
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < rays.size(); ++k)
    sorted[next[static_cast<std::size_t>(keys[k] - first)]++] = rays[k];
  for (std::size_t b = 0; b + 1 < start.size(); ++b)
    std::sort(sorted.begin() + static_cast<std::ptrdiff_t>(start[b]),
              sorted.begin() + static_cast<std::ptrdiff_t>(start[b + 1]), less);
  rays.swap(sorted);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

double ScanResolution::lineSpacingAt(double elevation) const {
  if (beams.size() < 2) return elevation_rad;
  const auto above = std::lower_bound(beams.begin(), beams.end(), elevation);
  if (above == beams.begin()) return beams[1] - beams[0];
  if (above == beams.end()) return beams.back() - beams[beams.size() - 2];
  return *above - *(above - 1);
}

ScanResolution estimateResolution(const Cloud& cloud, const Indices& indices, const Eigen::Vector3f& origin) {
  std::vector<Ray> rays;
  rays.reserve(indices.size());
  for (int i : indices) {
    const Eigen::Vector3f d = cloud[static_cast<std::size_t>(i)].getVector3fMap() - origin;
    const float horizontal = std::hypot(d.x(), d.y());
    if (horizontal < kMinRange) continue;
    rays.push_back({std::atan2(static_cast<double>(d.z()), horizontal), std::atan2(d.y(), d.x())});
  }
  ScanResolution fallback;
  fallback.source = "default (too few points to estimate)";
  if (rays.size() < 1000) return fallback;

  // Azimuth step: along a thin band of elevation (one beam, or part of one where the lasers'
  // offsets blur it), neighbouring points are one or more steps apart; dropouts only add larger
  // gaps, so the lower quartile of the gaps is the step.
  const double band = 0.02 * kDeg;
  const auto bandOf = [&](const Ray& a) { return std::floor(a.elevation / band); };
  sortByKey(rays, bandOf, [](const Ray& a, const Ray& b) { return a.azimuth < b.azimuth; });
  std::vector<double> gaps;
  for (std::size_t k = 1; k < rays.size(); ++k)
    if (std::floor(rays[k].elevation / band) == std::floor(rays[k - 1].elevation / band))
      if (const double d = rays[k].azimuth - rays[k - 1].azimuth; d > 0.01 * kDeg && d < 2 * kDeg)
        gaps.push_back(d);
  if (gaps.size() < 500) return fallback;
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 4), gaps.end());
  ScanResolution r;
  r.azimuth_rad = gaps[gaps.size() / 4];

  // Beam spacing: within one column of that width, neighbouring points are neighbouring beams.
  const auto byElevation = [](const Ray& a, const Ray& b) { return a.elevation < b.elevation; };
  sortByKey(
      rays, [&](const Ray& a) { return std::floor(a.azimuth / r.azimuth_rad); }, byElevation);
  gaps.clear();
  for (std::size_t k = 1; k < rays.size(); ++k)
    if (std::floor(rays[k].azimuth / r.azimuth_rad) == std::floor(rays[k - 1].azimuth / r.azimuth_rad))
      if (const double d = rays[k].elevation - rays[k - 1].elevation; d > 0.08 * kDeg && d < 6 * kDeg)
        gaps.push_back(d);
  if (gaps.size() < 500) return fallback;
  r.elevation_rad = median(gaps);

  // The beam table, where the beams are sharp (each within 0.1 degrees): runs of elevations
  // without a gap of 0.04 degrees.
  sortByKey(rays, bandOf, byElevation);
  const std::size_t minPoints = std::max<std::size_t>(50, rays.size() / 1000);
  std::size_t inBeams = 0;
  for (std::size_t begin = 0; begin < rays.size();) {
    std::size_t end = begin + 1;
    while (end < rays.size() && rays[end].elevation - rays[end - 1].elevation <= 0.04 * kDeg) ++end;
    if (end - begin >= minPoints && rays[end - 1].elevation - rays[begin].elevation <= 0.1 * kDeg) {
      r.beams.push_back(rays[begin + (end - begin) / 2].elevation);
      inBeams += end - begin;
    }
    begin = end;
  }
  // Most points in sharp beams, or the blur would leave beams out of the table.
  if (inBeams < rays.size() * 9 / 10) r.beams.clear();
  r.source = "estimated from the data";
  return r;
}

ScanResolution resolutionFor(const ScanResolution& estimate, const VisibilityParams& params) {
  ScanResolution r = estimate;
  if (params.image_azimuth_deg > 0) {
    r.azimuth_rad = params.image_azimuth_deg * kDeg;
    r.source = "parameters";
  }
  if (params.image_elevation_deg > 0) {
    r.elevation_rad = params.image_elevation_deg * kDeg;
    r.beams.clear();
    r.source = "parameters";
  }
  return r;
}

std::vector<Indices> joinAcrossScanLines(const Cloud& cloud, const std::vector<Indices>& pieces,
                                         const FrameSensors& sensors,
                                         const std::vector<ScanResolution>& resolutions, double gap) {
  // Every point's place in its sensor's scan, as one sortable key: sensor, line, column.
  constexpr int kLineOffset = 1 << 15;
  auto keyOf = [](int sensor, int line, int col) {
    return (static_cast<std::uint64_t>(sensor) << 48) |
           (static_cast<std::uint64_t>(line + kLineOffset) << 24) | static_cast<std::uint64_t>(col);
  };
  std::vector<int> columns(resolutions.size());
  for (std::size_t k = 0; k < resolutions.size(); ++k)
    columns[k] = static_cast<int>(std::ceil(2 * M_PI / resolutions[k].azimuth_rad));
  std::vector<std::pair<std::uint64_t, int>> placed;  // key, point
  std::vector<int> pieceOf(cloud.size(), -1);
  for (std::size_t k = 0; k < pieces.size(); ++k)
    for (int i : pieces[k]) {
      pieceOf[static_cast<std::size_t>(i)] = static_cast<int>(k);
      const int sensor = sensors.sensorOf(i);
      const ScanResolution& r = resolutions[static_cast<std::size_t>(sensor)];
      const Eigen::Vector3f d = cloud[static_cast<std::size_t>(i)].getVector3fMap() - sensors.originOf(i);
      const double horizontal = std::hypot(d.x(), d.y());
      if (!(horizontal > 0)) continue;
      const double elevation = std::atan2(static_cast<double>(d.z()), horizontal);
      int line;
      if (r.beams.size() >= 2) {
        const auto above = std::lower_bound(r.beams.begin(), r.beams.end(), elevation);
        line = static_cast<int>(above - r.beams.begin());
        if (above == r.beams.end() ||
            (above != r.beams.begin() && elevation - *(above - 1) < *above - elevation))
          --line;
      } else {
        line = static_cast<int>(std::lround(elevation / r.elevation_rad));
      }
      const int cols = columns[static_cast<std::size_t>(sensor)];
      const int col =
          std::clamp(static_cast<int>((std::atan2(d.y(), d.x()) + M_PI) / r.azimuth_rad), 0, cols - 1);
      placed.push_back({keyOf(sensor, line, col), i});
    }
  std::sort(placed.begin(), placed.end());

  std::vector<int> root(pieces.size());
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](int k) {
    while (root[static_cast<std::size_t>(k)] != k)
      k = root[static_cast<std::size_t>(k)] =
          root[static_cast<std::size_t>(root[static_cast<std::size_t>(k)])];
    return k;
  };
  const auto gap2 = static_cast<float>(gap * gap);
  for (const auto& [key, i] : placed) {
    const int sensor = static_cast<int>(key >> 48);
    const int line = static_cast<int>((key >> 24) & 0xFFFFFF) - kLineOffset;
    const int col = static_cast<int>(key & 0xFFFFFF);
    const int cols = columns[static_cast<std::size_t>(sensor)];
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
    const ScanResolution& r = resolutions[static_cast<std::size_t>(sensor)];
    const double reach =
        std::max(gap, 1.5 * r.elevation_rad * (p - sensors.origins[static_cast<std::size_t>(sensor)]).norm());
    const auto reach2 = static_cast<float>(reach * reach);
    for (int dc = -1; dc <= 1; ++dc) {
      const std::uint64_t next = keyOf(sensor, line + 1, (col + dc + cols) % cols);
      for (auto at = std::lower_bound(placed.begin(), placed.end(), std::make_pair(next, -1));
           at != placed.end() && at->first == next; ++at) {
        const Eigen::Vector3f q = cloud[static_cast<std::size_t>(at->second)].getVector3fMap();
        if ((q - p).head<2>().squaredNorm() >= gap2 || (q - p).squaredNorm() >= reach2) continue;
        const int a = find(pieceOf[static_cast<std::size_t>(i)]),
                  b = find(pieceOf[static_cast<std::size_t>(at->second)]);
        if (a != b) root[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
      }
    }
  }
  std::vector<Indices> joined(pieces.size());
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    Indices& into = joined[static_cast<std::size_t>(find(static_cast<int>(k)))];
    into.insert(into.end(), pieces[k].begin(), pieces[k].end());
  }
  joined.erase(std::remove_if(joined.begin(), joined.end(), [](const Indices& c) { return c.empty(); }),
               joined.end());
  for (Indices& c : joined) std::sort(c.begin(), c.end());
  return joined;
}

}  // namespace dor
