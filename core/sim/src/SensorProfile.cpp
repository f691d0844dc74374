#include "dor/sim/SensorProfile.hpp"

#include <algorithm>
#include <cmath>

#include "FindByName.hpp"

namespace dor::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Elevation tables (deg) as the manufacturers publish them, in laser-id order.
const std::vector<double> kVlp16 = {-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15};
const std::vector<double> kVlp32c = {-25,    -1,    -1.667, -15.639, -11.31, 0,     -0.667, -8.843,
                                     -7.254, 0.333, -0.333, -6.148,  -5.333, 1.333, 0.667,  -4,
                                     -4.667, 1.667, 1,      -3.667,  -3.333, 3.333, 2.333,  -2.667,
                                     -3,     7,     4.667,  -2.333,  -2,     15,    10.333, -1.333};

std::vector<double> uniform(double top, double bottom, int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(top + (bottom - top) * i / (n - 1));
  return out;
}

LidarConfig velodyne(const std::vector<double>& table, double mount_height, double max_range) {
  LidarConfig c;
  c.elevations_deg = table;
  c.azimuth_res_deg = 0.2;  // 600 rpm
  c.range_noise = 0.03;     // +-3 cm typical accuracy
  c.dropout = 0.03;
  c.max_range = max_range;
  c.mount_height = mount_height;
  return c;
}

std::vector<SensorProfile> makeProfiles() {
  std::vector<SensorProfile> out;
  {
    SensorProfile p{
        "hdl-64e", "Velodyne HDL-64E as in KITTI: 64 beams, +2..-24.8 deg, 0.17 deg steps", {}, {}};
    out.push_back(p);  // LidarConfig's defaults are this sensor
  }
  {
    SensorProfile p{"vlp-16",
                    "Velodyne VLP-16: 16 beams, +-15 deg 2 deg apart, 0.2 deg steps",
                    velodyne(kVlp16, 1.9, 100.0),
                    {}};
    p.lidar.dropout = 0.02;
    out.push_back(p);
  }
  out.push_back({"vlp-32c",
                 "Velodyne VLP-32C: 32 beams, +15..-25 deg, 0.33 deg apart near the horizon",
                 velodyne(kVlp32c, 1.9, 200.0),
                 {}});
  {
    // Stacked on one mast: the upper sensor upright, the lower one upside down 0.5 m below and
    // 0.1 m ahead, so that together they cover -25..+25 deg.
    SensorProfile p{"vlp-32c-dual",
                    "two VLP-32C stacked: upright at 2.05 m, inverted 0.5 m below and 0.1 m ahead, one cloud",
                    velodyne(kVlp32c, 2.05, 200.0),
                    {}};
    RigSensor lower;
    lower.lidar = velodyne(kVlp32c, 0.0, 200.0);
    lower.pose.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    lower.pose.translation() = Eigen::Vector3d(0.1, 0.0, -0.5);
    p.rig.push_back(lower);
    out.push_back(p);
  }
  {
    SensorProfile p{"os1-128", "Ouster OS1-128: 128 beams uniform over +-22.5 deg, 2048 columns", {}, {}};
    p.lidar.elevations_deg = uniform(22.5, -22.5, 128);
    p.lidar.azimuth_res_deg = 360.0 / 2048;
    p.lidar.range_noise = 0.025;
    p.lidar.dropout = 0.04;
    p.lidar.max_range = 120.0;
    p.lidar.mount_height = 1.85;
    out.push_back(p);
  }
  return out;
}

}  // namespace

const std::vector<SensorProfile>& sensorProfiles() {
  static const std::vector<SensorProfile> profiles = makeProfiles();
  return profiles;
}

const SensorProfile& sensorProfile(const std::string& name) {
  return findByName(sensorProfiles(), name, "sensor");
}

void applyProfile(const SensorProfile& profile, SceneConfig& config) {
  config.lidar = profile.lidar;
  config.rig = profile.rig;
}

double lineSpacingDeg(const SensorProfile& profile) {
  std::vector<double> elevations = beamElevations(profile.lidar);
  for (const auto& sensor : profile.rig) {
    for (const double e : beamElevations(sensor.lidar)) {
      const Eigen::Vector3d ray = sensor.pose.linear() * Eigen::Vector3d(std::cos(e), 0.0, std::sin(e));
      elevations.push_back(std::asin(std::clamp(ray.z(), -1.0, 1.0)));
    }
  }
  std::sort(elevations.begin(), elevations.end());
  std::vector<double> gaps;
  for (std::size_t i = 1; i < elevations.size(); ++i) {
    const double gap = elevations[i] - elevations[i - 1];
    if (gap > 1e-4 && std::abs(elevations[i]) <= 10.0 * kDeg) gaps.push_back(gap / kDeg);
  }
  if (gaps.empty()) return (elevations.back() - elevations.front()) / kDeg;
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  return gaps[gaps.size() / 2];
}

}  // namespace dor::sim
