#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/core/ScanResolution.hpp"
#include "dor/core/SensorRig.hpp"

namespace dor {

// A scan's points binned by their direction from the sensor: a spherical range image around an
// origin, cells one azimuth step wide and one typical beam spacing high. Uniform rows, also for a
// sensor whose beams are not: a lookup then finds nothing between sparse beams (no evidence)
// rather than a return a degree away (wrong evidence).
// The points are stored sorted by cell, row by row, so that a run of cells along a row is a run
// of points: a neighbour query in the scan's own structure reads a few contiguous runs instead of
// searching a tree. The change stage asks both of its questions of one image of the other frame.
class RangeImage {
 public:
  RangeImage(const Cloud& cloud, const Indices& indices, const Eigen::Vector3f& origin,
             const ScanResolution& resolution);

  // Nearest return among the cells within `window` cells of the direction to `p`, of their
  // returns only those whose rays pass within `maxOffset` (m) of p in elevation; +inf when there
  // is none.
  float nearestAround(const Eigen::Vector3f& p, int window, float maxOffset) const;
  float rangeTo(const Eigen::Vector3f& p) const { return (p - origin_).norm(); }
  // The width of one azimuth step (m) at the range of `p`: the place one sample of the scan takes.
  float sampleWidthAt(const Eigen::Vector3f& p) const { return rangeTo(p) * static_cast<float>(azRes_); }
  float elevationOf(const Eigen::Vector3f& p) const {
    const Eigen::Vector3f d = p - origin_;
    return std::atan2(d.z(), std::hypot(d.x(), d.y()));
  }
  // The range the image would hold right at the direction to `p`: interpolated (its inverse) in
  // elevation between the nearest returns below and above it (within `window` columns, in the first rows
  // holding one each way); the one side's where only one holds one, +inf where neither does.
  // Where the beams are sparser than the rows, no ray may pass right through p's place, and of a
  // surface seen at a grazing angle (a pavement) the beam below returns nearer, the one above
  // farther: neither alone says whether the place is empty.
  float rangeBetweenBeams(const Eigen::Vector3f& p, int window) const;
  // Whether `p` (one of the image's points) lies on a surface narrower than a column: the returns
  // of its own beam in the next column each way are all farther than p by `margin` (a pole or a
  // sign at range, between whose columns another scan's rays see past it though nothing moved).
  bool narrowerThanAColumn(const Eigen::Vector3f& p, float margin) const;
  // Whether `p` (one of the image's points) lies on a surface narrower than a row: the nearest
  // beams below and above its own in its column both returned farther than p by `margin` (a
  // canopy or a car's bumper that one line of a sparse scanner hits).
  bool narrowerThanARow(const Eigen::Vector3f& p, float margin) const;
  // How far (m, at p's range) the nearest of the rays within `window` cells of the direction to
  // `p` passes above or below it; +inf when the cells hold none.
  float nearestRayOffset(const Eigen::Vector3f& p, int window) const;
  // Whether a point of the image lies nearer than `distance` to `p` (squared distances compared
  // in float, as PointIndex::nearestWithin decides). Exact: it reads every cell in the directions
  // a point that near can have.
  bool hasPointWithin(const Eigen::Vector3f& p, float distance) const;

 private:
  // The cell of the direction to `p`, row counted over the whole sphere; false at the origin.
  bool cellOf(const Eigen::Vector3f& p, int& row, int& col) const;
  // A stored cell by its row over the whole sphere; col == cols_ is the next row's first.
  std::size_t cell(int row, int col) const {
    return static_cast<std::size_t>(row - firstRow_) * static_cast<std::size_t>(cols_) +
           static_cast<std::size_t>(col);
  }

  // Calls f(i) for each return in the cells within `window` rows and columns of (row, col).
  template <class F>
  void forEachAround(int row, int col, int window, F&& f) const;
  // The nearest of the returns that accept(k, elevation) takes, within `window` columns of col,
  // in the first row holding one of the rows row, row + step, ... (k counts them): its range and
  // elevation; false when none within kBeamGapRows rows.
  template <class Accept>
  bool nearestOfFirstRowOnSide(int row, int col, int window, int step, float& range, float& elevation,
                               Accept&& accept) const;

  Eigen::Vector3f origin_;
  double azRes_, elRes_;
  int cols_ = 0, sphereRows_ = 0;         // over the whole sphere
  int firstRow_ = 0, rowCount_ = 0;       // the rows stored: those holding points
  std::vector<std::uint32_t> cellStart_;  // per stored cell, and one past the last
  std::vector<float> x_, y_, z_;          // the points, by cell
  std::vector<float> range_, elevation_;  // of each point from the origin (rad), by cell
};

// What a frame saw, as one range image per sensor of that sensor's own points around its own
// origin: a place is judged along each sensor's ray to it, not along a ray from a point between
// the sensors of a rig (a parallax that turns a static surface into one "seen through").
class SensorImages {
 public:
  // `resolutions`: per sensor of `sensors`.
  SensorImages(const Cloud& cloud, const Indices& indices, const FrameSensors& sensors,
               const std::vector<ScanResolution>& resolutions);
  const std::vector<RangeImage>& images() const { return images_; }
  // Whether any sensor's image holds a point nearer than `distance` to `p`.
  bool hasPointWithin(const Eigen::Vector3f& p, float distance) const;

 private:
  std::vector<RangeImage> images_;
};

}  // namespace dor
