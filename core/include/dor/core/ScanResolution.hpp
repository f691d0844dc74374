#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/SensorRig.hpp"

namespace dor {

// The angular sampling of a spinning LiDAR around its origin: the step between columns and the
// elevations of its beams. It sizes the range image, the registration's inlier distance and the
// smallest shift that can be measured at a given range.
struct ScanResolution {
  double azimuth_rad = 0.2 * M_PI / 180;  // between columns
  // Beam elevations, ascending (rad). Empty: rows `elevation_rad` apart.
  std::vector<double> beams;
  double elevation_rad = 0.4 * M_PI / 180;  // typical (median) spacing between beams
  std::string source = "default";           // "estimated from the data", "parameters", "default"

  // Spacing between the beams around `elevation` (rad): the local gap of the beam table.
  double lineSpacingAt(double elevation) const;
  // The same in metres, at `offset` from the sensor.
  double lineSpacingAt(const Eigen::Vector3f& offset) const {
    return offset.norm() * lineSpacingAt(std::atan2(offset.z(), std::hypot(offset.x(), offset.y())));
  }
};

// Estimates the resolution from the cloud's own points seen from `origin`: the azimuth step is
// the typical angle between neighbouring points of a beam, the beam spacing the typical angle
// between neighbouring points of one column, and the beam table the sharp peaks of the points'
// elevations where there are such (a sensor whose lasers' offsets blur them, as KITTI's
// HDL-64E, has none). Points nearer than 5 m are left out (that parallax is largest there).
// Falls back to the defaults, saying so in `source`, on too few points.
ScanResolution estimateResolution(const Cloud& cloud, const Indices& indices, const Eigen::Vector3f& origin);

// The resolution a frame is judged with: the estimate, where the parameters do not give one
// (change.visibility.image_azimuth_deg / image_elevation_deg > 0 win, the latter as uniform rows).
ScanResolution resolutionFor(const ScanResolution& estimate, const VisibilityParams& params);

// `pieces` (clusters of `cloud` at `gap`) joined where a point of one lies in the next scan line
// above a point of another, in the same or a neighbouring column, less than `gap` away
// horizontally and less than 1.5 typical line spacings in all: the lines of one surface of a
// sparse scan are farther apart than `gap` (a 16-beam sensor's on a car 15 m away, 0.5 m), while
// objects `gap` apart side by side stay apart. The typical spacing, not the local one: the few
// sparse lines some sensors have at the bottom of their view (a VLP-32C's 9 deg) look at the
// foot of objects, where the line above a kerb is the object's side. Each point is placed in its
// own sensor's scan. The joined clusters hold their indices ascending.
std::vector<Indices> joinAcrossScanLines(const Cloud& cloud, const std::vector<Indices>& pieces,
                                         const FrameSensors& sensors,
                                         const std::vector<ScanResolution>& resolutions, double gap);

}  // namespace dor
