#include "dor/core/FastStages.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace dor {

namespace {

using Xyz = std::array<float, 3>;

bool isFinite(const Point& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Squared distance exactly as FLANN computes it for PCL (float, x then y then z), so that
// comparisons with a radius decide as PCL's do.
float squaredDistance(const Xyz& a, const Xyz& b) {
  float sum = 0;
  for (int d = 0; d < 3; ++d) {
    const float diff = a[d] - b[d];
    sum += diff * diff;
  }
  return sum;
}

// Calls work(begin, end) on blocks of [0, n), spread over TBB's threads, so that uneven work per
// item (dense and sparse parts of a scan) stays balanced.
template <typename Work>
void parallelBlocks(std::size_t n, std::size_t block, const Work& work) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, block),
                    [&](const tbb::blocked_range<std::size_t>& r) { work(r.begin(), r.end()); });
}

struct Box {
  float lo[3], hi[3];
};

// Squared gap between two boxes, in double (0 when they touch).
double gap2(const Box& a, const Box& b) {
  double sum = 0;
  for (int d = 0; d < 3; ++d) {
    const double g =
        std::max({0.0, static_cast<double>(b.lo[d]) - a.hi[d], static_cast<double>(a.lo[d]) - b.hi[d]});
    sum += g * g;
  }
  return sum;
}
// Spreads the low 21 bits of v to every third bit.
std::uint64_t spreadBits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// A binary tree over points sorted by Morton code, split where the codes' leading bit changes
// (so each node is a compact region and a contiguous range of the sorted points).
class MortonTree {
 public:
  struct Node {
    Box box;
    std::uint32_t begin, end;
    std::int32_t left = -1, right = -1, parent = -1;
  };

  MortonTree(const std::vector<Xyz>& points, std::uint32_t leafSize) : leafSize_(leafSize) {
    const std::size_t n = points.size();
    Box all{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (const auto& p : points)
      for (int d = 0; d < 3; ++d)
        all.lo[d] = std::min(all.lo[d], p[d]), all.hi[d] = std::max(all.hi[d], p[d]);
    double extent = 1e-30;
    for (int d = 0; d < 3; ++d) extent = std::max(extent, static_cast<double>(all.hi[d]) - all.lo[d]);
    const double scale = 2097151.0 / extent;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t code = 0;
      for (int d = 0; d < 3; ++d)
        code |=
            spreadBits(static_cast<std::uint64_t>((points[i][d] - static_cast<double>(all.lo[d])) * scale))
            << (2 - d);
      keyed[i] = {code, static_cast<std::uint32_t>(i)};
    }
    tbb::parallel_sort(keyed.begin(), keyed.end());
    x.resize(n), y.resize(n), z.resize(n), order.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      order[i] = keyed[i].second;
      x[i] = points[order[i]][0], y[i] = points[order[i]][1], z[i] = points[order[i]][2];
    }
    nodes.reserve(4 * n / leafSize + 4);
    if (n > 0) build(keyed, 0, static_cast<std::uint32_t>(n), -1);
  }

  std::vector<float> x, y, z;        // points in Morton order
  std::vector<std::uint32_t> order;  // Morton position -> position in the input
  std::vector<Node> nodes;           // nodes[0] is the root
  std::vector<std::int32_t> leaves;  // in Morton order

 private:
  std::int32_t build(const std::vector<std::pair<std::uint64_t, std::uint32_t>>& keyed, std::uint32_t begin,
                     std::uint32_t end, std::int32_t parent) {
    const auto id = static_cast<std::int32_t>(nodes.size());
    nodes.push_back(Node{{}, begin, end, -1, -1, parent});
    if (end - begin <= leafSize_) {
      Box box{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
      for (std::uint32_t i = begin; i < end; ++i) {
        const float p[3] = {x[i], y[i], z[i]};
        for (int d = 0; d < 3; ++d)
          box.lo[d] = std::min(box.lo[d], p[d]), box.hi[d] = std::max(box.hi[d], p[d]);
      }
      nodes[static_cast<std::size_t>(id)].box = box;
      leaves.push_back(id);
      return id;
    }
    const std::uint64_t first = keyed[begin].first, last = keyed[end - 1].first;
    std::uint32_t middle = begin + (end - begin) / 2;  // equal codes: halve
    if (first != last) {
      const std::uint64_t bit = std::uint64_t{1} << (63 - __builtin_clzll(first ^ last));
      middle = static_cast<std::uint32_t>(
          std::partition_point(keyed.begin() + begin, keyed.begin() + end,
                               [bit](const auto& k) { return (k.first & bit) == 0; }) -
          keyed.begin());
    }
    const std::int32_t left = build(keyed, begin, middle, id), right = build(keyed, middle, end, id);
    Node& node = nodes[static_cast<std::size_t>(id)];
    node.left = left, node.right = right;
    const Box &a = nodes[static_cast<std::size_t>(left)].box, &b = nodes[static_cast<std::size_t>(right)].box;
    for (int d = 0; d < 3; ++d)
      node.box.lo[d] = std::min(a.lo[d], b.lo[d]), node.box.hi[d] = std::max(a.hi[d], b.hi[d]);
    return id;
  }

  std::uint32_t leafSize_;
};

