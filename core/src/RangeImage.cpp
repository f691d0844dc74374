#include "dor/core/RangeImage.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dor {

namespace {

// rad added to the angular reach of a search: covers float rounding of the angles.
constexpr double kAngleSlack = 1e-5;

// Rows searched above and below a ray for the beam nearest to it: past the widest gap between
// the beams of the sensors DOR knows (VLP-32C: 1.33 deg, four rows of its 0.33-deg spacing).
constexpr int kBeamGapRows = 8;

}  // namespace

RangeImage::RangeImage(const Cloud& cloud, const Indices& indices, const Eigen::Vector3f& origin,
                       const ScanResolution& resolution)
    : origin_(origin), azRes_(resolution.azimuth_rad), elRes_(resolution.elevation_rad) {
  cols_ = static_cast<int>(std::ceil(2 * M_PI / azRes_));
  sphereRows_ = static_cast<int>(std::ceil(M_PI / elRes_)) + 1;
  // Each point's cell over the whole sphere (-1: at the origin), then a counting sort by cell
  // over the rows that hold points.
  std::vector<std::int64_t> cellOfPoint(indices.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, indices.size(), 4096), [&](const auto& range) {
    for (std::size_t k = range.begin(); k < range.end(); ++k) {
      int row, col;
      cellOfPoint[k] = cellOf(cloud[static_cast<std::size_t>(indices[k])].getVector3fMap(), row, col)
                           ? static_cast<std::int64_t>(row) * cols_ + col
                           : -1;
    }
  });
  std::int64_t first = std::numeric_limits<std::int64_t>::max(), last = -1;
  for (const std::int64_t c : cellOfPoint)
    if (c >= 0) first = std::min(first, c), last = std::max(last, c);
  if (last < 0) return;
  firstRow_ = static_cast<int>(first / cols_);
  rowCount_ = static_cast<int>(last / cols_) - firstRow_ + 1;
  const std::int64_t offset = static_cast<std::int64_t>(firstRow_) * cols_;
  cellStart_.assign(static_cast<std::size_t>(rowCount_) * static_cast<std::size_t>(cols_) + 1, 0);
  for (const std::int64_t c : cellOfPoint)
    if (c >= 0) ++cellStart_[static_cast<std::size_t>(c - offset) + 1];
  for (std::size_t c = 1; c < cellStart_.size(); ++c) cellStart_[c] += cellStart_[c - 1];
  const std::size_t n = cellStart_.back();
  x_.resize(n), y_.resize(n), z_.resize(n), range_.resize(n), elevation_.resize(n);
  std::vector<std::uint32_t> next(cellStart_.begin(), cellStart_.end() - 1);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (cellOfPoint[k] < 0) continue;
    const auto c = static_cast<std::size_t>(cellOfPoint[k] - offset);
    const std::uint32_t slot = next[c]++;
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(indices[k])].getVector3fMap();
    x_[slot] = p.x(), y_[slot] = p.y(), z_[slot] = p.z();
    range_[slot] = rangeTo(p);
    elevation_[slot] = elevationOf(p);
  }
}

bool RangeImage::cellOf(const Eigen::Vector3f& p, int& row, int& col) const {
  const Eigen::Vector3f d = p - origin_;
  const float horizontal = std::hypot(d.x(), d.y());
  if (horizontal < 1e-6f && std::abs(d.z()) < 1e-6f) return false;
  const double azimuth = std::atan2(d.y(), d.x()) + M_PI;             // [0, 2pi]
  const double elevation = std::atan2(d.z(), horizontal) + M_PI / 2;  // [0, pi]
  col = static_cast<int>(azimuth / azRes_) % cols_;
  row = std::min(static_cast<int>(elevation / elRes_), sphereRows_ - 1);
  return true;
}

template <class F>
void RangeImage::forEachAround(int row, int col, int window, F&& f) const {
  for (int r = std::max(firstRow_, row - window); r <= std::min(firstRow_ + rowCount_ - 1, row + window); ++r)
    for (int dc = -window; dc <= window; ++dc) {
      const std::size_t c = cell(r, (col + dc + cols_) % cols_);
      for (std::uint32_t i = cellStart_[c]; i < cellStart_[c + 1]; ++i) f(i);
    }
}

