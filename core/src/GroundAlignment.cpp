#include "dor/core/GroundAlignment.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "dor/core/CellKey.hpp"

namespace dor {

namespace {

constexpr int kMinCells = 20;          // a handful of cells could all be on a kerb
constexpr int kMinPerCell = 2;         // points of each frame in a compared cell
constexpr double kMinSpread = 1;       // m, the cells' spread across their narrowest axis that a tilt needs
constexpr double kHeightNoise = 0.02;  // m, of a ground return (a LiDAR's range noise, steeply seen)
constexpr double kSlopeSpread = 0.05;  // how far a road's slope strays from its plane (camber, gutters)

// Both frames' ground points in one cell, fitted as one surface with a step between the frames:
// h = offset[frame] + slope . (x, y), x and y from the cell's corner. The shared slope takes out
// the road's own rise between where each frame's points fell in the cell (a sparse scan's rings
// cross a cell in different places).
struct CellFit {
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();  // unknowns: offset A, offset B, slope x, slope y
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  int count[2] = {0, 0};
  Eigen::Vector2d corner = Eigen::Vector2d::Zero();  // on the plane, m
  void add(int frame, double x, double y, double h) {
    const Eigen::Vector4d row(frame == 0, frame == 1, x, y);
    normal += row * row.transpose();
    rhs += h * row;
    ++count[frame];
  }
  // B's offset above A's and its variance (m^2). The slope has a prior of none, as far as a road
  // strays from its plane: where the points cannot tell it (a ring of each frame crossing the cell
  // side by side), the offset is uncertain by that much times how far apart they lie.
  std::pair<double, double> rise() const {
    Eigen::Matrix4d damped = normal;
    const double ridge = kHeightNoise * kHeightNoise / (kSlopeSpread * kSlopeSpread);
    damped(2, 2) += ridge;
    damped(3, 3) += ridge;
    const Eigen::LDLT<Eigen::Matrix4d> solver(damped);
    const Eigen::Vector4d fit = solver.solve(rhs);
    const Eigen::Vector4d step(-1, 1, 0, 0);
    return {fit[1] - fit[0], kHeightNoise * kHeightNoise * step.dot(solver.solve(step))};
  }
};

}  // namespace

GroundAlignment alignGround(const Cloud& a, const Indices& aGround, const Cloud& b, const Indices& bGround,
                            const Eigen::Vector4f& plane, const Eigen::Vector3f& pivot, double cell,
                            double scale) {
  GroundAlignment result;
  const Eigen::Vector3d up = plane.head<3>().cast<double>().normalized();
  const double offset = plane[3] / plane.head<3>().cast<double>().norm();
  // Coordinates on the plane: two axes in it, from the point under the pivot.
  const Eigen::Vector3d u = up.unitOrthogonal(), v = up.cross(u);
  const Eigen::Vector3d origin = pivot.cast<double>() - (up.dot(pivot.cast<double>()) + offset) * up;
  std::unordered_map<std::uint64_t, CellFit> cells;
  const Cloud* clouds[2] = {&a, &b};
  const Indices* grounds[2] = {&aGround, &bGround};
  for (int f = 0; f < 2; ++f)
    for (int i : *grounds[f]) {
      const Eigen::Vector3d p = (*clouds[f])[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
      const double x = u.dot(p - origin), y = v.dot(p - origin);
      const Eigen::Vector2d corner(std::floor(x / cell) * cell, std::floor(y / cell) * cell);
      CellFit& fit = cells[cellKey(x, y, cell)];
      fit.corner = corner;
      fit.add(f, x - corner.x(), y - corner.y(), up.dot(p) + offset);
    }
  // Per compared cell: its centre on the plane and how much higher B's ground is there.
  std::vector<Eigen::Vector2d> at;
  std::vector<double> rise, precision;
  for (const auto& [key, fit] : cells) {
    if (fit.count[0] < kMinPerCell || fit.count[1] < kMinPerCell) continue;
    at.push_back(fit.corner + Eigen::Vector2d::Constant(cell / 2));
    const auto [r, variance] = fit.rise();
    rise.push_back(r);
    precision.push_back(1 / variance);
  }
  result.cells = static_cast<int>(at.size());
  if (result.cells < kMinCells) return result;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : at) mean += p;
  mean /= static_cast<double>(at.size());
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
  for (const auto& p : at) spread += (p - mean) * (p - mean).transpose();
  spread /= static_cast<double>(at.size());
  const bool tilts =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(spread).eigenvalues()[0] >= kMinSpread * kMinSpread;
  // rise = c + su * x + sv * y, from the median and reweighted (Geman-McClure), annealed.
  std::vector<double> sorted = rise;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  Eigen::Vector3d fit(sorted[sorted.size() / 2], 0, 0);
  for (int iteration = 0; iteration < 10; ++iteration) {
    const double width = scale * std::max(0.25, std::pow(0.7, iteration));
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (std::size_t n = 0; n < at.size(); ++n) {
      const Eigen::Vector3d x(1, at[n].x(), at[n].y());
      const double r = rise[n] - (tilts ? fit.dot(x) : fit[0]);
      const double w = precision[n] * width * width / (width * width + r * r);
      normal += w * x * x.transpose();
      rhs += w * rise[n] * x;
    }
    if (tilts) {
      fit = normal.ldlt().solve(rhs);
    } else {
      fit = Eigen::Vector3d(rhs[0] / normal(0, 0), 0, 0);
    }
  }
  // B's ground, in the plane's coordinates, is the plane h = c + su x + sv y: turn its normal onto
  // A's about the point above the origin, then lower it by c.
  const Eigen::Vector3d bNormal = (up - fit[1] * u - fit[2] * v).normalized();
  const Eigen::Matrix3d rotation = Eigen::Quaterniond::FromTwoVectors(bNormal, up).toRotationMatrix();
  const Eigen::Vector3d above = origin + fit[0] * up;
  Eigen::Matrix4d& correction = result.correction;
  correction.topLeftCorner<3, 3>() = rotation;
  correction.block<3, 1>(0, 3) = origin - rotation * above;
  return result;
}

}  // namespace dor