// The smallest values offered so far, ascending, in `width` slots (a multiple of 4, at least
// `found`) after a -inf sentinel at slots[-1]. Offering d makes slot i min(slot i, max(slot i - 1,
// d)): a sorted insertion without branches, four slots at a time.
void offer(float* slots, std::size_t width, float d) {
#if defined(__SSE2__)
  const __m128 value = _mm_set1_ps(d);
  for (std::size_t i = width; i > 0; i -= 4) {
    const __m128 current = _mm_loadu_ps(slots + i - 4), previous = _mm_loadu_ps(slots + i - 5);
    _mm_storeu_ps(slots + i - 4, _mm_min_ps(current, _mm_max_ps(previous, value)));
  }
#else
  std::size_t s = width - 1;
  if (!(d < slots[s])) return;
  while (s > 0 && slots[s - 1] > d) slots[s] = slots[s - 1], --s;
  slots[s] = d;
#endif
}

#if defined(__SSE2__)
// (a3, b0, b1, b2): b moved up one lane, a's last lane coming in.
__m128 shiftIn(__m128 a, __m128 b) {
  return _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 3, 3)), b, _MM_SHUFFLE(2, 1, 2, 0));
}

// offer() for each of d[0..count) with the list in V registers (memory round trips between
// offers would stall on store forwarding).
template <int V>
void offerInRegisters(float* slots, const float* d, std::uint32_t count) {
  __m128 list[V];
  for (int i = 0; i < V; ++i) list[i] = _mm_loadu_ps(slots + 4 * i);
  const __m128 sentinel = _mm_set1_ps(-INFINITY);
  for (std::uint32_t j = 0; j < count; ++j) {
    const __m128 value = _mm_set1_ps(d[j]);
    __m128 previous = shiftIn(sentinel, list[0]);
    for (int i = 0; i < V; ++i) {
      const __m128 next = i + 1 < V ? shiftIn(list[i], list[i + 1]) : previous;
      list[i] = _mm_min_ps(list[i], _mm_max_ps(previous, value));
      previous = next;
    }
  }
  for (int i = 0; i < V; ++i) _mm_storeu_ps(slots + 4 * i, list[i]);
}
#endif

// Offers each of d[0..count) to the list (see offer()).
void offerEach(float* slots, std::size_t width, const float* d, std::uint32_t count) {
#if defined(__SSE2__)
  switch (width / 4) {
    case 1:
      return offerInRegisters<1>(slots, d, count);
    case 2:
      return offerInRegisters<2>(slots, d, count);
    case 3:
      return offerInRegisters<3>(slots, d, count);
    case 4:
      return offerInRegisters<4>(slots, d, count);
    case 5:
      return offerInRegisters<5>(slots, d, count);
    default:
      break;
  }
#endif
  for (std::uint32_t j = 0; j < count; ++j) offer(slots, width, d[j]);
}