template <class Accept>
bool RangeImage::nearestOfFirstRowOnSide(int row, int col, int window, int step, float& range,
                                         float& elevation, Accept&& accept) const {
  const int lastRow = firstRow_ + rowCount_ - 1;
  for (int k = 0, r = row; k <= kBeamGapRows && r >= firstRow_ && r <= lastRow; ++k, r += step) {
    range = INFINITY;
    for (int dc = -window; dc <= window; ++dc) {
      const std::size_t c = cell(r, (col + dc + cols_) % cols_);
      for (std::uint32_t i = cellStart_[c]; i < cellStart_[c + 1]; ++i)
        if (accept(k, elevation_[i]) && range_[i] < range) range = range_[i], elevation = elevation_[i];
    }
    if (std::isfinite(range)) return true;
  }
  return false;
}

float RangeImage::nearestAround(const Eigen::Vector3f& p, int window, float maxOffset) const {
  int row, col;
  if (rowCount_ == 0 || !cellOf(p, row, col)) return INFINITY;
  const float range = rangeTo(p);
  const float elevation = elevationOf(p);
  const float reach = range > maxOffset ? static_cast<float>(std::asin(maxOffset / range) + kAngleSlack)
                                        : static_cast<float>(M_PI);
  float nearest = INFINITY;
  // Only returns whose rays pass within maxOffset of p: a sparse scanner's next beam (2 deg on,
  // 0.8 m off at 23 m) saw another place.
  forEachAround(row, col, window, [&](std::uint32_t i) {
    if (std::abs(elevation_[i] - elevation) <= reach) nearest = std::min(nearest, range_[i]);
  });
  return nearest;
}

float RangeImage::rangeBetweenBeams(const Eigen::Vector3f& p, int window) const {
  int row, col;
  if (rowCount_ == 0 || !cellOf(p, row, col)) return INFINITY;
  const float pElevation = elevationOf(p);
  // p's own row holds both sides, told apart by elevation.
  const auto nearestBeam = [&](int step, float& range, float& elevation) {
    return nearestOfFirstRowOnSide(row, col, window, step, range, elevation, [&](int k, float qElevation) {
      return k > 0 || (step < 0) == (qElevation <= pElevation);
    });
  };
  float below, belowElevation = 0, above, aboveElevation = 0;
  const bool hasBelow = nearestBeam(-1, below, belowElevation);
  const bool hasAbove = nearestBeam(1, above, aboveElevation);
  if (!hasBelow || !hasAbove) return hasBelow ? below : hasAbove ? above : INFINITY;
  if (aboveElevation <= belowElevation) return std::max(below, above);
  // Inverse range, which for a plane is (near enough) linear in elevation: a pavement's range
  // grows ever faster towards the horizon, and a linear blend of ranges would put it beyond.
  const float t = std::clamp((pElevation - belowElevation) / (aboveElevation - belowElevation), 0.f, 1.f);
  return 1 / ((1 - t) / below + t / above);
}

bool RangeImage::narrowerThanAColumn(const Eigen::Vector3f& p, float margin) const {
  int row, col;
  if (rowCount_ == 0 || !cellOf(p, row, col) || row < firstRow_ || row >= firstRow_ + rowCount_) return false;
  const float beyond = rangeTo(p) + margin;
  const float elevation = elevationOf(p);
  // The returns of p's own beam (within half a row of its elevation) in the next column `step`
  // on: some, and all farther.
  const auto fartherBeside = [&](int step) {
    const std::size_t c = cell(row, (col + step + cols_) % cols_);
    bool any = false;
    for (std::uint32_t i = cellStart_[c]; i < cellStart_[c + 1]; ++i)
      if (std::abs(elevation_[i] - elevation) <= 0.5 * elRes_) {
        if (range_[i] <= beyond) return false;
        any = true;
      }
    return any;
  };
  return fartherBeside(-1) && fartherBeside(1);
}

bool RangeImage::narrowerThanARow(const Eigen::Vector3f& p, float margin) const {
  int row, col;
  if (rowCount_ == 0 || !cellOf(p, row, col) || row < firstRow_ || row >= firstRow_ + rowCount_) return false;
  const float beyond = rangeTo(p) + margin;
  const float elevation = elevationOf(p);
  // The nearest return of the first beam on the side `step` points to, in p's column (p's own
  // beam, within half a row of its elevation, is not one): farther. None within kBeamGapRows
  // says nothing (the sky, or a sparse sensor's next beam farther off).
  const auto fartherBeam = [&](int step) {
    float nearest = INFINITY, nearestElevation = 0;
    return nearestOfFirstRowOnSide(row, col, 0, step, nearest, nearestElevation,
                                   [&](int, float qElevation) {
                                     return (qElevation - elevation) * static_cast<float>(step) >
                                            0.5 * elRes_;
                                   }) &&
           nearest > beyond;
  };
  return fartherBeam(-1) && fartherBeam(1);
}

