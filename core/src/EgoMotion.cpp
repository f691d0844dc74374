#include "dor/core/EgoMotion.hpp"

#include <pcl/common/point_tests.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "dor/core/Stages.hpp"

namespace dor {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Eigen::Matrix3d expSO3(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

// ---------------------------------------------------------------------------------------- IMU

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

struct ImuAt {
  Eigen::Vector3d gyro, velocity;
};

// Linear interpolation, clamped to the first and last sample.
ImuAt interpolate(const std::vector<ImuSample>& s, double t) {
  const auto next =
      std::upper_bound(s.begin(), s.end(), t, [](double v, const ImuSample& x) { return v < x.t; });
  if (next == s.begin()) return {s.front().gyro, s.front().velocity};
  if (next == s.end()) return {s.back().gyro, s.back().velocity};
  const auto& p = *(next - 1);
  const double u = (t - p.t) / (next->t - p.t);
  return {p.gyro + u * (next->gyro - p.gyro), p.velocity + u * (next->velocity - p.velocity)};
}

// ------------------------------------------------------------------------------- registration

using Points = std::vector<Eigen::Vector3f>;

Points usablePoints(const Cloud& cloud, const std::vector<char>* exclude, const char* name) {
  if (exclude && exclude->size() != cloud.size())
    throw std::invalid_argument(std::string("alignFrames: exclude mask of ") + name + " has " +
                                std::to_string(exclude->size()) + " entries for " +
                                std::to_string(cloud.size()) + " points");
  Points out;
  out.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (pcl::isFinite(cloud[i]) && !(exclude && (*exclude)[i])) out.push_back(cloud[i].getVector3fMap());
  return out;
}

// Open-addressing hash from a voxel key to a value; keys are packed integer cell coordinates.
class CellMap {
 public:
  explicit CellMap(std::size_t expected) {
    std::size_t size = 16;
    while (size < 2 * expected) size *= 2;
    keys_.assign(size, kEmpty);
    values_.resize(size);
    mask_ = size - 1;
  }
  // The value slot for `key`, inserted (value-initialised) when new; `added` tells which.
  uint32_t& at(uint64_t key, bool& added) {
    std::size_t i = hash(key) & mask_;
    while (keys_[i] != kEmpty && keys_[i] != key) i = (i + 1) & mask_;
    added = keys_[i] == kEmpty;
    if (added) {
      keys_[i] = key;
      values_[i] = 0;
    }
    return values_[i];
  }
  const uint32_t* find(uint64_t key) const {
    for (std::size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
      if (keys_[i] == key) return &values_[i];
      if (keys_[i] == kEmpty) return nullptr;
    }
  }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t{0};
  static uint64_t hash(uint64_t x) {
    x ^= x >> 31;
    x *= 0x7FB5D329728EA185ULL;
    return x ^ (x >> 27);
  }
  std::vector<uint64_t> keys_;
  std::vector<uint32_t> values_;
  std::size_t mask_ = 0;
};

Eigen::Vector3i cellOf(const Eigen::Vector3f& p, float inv) {
  return Eigen::Vector3i(static_cast<int>(std::floor(p.x() * inv)), static_cast<int>(std::floor(p.y() * inv)),
                         static_cast<int>(std::floor(p.z() * inv)));
}

// 21 bits per axis: +-1e6 cells, far beyond any LiDAR range at the voxel sizes allowed.
uint64_t cellKey(const Eigen::Vector3i& c) {
  constexpr int64_t kOffset = 1 << 20;
  constexpr uint64_t kMask = (uint64_t{1} << 21) - 1;
  return ((static_cast<uint64_t>(c.x() + kOffset) & kMask) << 42) |
         ((static_cast<uint64_t>(c.y() + kOffset) & kMask) << 21) |
         (static_cast<uint64_t>(c.z() + kOffset) & kMask);
}

// One centroid per occupied voxel, in order of first appearance.
Points voxelDownsample(const Points& points, double voxel) {
  CellMap slot(points.size() / 4 + 16);
  std::vector<Eigen::Vector4d> sums;
  const auto inv = static_cast<float>(1.0 / voxel);
  bool added = false;
  for (const auto& p : points) {
    uint32_t& s = slot.at(cellKey(cellOf(p, inv)), added);
    if (added) {
      s = static_cast<uint32_t>(sums.size());
      sums.emplace_back(Eigen::Vector4d::Zero());
    }
    sums[s] += Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  }
  Points out;
  out.reserve(sums.size());
  for (const auto& s : sums) out.emplace_back((s.head<3>() / s.w()).cast<float>());
  return out;
}

// The ground plane is found on a coarse copy (RANSAC cost grows with the points) and removed
// from the fine points by distance.
Points withoutGround(const Points& points, const AlignParams& params, std::vector<std::string>& warnings,
                     const char* name) {
  const Points coarse = voxelDownsample(points, std::max(1.0, params.voxel));
  Cloud cloud;
  cloud.reserve(coarse.size());
  for (const auto& p : coarse) cloud.push_back(Point{p.x(), p.y(), p.z(), 0.f});
  Indices all(coarse.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  GroundParams ground;
  ground.distance_threshold = params.ground_threshold;
  ground.max_iterations = 100;
  ground.max_planes = 1;
  ground.min_plane_points = std::max(20, static_cast<int>(coarse.size() / 50));
  ground.horizontal_only = true;
  ground.max_tilt_deg = params.ground_max_tilt_deg;
  const GroundResult result = removeGround(cloud, all, ground);
  for (const auto& w : result.warnings)
    warnings.push_back(std::string("registration, frame ") + name + ": " + w);
  if (result.planes.empty()) return points;
  Eigen::Vector4f plane = result.planes.front();
  plane /= plane.head<3>().norm();
  const auto threshold = static_cast<float>(params.ground_threshold);
  Points out;
  out.reserve(points.size());
  for (const auto& p : points)
    if (std::abs(plane.head<3>().dot(p) + plane.w()) > threshold) out.push_back(p);
  return out;
}

// A level's target: its points bucketed in cubic cells of `cell` (>= the correspondence
// distance, so a nearest neighbour within it lies in the 27 cells around the query), and a
// plane normal per point from its neighbours within `cell` (zero when there are too few).
class Target {
 public:
  Target(const Points& points, double cell)
      : inv_(static_cast<float>(1.0 / cell)), cells_(points.size() + 16) {
    std::vector<uint32_t> cellOfPoint(points.size());
    std::vector<uint32_t> counts;
    bool added = false;
    for (std::size_t i = 0; i < points.size(); ++i) {
      uint32_t& c = cells_.at(cellKey(cellOf(points[i], inv_)), added);
      if (added) {
        c = static_cast<uint32_t>(counts.size());
        counts.push_back(0);
      }
      cellOfPoint[i] = c;
      ++counts[c];
    }
    begin_.assign(counts.size() + 1, 0);
    for (std::size_t c = 0; c < counts.size(); ++c) begin_[c + 1] = begin_[c] + counts[c];
    points_.resize(points.size());
    std::vector<uint32_t> fill(begin_.begin(), begin_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) points_[fill[cellOfPoint[i]]++] = points[i];

    normals_.assign(points_.size(), Eigen::Vector3f::Zero());
    const float radius2 = static_cast<float>(cell * cell);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points_.size()), [&](const auto& range) {
      for (std::size_t i = range.begin(); i < range.end(); ++i) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
        int n = 0;
        forNeighbourCells(points_[i], [&](uint32_t b, uint32_t e) {
          for (uint32_t j = b; j < e; ++j)
            if ((points_[j] - points_[i]).squaredNorm() <= radius2) {
              const Eigen::Vector3d q = (points_[j] - points_[i]).cast<double>();
              sum += q;
              second += q * q.transpose();
              ++n;
            }
        });
        if (n < 5) continue;
        const Eigen::Vector3d mean = sum / n;
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
        eig.computeDirect(second / n - mean * mean.transpose());
        normals_[i] = eig.eigenvectors().col(0).cast<float>();
      }
    });
  }