constexpr std::uint32_t kChunk = 64;  // distances computed at a time

// Offers those of d[0..count), count <= kChunk, below the list's found-th value, gathered first
// without branches (which would mostly be mispredicted).
void offerBelow(float* slots, std::size_t width, std::size_t found, const float* d, std::uint32_t count) {
  float below[kChunk];
  const float bound = slots[found - 1];
  std::uint32_t kept = 0;
  for (std::uint32_t j = 0; j < count; ++j) {
    below[kept] = d[j];
    kept += d[j] < bound;
  }
  offerEach(slots, width, below, kept);
}

// sqrt(v[0]) + sqrt(v[1]) + ... in double, added in this order (as PCL does).
double sumOfRoots(const float* v, std::size_t n) {
  double roots[256];
  double sum = 0.0;
  for (std::size_t from = 0; from < n; from += 256) {
    const std::size_t count = std::min<std::size_t>(256, n - from);
    std::size_t j = 0;
#if defined(__SSE2__)
    for (; j + 2 <= count; j += 2)
      _mm_storeu_pd(roots + j, _mm_sqrt_pd(_mm_cvtps_pd(_mm_castpd_ps(
                                   _mm_load_sd(reinterpret_cast<const double*>(v + from + j))))));
#endif
    for (; j < count; ++j) roots[j] = std::sqrt(static_cast<double>(v[from + j]));
    for (j = 0; j < count; ++j) sum += roots[j];
  }
  return sum;
}

constexpr std::uint32_t kLeafSize = 48;  // points; measured best between 32 and 64

