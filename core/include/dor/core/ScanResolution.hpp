#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/core/Params.hpp"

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

}  // namespace dor