  // Index of the nearest point within sqrt(maxDist2) (<= cell), or -1.
  int nearest(const Eigen::Vector3f& q, float maxDist2) const {
    int best = -1;
    float bestD2 = maxDist2;
    forNeighbourCells(q, [&](uint32_t b, uint32_t e) {
      for (uint32_t j = b; j < e; ++j) {
        const float d2 = (points_[j] - q).squaredNorm();
        if (d2 <= bestD2) {
          bestD2 = d2;
          best = static_cast<int>(j);
        }
      }
    });
    return best;
  }

  const Eigen::Vector3f& point(int i) const { return points_[static_cast<std::size_t>(i)]; }
  const Eigen::Vector3f& normal(int i) const { return normals_[static_cast<std::size_t>(i)]; }

 private:
  template <class Visit>
  void forNeighbourCells(const Eigen::Vector3f& q, const Visit& visit) const {
    const Eigen::Vector3i c = cellOf(q, inv_);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
          if (const uint32_t* slot = cells_.find(cellKey(c + Eigen::Vector3i(dx, dy, dz))))
            visit(begin_[*slot], begin_[*slot + 1]);
  }

  float inv_;
  CellMap cells_;
  std::vector<uint32_t> begin_;  // points of cell c: [begin_[c], begin_[c + 1])
  Points points_;                // sorted by cell
  Points normals_;
};