// PCL's score for every point (Morton position) marked in `need`: the mean of the square roots of
// the k + 1 smallest squared distances (float, as FLANN computes them) but the first, which is
// the point itself, summed in ascending order in double. Per leaf: the k + 1 nearest among a few
// points around it give each query an upper bound; then the points of the leaves within reach of
// the leaf's box are scanned, skipping those whose box is beyond the query's current bound.
std::vector<float> meanNeighbourDistances(const MortonTree& tree, int k, const std::vector<char>& need) {
  // PCL asks for k + 1 neighbours, the point itself among them.
  const std::size_t n = tree.x.size(), found = std::min(n, static_cast<std::size_t>(k) + 1);
  std::vector<float> score(n, 0.f);
  if (found < 2) return score;
  constexpr std::size_t kLeavesPerTask = 16;
  const std::size_t width = (found + 3) / 4 * 4, stride = width + 4;
  const float *xs = tree.x.data(), *ys = tree.y.data(), *zs = tree.z.data();
  // Offers the points [begin, end) to the list b of the query at (qx, qy, qz): while fewer than
  // `found` have been offered (counted in `offered`) each of them, then those below the list's
  // bound; distances first, in a loop the compiler vectorises.
  const auto scan = [&](float* b, float qx, float qy, float qz, std::uint32_t begin, std::uint32_t end,
                        std::size_t& offered) {
    float d2[kChunk];
    for (std::uint32_t from = begin; from < end; from += kChunk) {
      const std::uint32_t count = std::min(kChunk, end - from);
      for (std::uint32_t j = 0; j < count; ++j) {
        const float dx = qx - xs[from + j], dy = qy - ys[from + j], dz = qz - zs[from + j];
        d2[j] = dx * dx + dy * dy + dz * dz;
      }
      const auto all =
          static_cast<std::uint32_t>(std::min<std::size_t>(count, found - std::min(found, offered)));
      offerEach(b, width, d2, all);
      if (all < count) offerBelow(b, width, found, d2 + all, count - all);
      offered += count;
    }
  };
  parallelBlocks(tree.leaves.size(), kLeavesPerTask, [&](std::size_t first, std::size_t last) {
    std::vector<float> best(kLeafSize * stride);
    std::vector<std::int32_t> stack;
    struct Range {
      std::uint32_t begin, end;
      double gap2;  // to the leaf's box
      const Box* box;
      bool identical;  // every point the same
    };
    std::vector<Range> ranges;
    std::vector<float> boxes, gaps;  // per range: lo x, y, z, hi x, y, z (planes of ranges.size())
    for (std::size_t l = first; l < last; ++l) {
      const auto& leaf = tree.nodes[static_cast<std::size_t>(tree.leaves[l])];
      if (std::none_of(need.begin() + leaf.begin, need.begin() + leaf.end, [](char c) { return c != 0; }))
        continue;
      // Nearby points in Morton order: the smallest ancestor with enough points, or when that is
      // large (an isolated leaf) a window of it around the leaf.
      std::int32_t up = tree.leaves[l];
      while (tree.nodes[static_cast<std::size_t>(up)].end - tree.nodes[static_cast<std::size_t>(up)].begin <
             found)
        up = tree.nodes[static_cast<std::size_t>(up)].parent;
      std::uint32_t near0 = tree.nodes[static_cast<std::size_t>(up)].begin,
                    near1 = tree.nodes[static_cast<std::size_t>(up)].end;
      if (near1 - near0 > 8 * found) {
        near0 = std::max(near0, leaf.begin - std::min(leaf.begin, static_cast<std::uint32_t>(found)));
        near1 = std::min(near1, leaf.end + static_cast<std::uint32_t>(found));
      }
      const std::size_t m = leaf.end - leaf.begin;
      for (std::size_t q = 0; q < m; ++q) {
        std::fill_n(&best[q * stride], 4, -INFINITY);
        std::fill_n(&best[q * stride + 4], width, INFINITY);
      }
      double reach = 0;
      for (std::size_t q = 0; q < m; ++q) {
        const std::uint32_t i = leaf.begin + static_cast<std::uint32_t>(q);
        if (!need[i]) continue;
        float* b = &best[q * stride + 4];
        // The leaf's own points first: the nearest, so that the bound is tight early.
        std::size_t offered = 0;
        scan(b, xs[i], ys[i], zs[i], leaf.begin, leaf.end, offered);
        scan(b, xs[i], ys[i], zs[i], near0, leaf.begin, offered);
        scan(b, xs[i], ys[i], zs[i], leaf.end, near1, offered);
        reach = std::max(reach, static_cast<double>(b[found - 1]));
      }
      // Every query has its k + 1 neighbours at distance 0 already (many copies of a point):
      // nothing can come nearer, and the search below would scan every copy.
      if (reach == 0) continue;
      // Every point that can beat a bound lies within `reach` of the leaf's box. The margins
      // here and below cover rounding of float distances against double gaps.
      const double reach2 = reach * (1 + 1e-5) + 1e-30;
      ranges.clear();
      stack.assign(1, 0);
      while (!stack.empty()) {
        const auto& node = tree.nodes[static_cast<std::size_t>(stack.back())];
        stack.pop_back();
        if (node.begin >= near0 && node.end <= near1) continue;
        const double gap = gap2(node.box, leaf.box);
        if (gap > reach2) continue;
        if (node.left >= 0) {
          stack.push_back(node.right), stack.push_back(node.left);
          continue;
        }
        const bool identical = std::equal(node.box.lo, node.box.lo + 3, node.box.hi);
        if (node.begin < near0)
          ranges.push_back({node.begin, std::min(node.end, near0), gap, &node.box, identical});
        if (node.end > near1)
          ranges.push_back({std::max(node.begin, near1), node.end, gap, &node.box, identical});
      }
      // Nearest first, so that the bounds shrink early; boxes in planes for a vectorised cull.
      std::sort(ranges.begin(), ranges.end(), [](const Range& a, const Range& b) { return a.gap2 < b.gap2; });
      const std::size_t r = ranges.size();
      boxes.resize(6 * r), gaps.resize(r);
      for (std::size_t j = 0; j < r; ++j)
        for (int d = 0; d < 3; ++d)
          boxes[d * r + j] = ranges[j].box->lo[d], boxes[(3 + d) * r + j] = ranges[j].box->hi[d];
      for (std::size_t q = 0; q < m; ++q) {
        const std::uint32_t i = leaf.begin + static_cast<std::uint32_t>(q);
        if (!need[i]) continue;
        float* b = &best[q * stride + 4];
        const float qx = xs[i], qy = ys[i], qz = zs[i];
        for (std::size_t j = 0; j < r; ++j) {
          const float gx = std::max(std::max(boxes[j] - qx, qx - boxes[3 * r + j]), 0.f);
          const float gy = std::max(std::max(boxes[r + j] - qy, qy - boxes[4 * r + j]), 0.f);
          const float gz = std::max(std::max(boxes[2 * r + j] - qz, qz - boxes[5 * r + j]), 0.f);
          gaps[j] = gx * gx + gy * gy + gz * gz;
        }
        for (std::size_t j = 0; j < r; ++j) {
          if (!(gaps[j] <= b[found - 1] * (1 + 1e-5f) + 1e-30f)) continue;
          if (ranges[j].identical) {
            // Copies of one point: offering more than `found` of them changes nothing.
            const std::uint32_t p = ranges[j].begin;
            const float dx = qx - xs[p], dy = qy - ys[p], dz = qz - zs[p];
            float copies[kChunk];
            std::fill_n(copies, kChunk, dx * dx + dy * dy + dz * dz);
            for (std::size_t left = std::min<std::size_t>(ranges[j].end - p, found); left > 0;) {
              const auto count = static_cast<std::uint32_t>(std::min<std::size_t>(left, kChunk));
              offerBelow(b, width, found, copies, count);
              left -= count;
            }
            continue;
          }
          std::size_t offered = found;
          scan(b, qx, qy, qz, ranges[j].begin, ranges[j].end, offered);
        }
        score[i] = static_cast<float>(sumOfRoots(b + 1, found - 1) / k);
      }
    }
  });
  return score;
}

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
  // PCL searches all finite points of the cloud, not only `indices`.
  std::vector<Xyz> points;
  std::vector<std::uint32_t> slot(cloud.size(), UINT32_MAX);  // cloud index -> position in `points`
  points.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (isFinite(cloud[i])) {
      slot[i] = static_cast<std::uint32_t>(points.size());
      points.push_back({cloud[i].x, cloud[i].y, cloud[i].z});
    }
  const MortonTree tree(points, kLeafSize);
  std::vector<std::uint32_t> morton(points.size());  // position in `points` -> Morton position
  for (std::size_t i = 0; i < tree.order.size(); ++i) morton[tree.order[i]] = static_cast<std::uint32_t>(i);
  std::vector<char> need(points.size(), 0);
  for (const int i : indices)
    if (slot[static_cast<std::size_t>(i)] != UINT32_MAX) need[morton[slot[static_cast<std::size_t>(i)]]] = 1;
  const std::vector<float> score = meanNeighbourDistances(tree, params.k, need);

  // As PCL: non-finite points score 0 and are not counted.
  std::vector<float> distances(indices.size(), 0.f);
  int valid = 0;
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const std::uint32_t s = slot[static_cast<std::size_t>(indices[i])];
    if (s == UINT32_MAX) continue;
    distances[i] = score[morton[s]];
    ++valid;
  }

  // Statistics in PCL's order and precision, so that the threshold is the same double.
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
    clusters = extractClusters(cloud, ids, params);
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
  tbb::parallel_sort(keyed.begin(), keyed.end());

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
