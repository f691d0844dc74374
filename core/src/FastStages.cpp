#include "dor/core/FastStages.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <thread>
#include <unordered_map>

namespace dor {

namespace {

using Xyz = std::array<float, 3>;

bool isFinite(const Point& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Squared distance exactly as FLANN and nanoflann compute it (float, x then y then z), so that
// comparisons with a radius decide as PCL's do.
float squaredDistance(const Xyz& a, const Xyz& b) {
  float sum = 0;
  for (int d = 0; d < 3; ++d) {
    const float diff = a[d] - b[d];
    sum += diff * diff;
  }
  return sum;
}

// Calls work(begin, end) on blocks of [0, n) taken by every hardware thread in turn, so that
// uneven work per item (dense and sparse parts of a scan) stays balanced.
template <typename Work>
void parallelBlocks(std::size_t n, std::size_t block, const Work& work) {
  const std::size_t threads =
      std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), (n + block - 1) / block);
  std::atomic<std::size_t> next{0};
  auto run = [&] {
    for (std::size_t begin; (begin = next.fetch_add(block)) < n;) work(begin, std::min(n, begin + block));
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(run);
  run();
  for (auto& t : pool) t.join();
}

struct PointsAdaptor {
  const std::vector<Xyz>& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][dim]; }
  template <typename Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>,
                                                   PointsAdaptor, 3, std::uint32_t>;

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Puts clusters into the documented order.
void sortClusters(std::vector<Indices>& clusters) {
  for (auto& c : clusters) std::sort(c.begin(), c.end());
  std::sort(clusters.begin(), clusters.end(), [](const Indices& a, const Indices& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
}

}  // namespace

OutlierResult removeOutliersFast(const Cloud& cloud, const Indices& indices, const OutlierParams& params) {
  OutlierResult result;
  if (!params.enabled || indices.size() <= static_cast<std::size_t>(params.k)) {
    result.inliers = indices;
    return result;
  }
  std::vector<Xyz> points;
  points.reserve(cloud.size());
  for (const auto& p : cloud)
    if (isFinite(p)) points.push_back({p.x, p.y, p.z});
  const PointsAdaptor adaptor{points};
  const KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(12));

  // First pass as in PCL: the mean distance to the k nearest neighbours (the nearest result is
  // the point itself), square roots in double. Non-finite points score 0 and are not counted.
  const std::size_t k = static_cast<std::size_t>(params.k) + 1;
  std::vector<float> distances(indices.size(), 0.f);
  std::vector<char> scored(indices.size(), 0);
  parallelBlocks(indices.size(), 1024, [&](std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t> nearest(k);
    std::vector<float> squared(k);
    for (std::size_t i = begin; i < end; ++i) {
      const auto& p = cloud[static_cast<std::size_t>(indices[i])];
      if (!isFinite(p)) continue;
      const float query[3] = {p.x, p.y, p.z};
      const std::size_t found = tree.knnSearch(query, k, nearest.data(), squared.data());
      if (found == 0) continue;
      double sum = 0.0;
      for (std::size_t j = 1; j < found; ++j) sum += std::sqrt(static_cast<double>(squared[j]));
      distances[i] = static_cast<float>(sum / params.k);
      scored[i] = 1;
    }
  });

  // Statistics in PCL's order and precision, so that the threshold is the same double.
  const int valid = static_cast<int>(std::count(scored.begin(), scored.end(), 1));
  double sum = 0, squaredSum = 0;
  for (const float d : distances) {
    sum += d;
    squaredSum += d * d;
  }
  const double mean = sum / static_cast<double>(valid);
  const double variance =
      (squaredSum - sum * sum / static_cast<double>(valid)) / (static_cast<double>(valid) - 1);
  const double threshold = mean + params.stddev_mul * std::sqrt(variance);

  result.inliers.reserve(indices.size());
  for (std::size_t i = 0; i < indices.size(); ++i)
    (distances[i] > threshold ? result.outliers : result.inliers).push_back(indices[i]);
  return result;
}

std::vector<Indices> extractClustersFast(const Cloud& cloud, const Indices& indices,
                                         const ClusterParams& params) {
  std::vector<Indices> clusters;
  if (indices.empty()) return clusters;
  // PCL's radius: a float tolerance, squared in double, compared as float with "<".
  const double tolerance = static_cast<float>(params.tolerance);
  const float radius2 = static_cast<float>(tolerance * tolerance);
  const auto keep = [&](std::size_t size) {
    return size >= static_cast<std::size_t>(params.min_size) &&
           size <= static_cast<std::size_t>(params.max_size);
  };

  std::vector<int> ids;  // finite, each once
  ids.reserve(indices.size());
  std::vector<char> seen(cloud.size(), 0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const int i : indices) {
    auto& s = seen[static_cast<std::size_t>(i)];
    if (s) continue;
    s = 1;
    const auto& p = cloud[static_cast<std::size_t>(i)];
    if (!isFinite(p)) continue;
    ids.push_back(i);
    lo = lo.cwiseMin(p.getVector3fMap().cast<double>());
    hi = hi.cwiseMax(p.getVector3fMap().cast<double>());
  }
  if (ids.empty()) return clusters;

  // Cells so small (diagonal just under the tolerance) that the points of one cell are all
  // connected; then only pairs of cells need a look, and only while they are apart.
  const double cell = std::sqrt(static_cast<double>(radius2) * (1 - 1e-4) / 3);
  int bits[3];
  for (int d = 0; d < 3; ++d) {
    const double cells = std::floor((hi[d] - lo[d]) / cell) + 1;
    bits[d] = cells <= 1 ? 0 : static_cast<int>(std::ceil(std::log2(cells)));
  }
  if (bits[0] + bits[1] + bits[2] > 62) {  // absurd extent for the tolerance: let PCL handle it
    clusters = extractClusters(cloud, indices, params);
    sortClusters(clusters);
    return clusters;
  }
  const int shiftY = bits[2], shiftX = bits[1] + bits[2];
  const std::uint64_t maskZ = (std::uint64_t{1} << bits[2]) - 1;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(ids.size());
  for (std::size_t n = 0; n < ids.size(); ++n) {
    const auto& p = cloud[static_cast<std::size_t>(ids[n])];
    const auto at = [&](int d, float v) {
      return static_cast<std::uint64_t>(std::floor((v - lo[d]) / cell));
    };
    keyed[n] = {(at(0, p.x) << shiftX) | (at(1, p.y) << shiftY) | at(2, p.z), static_cast<std::uint32_t>(n)};
  }
  std::sort(keyed.begin(), keyed.end());

  // Points in cell order; per cell its key, first point and bounding box.
  std::vector<Xyz> points(ids.size());
  std::vector<std::uint64_t> cellKey;
  std::vector<std::uint32_t> cellStart;
  std::vector<Xyz> boxLo, boxHi;
  for (std::size_t n = 0; n < keyed.size(); ++n) {
    const auto& p = cloud[static_cast<std::size_t>(ids[keyed[n].second])];
    points[n] = {p.x, p.y, p.z};
    if (n == 0 || keyed[n].first != keyed[n - 1].first) {
      cellKey.push_back(keyed[n].first);
      cellStart.push_back(static_cast<std::uint32_t>(n));
      boxLo.push_back(points[n]);
      boxHi.push_back(points[n]);
    }
    for (int d = 0; d < 3; ++d) {
      boxLo.back()[d] = std::min(boxLo.back()[d], points[n][d]);
      boxHi.back()[d] = std::max(boxHi.back()[d], points[n][d]);
    }
  }
  const std::size_t cells = cellKey.size();
  cellStart.push_back(static_cast<std::uint32_t>(points.size()));

  // Columns: cells sharing x and y, contiguous in key order and sorted by z.
  std::vector<std::uint32_t> columnStart;
  std::unordered_map<std::uint64_t, std::uint32_t> columnOf;
  for (std::size_t c = 0; c < cells; ++c)
    if (c == 0 || (cellKey[c] >> shiftY) != (cellKey[c - 1] >> shiftY)) {
      columnOf.emplace(cellKey[c] >> shiftY, static_cast<std::uint32_t>(columnStart.size()));
      columnStart.push_back(static_cast<std::uint32_t>(c));
    }
  columnStart.push_back(static_cast<std::uint32_t>(cells));

  // Cell pairs within two cells of each other: all pairs close when their boxes are within the
  // tolerance throughout (joined now), none when the boxes are apart by more (skipped), else
  // checked point by point below. The margins cover float rounding of the squared distance.
  DisjointSets sets(cells);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> unsure;
  const double joinBelow = radius2 * (1 - 1e-5), skipAbove = radius2 * (1 + 1e-5);
  const auto consider = [&](std::uint32_t a, std::uint32_t b) {
    double gap = 0, span = 0;
    for (int d = 0; d < 3; ++d) {
      const double g = std::max({0.0, static_cast<double>(boxLo[b][d]) - boxHi[a][d],
                                 static_cast<double>(boxLo[a][d]) - boxHi[b][d]});
      const double s = std::max(static_cast<double>(boxHi[b][d]) - boxLo[a][d],
                                static_cast<double>(boxHi[a][d]) - boxLo[b][d]);
      gap += g * g, span += s * s;
    }
    if (gap > skipAbove) return;
    if (span < joinBelow)
      sets.unite(a, b);
    else
      unsure.emplace_back(a, b);
  };
  const std::uint64_t columnsX = std::uint64_t{1} << bits[0], columnsY = std::uint64_t{1} << bits[1];
  for (std::size_t column = 0; column + 1 < columnStart.size(); ++column) {
    const std::uint32_t first = columnStart[column], last = columnStart[column + 1];
    const std::uint64_t cx = cellKey[first] >> shiftX, cy = (cellKey[first] >> shiftY) & (columnsY - 1);
    for (std::uint32_t a = first; a < last; ++a)
      for (std::uint32_t b = a + 1; b < last && (cellKey[b] & maskZ) <= (cellKey[a] & maskZ) + 2; ++b)
        consider(a, b);
    // The other columns ahead in key order (larger x, or same x and larger y).
    for (int dx = 0; dx <= 2; ++dx)
      for (int dy = dx == 0 ? 1 : -2; dy <= 2; ++dy) {
        if (cx + dx >= columnsX || (dy < 0 && cy < static_cast<std::uint64_t>(-dy)) || cy + dy >= columnsY)
          continue;
        const auto other = columnOf.find(((cx + dx) << bits[1]) | (cy + dy));
        if (other == columnOf.end()) continue;
        std::uint32_t from = columnStart[other->second];
        const std::uint32_t to = columnStart[other->second + 1];
        for (std::uint32_t a = first; a < last; ++a) {
          const std::uint64_t z = cellKey[a] & maskZ;
          while (from < to && (cellKey[from] & maskZ) + 2 < z) ++from;
          for (std::uint32_t b = from; b < to && (cellKey[b] & maskZ) <= z + 2; ++b) consider(a, b);
        }
      }
  }
  // Cheapest first, so that later pairs are more often joined already.
  const auto count = [&](std::uint32_t c) { return cellStart[c + 1] - cellStart[c]; };
  std::sort(unsure.begin(), unsure.end(), [&](const auto& x, const auto& y) {
    return std::uint64_t{count(x.first)} * count(x.second) < std::uint64_t{count(y.first)} * count(y.second);
  });
  for (const auto& [a, b] : unsure) {
    if (sets.find(a) == sets.find(b)) continue;
    bool close = false;
    for (std::uint32_t i = cellStart[a]; i < cellStart[a + 1] && !close; ++i)
      for (std::uint32_t j = cellStart[b]; j < cellStart[b + 1] && !close; ++j)
        close = squaredDistance(points[i], points[j]) < radius2;
    if (close) sets.unite(a, b);
  }

  std::vector<std::uint32_t> size(cells, 0), slot(cells, UINT32_MAX);
  for (std::uint32_t c = 0; c < cells; ++c) size[sets.find(c)] += count(c);
  for (std::uint32_t c = 0; c < cells; ++c) {
    const std::uint32_t root = sets.find(c);
    if (!keep(size[root])) continue;
    if (slot[root] == UINT32_MAX) {
      slot[root] = static_cast<std::uint32_t>(clusters.size());
      clusters.emplace_back();
      clusters.back().reserve(size[root]);
    }
    for (std::uint32_t n = cellStart[c]; n < cellStart[c + 1]; ++n)
      clusters[slot[root]].push_back(ids[keyed[n].second]);
  }
  sortClusters(clusters);
  return clusters;
}

}  // namespace dor