struct Correspondences {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
  std::size_t matched = 0;  // within the correspondence distance
  double sq_residual = 0;   // point-to-plane, over matched points with a normal
  std::size_t planar = 0;

  void add(const Correspondences& o) {
    H += o.H;
    g += o.g;
    matched += o.matched;
    sq_residual += o.sq_residual;
    planar += o.planar;
  }
};

Correspondences correspond(const Target& target, const Points& source, const Eigen::Matrix4d& T,
                           double maxDist, double kernel) {
  const Eigen::Matrix3f R = T.topLeftCorner<3, 3>().cast<float>();
  const Eigen::Vector3f t = T.topRightCorner<3, 1>().cast<float>();
  const auto maxDist2 = static_cast<float>(maxDist * maxDist);
  const double c2 = kernel * kernel;
  // Fixed chunks summed in a fixed order: the same result on any number of threads.
  auto sum = [&](const tbb::blocked_range<std::size_t>& range, Correspondences acc) {
    for (std::size_t i = range.begin(); i < range.end(); ++i) {
      const Eigen::Vector3f p = R * source[i] + t;
      const int j = target.nearest(p, maxDist2);
      if (j < 0) continue;
      ++acc.matched;
      const Eigen::Vector3d n = target.normal(j).cast<double>();
      if (n.squaredNorm() == 0) continue;
      const Eigen::Vector3d pd = p.cast<double>();
      const double r = n.dot(pd - target.point(j).cast<double>());
      // Geman-McClure: far residuals (moving objects, new structure) fade out smoothly.
      const double w = c2 / (c2 + r * r);
      Eigen::Matrix<double, 6, 1> J;
      J << pd.cross(n), n;
      acc.H.selfadjointView<Eigen::Upper>().rankUpdate(J, w * w);
      acc.g += w * w * r * J;
      acc.sq_residual += r * r;
      ++acc.planar;
    }
    return acc;
  };
  Correspondences total = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, source.size(), 1024), Correspondences{}, sum,
      [](Correspondences x, const Correspondences& y) {
        x.add(y);
        return x;
      });
  total.H = total.H.selfadjointView<Eigen::Upper>();
  return total;
}

}  // namespace