float RangeImage::nearestRayOffset(const Eigen::Vector3f& p, int window) const {
  int row, col;
  if (rowCount_ == 0 || !cellOf(p, row, col)) return INFINITY;
  const float elevation = elevationOf(p);
  float nearest = INFINITY;
  forEachAround(row, col, window,
                [&](std::uint32_t i) { nearest = std::min(nearest, std::abs(elevation_[i] - elevation)); });
  return rangeTo(p) * nearest;
}

bool RangeImage::hasPointWithin(const Eigen::Vector3f& p, float distance) const {
  if (x_.empty()) return false;
  const float radius2 = distance * distance;
  const auto anyIn = [&](std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t i = begin; i < end; ++i) {
      const float dx = p.x() - x_[i], dy = p.y() - y_[i], dz = p.z() - z_[i];
      if (dx * dx + dy * dy + dz * dz < radius2) return true;
    }
    return false;
  };
  // A point within `distance` of p is seen from the origin at most asin(distance / range) away
  // from p's direction: that many rows up and down, and, at the steepest elevation reached, the
  // azimuths whose chord is that short.
  const Eigen::Vector3f d = p - origin_;
  const double range = d.norm();
  if (!(range > distance * (1 + 1e-4))) return anyIn(0, static_cast<std::uint32_t>(x_.size()));
  const double reach = std::asin(distance / range) + kAngleSlack;
  const float horizontal = std::hypot(d.x(), d.y());
  const double elevation = std::atan2(d.z(), horizontal);
  const int rowLo =
      std::max(firstRow_, static_cast<int>(std::floor((elevation + M_PI / 2 - reach) / elRes_)));
  const int rowHi = std::min({firstRow_ + rowCount_ - 1, sphereRows_ - 1,
                              static_cast<int>(std::floor((elevation + M_PI / 2 + reach) / elRes_))});
  if (rowLo > rowHi) return false;
  const double steepest = std::abs(elevation) + reach;
  double halfWidth = M_PI;
  if (steepest < M_PI / 2) {
    const double s = std::sin(reach / 2) / std::cos(steepest);
    if (s < 1) halfWidth = 2 * std::asin(s) + kAngleSlack;
  }
  int colLo = 0, count = cols_;
  if (halfWidth < M_PI) {
    const double azimuth = std::atan2(d.y(), d.x()) + M_PI;
    // One column more on each side: the last column is narrower than azRes_, so an azimuth past
    // 2pi or below 0 lands up to one column off when wrapped.
    const int lo = static_cast<int>(std::floor((azimuth - halfWidth) / azRes_)) - 1;
    count = std::min(cols_, static_cast<int>(std::floor((azimuth + halfWidth) / azRes_)) + 1 - lo + 1);
    colLo = (lo % cols_ + cols_) % cols_;
  }
  const auto rowHas = [&](int r) {
    const int end = colLo + count;
    if (end <= cols_) return anyIn(cellStart_[cell(r, colLo)], cellStart_[cell(r, end)]);
    return anyIn(cellStart_[cell(r, colLo)], cellStart_[cell(r, cols_)]) ||
           anyIn(cellStart_[cell(r, 0)], cellStart_[cell(r, end - cols_)]);
  };
  // The row of p first: a matched point is most often found there.
  const int centre = std::clamp(static_cast<int>((elevation + M_PI / 2) / elRes_), rowLo, rowHi);
  for (int offset = 0; centre - offset >= rowLo || centre + offset <= rowHi; ++offset) {
    if (centre - offset >= rowLo && rowHas(centre - offset)) return true;
    if (offset > 0 && centre + offset <= rowHi && rowHas(centre + offset)) return true;
  }
  return false;
}

SensorImages::SensorImages(const Cloud& cloud, const Indices& indices, const FrameSensors& sensors,
                           const std::vector<ScanResolution>& resolutions) {
  const std::vector<Indices> bySensor = sensors.split(indices);
  images_.reserve(sensors.count());
  for (std::size_t s = 0; s < sensors.count(); ++s)
    images_.emplace_back(cloud, bySensor[s], sensors.origins[s], resolutions[s]);
}

bool SensorImages::hasPointWithin(const Eigen::Vector3f& p, float distance) const {
  return std::any_of(images_.begin(), images_.end(),
                     [&](const RangeImage& image) { return image.hasPointWithin(p, distance); });
}

}  // namespace dor
