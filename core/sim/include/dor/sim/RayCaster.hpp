#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "dor/sim/Scene.hpp"

namespace dor::sim {

struct Hit {
  double range = 0.0;  // m along the unit ray
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, facing the ray
  uint32_t label = 0;                                 // packed, lane markings resolved
  float reflectivity = 0.0f;
  int part = -1;  // index into parts()
};

// First-hit ray casting from one fixed origin. Parts are bucketed by the azimuth interval they
// cover as seen from the origin and sorted by distance, so a ray tests only the parts of its
// bucket that could be nearer than its current hit.
class RayCaster {
 public:
  RayCaster(std::vector<WorldPart> parts, const Eigen::Vector3d& origin, int azimuth_bins = 2048);

  // dir must be unit length.
  std::optional<Hit> cast(const Eigen::Vector3d& dir) const;
  // Tests every part; reference for the accelerated cast.
  std::optional<Hit> castBruteForce(const Eigen::Vector3d& dir) const;

  const Eigen::Vector3d& origin() const { return origin_; }
  const std::vector<WorldPart>& parts() const { return parts_; }

 private:
  struct Candidate {
    double distance;                    // lower bound of the distance from the origin to the part
    double elevation_lo, elevation_hi;  // rad, conservative
    int part;
  };

  std::optional<Hit> finish(int part, double range, const Eigen::Vector3d& dir,
                            const Eigen::Vector3d& normal) const;

  std::vector<WorldPart> parts_;
  Eigen::Vector3d origin_;
  std::vector<int> unbounded_;
  std::vector<std::vector<Candidate>> bins_;
  double bin_width_;
};

}  // namespace dor::sim