std::vector<ImuSample> readImuCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open IMU file");
  const std::string kHeader = "time,wx,wy,wz,vx,vy,vz";
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error(path + ":1: empty file, expected the header " + kHeader);
  std::string header;
  for (char ch : line)
    if (ch != ' ' && ch != '\t' && ch != '\r') header += ch;
  if (header != kHeader) throw std::runtime_error(path + ":1: expected the header " + kHeader);
  std::vector<ImuSample> samples;
  for (int lineNo = 2; std::getline(in, line); ++lineNo) {
    const std::string where = path + ":" + std::to_string(lineNo) + ": ";
    std::string_view rest = trim(line);
    if (rest.empty()) continue;
    double v[7];
    int count = 0;
    while (true) {
      const auto comma = rest.find(',');
      const std::string_view field = trim(rest.substr(0, comma));
      if (count < 7) {
        const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v[count]);
        if (field.empty() || ec != std::errc() || end != field.data() + field.size() ||
            !std::isfinite(v[count]))
          throw std::runtime_error(where + "field " + std::to_string(count + 1) + " ('" + std::string(field) +
                                   "') is not a finite number");
      }
      ++count;
      if (comma == std::string_view::npos) break;
      rest = rest.substr(comma + 1);
    }
    if (count != 7)
      throw std::runtime_error(where + "expected 7 values (" + kHeader + "), got " + std::to_string(count));
    if (!samples.empty() && !(v[0] > samples.back().t))
      throw std::runtime_error(where + "time " + number(v[0]) + " s does not increase (previous " +
                               number(samples.back().t) + " s)");
    samples.push_back({v[0], Eigen::Vector3d(v[1], v[2], v[3]), Eigen::Vector3d(v[4], v[5], v[6])});
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  if (samples.empty()) throw std::runtime_error(path + ": no IMU samples after the header");
  return samples;
}

Eigen::Matrix4d integrateImu(const std::vector<ImuSample>& samples, double timeA, double timeB) {
  if (!std::isfinite(timeA) || !std::isfinite(timeB))
    throw std::invalid_argument("integrateImu: frame times must be finite");
  if (timeB < timeA) return integrateImu(samples, timeB, timeA).inverse();
  if (samples.empty()) throw std::invalid_argument("integrateImu: no IMU samples");
  for (std::size_t i = 1; i < samples.size(); ++i)
    if (!(samples[i].t > samples[i - 1].t))
      throw std::invalid_argument("integrateImu: sample times must increase (sample " + std::to_string(i) +
                                  ")");
  constexpr double kSlack = 1e-6;  // s, rounding of written times
  if (samples.front().t > timeA + kSlack || samples.back().t < timeB - kSlack)
    throw std::invalid_argument("integrateImu: IMU samples cover [" + number(samples.front().t) + ", " +
                                number(samples.back().t) + "] s, not [" + number(timeA) + ", " +
                                number(timeB) + "] s");
  std::vector<double> knots{timeA};
  for (const auto& s : samples)
    if (s.t > timeA && s.t < timeB) knots.push_back(s.t);
  knots.push_back(timeB);

  // Pose of the sensor at time t in the frame at timeA: dR/dt = R [w]x, dp/dt = R v.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  ImuAt at0 = interpolate(samples, knots.front());
  for (std::size_t k = 1; k < knots.size(); ++k) {
    const double h = knots[k] - knots[k - 1];
    const ImuAt at1 = interpolate(samples, knots[k]);
    if (h > 0) {
      // Integrals of the linearly varying rate over the first half and the whole step.
      const Eigen::Matrix3d Rmid = R * expSO3(h / 8.0 * (3.0 * at0.gyro + at1.gyro));
      const Eigen::Matrix3d R1 = R * expSO3(h / 2.0 * (at0.gyro + at1.gyro));
      const Eigen::Vector3d vmid = 0.5 * (at0.velocity + at1.velocity);
      p += h / 6.0 * (R * at0.velocity + 4.0 * Rmid * vmid + R1 * at1.velocity);
      R = R1;
    }
    at0 = at1;
  }
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = p;
  // Finite rates can still overflow (a rotation vector's norm squared beyond a double).
  if (!T.allFinite())
    throw std::invalid_argument("integrateImu: the integrated motion between " + number(timeA) + " and " +
                                number(timeB) +
                                " s is not finite (rates or velocities beyond any vehicle's)");
  return T;
}

AlignmentResult alignFrames(const Cloud& a, const Cloud& b, const Eigen::Matrix4d& initial,
                            const AlignParams& params, const std::vector<char>* excludeA,
                            const std::vector<char>* excludeB) {
  if (const auto bad = params.validate(); !bad.empty())
    throw std::invalid_argument("alignFrames: " + bad.front());
  AlignmentResult result;
  result.b_to_a = initial;

  Points fineA = voxelDownsample(usablePoints(a, excludeA, "A"), params.voxel);
  Points fineB = voxelDownsample(usablePoints(b, excludeB, "B"), params.voxel);
  if (params.remove_ground) {
    fineA = withoutGround(fineA, params, result.warnings, "A");
    fineB = withoutGround(fineB, params, result.warnings, "B");
  }
  constexpr std::size_t kMinPoints = 50;
  if (fineA.size() < kMinPoints || fineB.size() < kMinPoints) {
    result.warnings.push_back("registration skipped: too few usable points (" + std::to_string(fineA.size()) +
                              " in A, " + std::to_string(fineB.size()) + " in B), initial transform kept");
    return result;
  }

  Eigen::Matrix4d T = initial;
  for (int level = 0; level < params.levels; ++level) {
    const double scale = std::ldexp(1.0, params.levels - 1 - level);
    const double voxel = params.voxel * scale, maxDist = params.max_correspondence * scale;
    const bool finest = level == params.levels - 1;
    const Target target(finest ? fineA : voxelDownsample(fineA, voxel), std::max(maxDist, 2.0 * voxel));
    const Points source = finest ? fineB : voxelDownsample(fineB, voxel);
    bool converged = false;
    for (int it = 0; it < params.max_iterations && !converged; ++it) {
      const Correspondences c = correspond(target, source, T, maxDist, params.kernel_share * maxDist);
      ++result.iterations;
      if (c.planar < 6) break;
      const Eigen::Matrix<double, 6, 6> H =
          c.H +
          1e-9 * c.H.trace() * Eigen::Matrix<double, 6, 6>::Identity();  // keeps degenerate scenes solvable
      const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(c.g);
      Eigen::Matrix4d update = Eigen::Matrix4d::Identity();
      update.topLeftCorner<3, 3>() = expSO3(delta.head<3>());
      update.topRightCorner<3, 1>() = delta.tail<3>();
      T = update * T;
      converged = delta.head<3>().norm() < params.convergence_rotation &&
                  delta.tail<3>().norm() < params.convergence_translation;
    }
    if (finest) {
      result.converged = converged;
      const Correspondences c = correspond(target, source, T, maxDist, params.kernel_share * maxDist);
      result.fitness = static_cast<double>(c.matched) / static_cast<double>(source.size());
      result.rmse = c.planar > 0 ? std::sqrt(c.sq_residual / static_cast<double>(c.planar)) : 0.0;
    }
  }
  result.b_to_a = T;
  if (!result.converged)
    result.warnings.push_back("registration did not converge in " + std::to_string(params.max_iterations) +
                              " iterations at the finest level");
  if (result.fitness < params.min_fitness)
    result.warnings.push_back("registration fitness " + number(result.fitness) + " below " +
                              number(params.min_fitness) + ": the B-to-A transform is doubtful");
  if (result.rmse > params.max_rmse)
    result.warnings.push_back("registration rmse " + number(result.rmse) + " m above " +
                              number(params.max_rmse) + " m: the B-to-A transform is doubtful");
  return result;
}

}  // namespace dor
