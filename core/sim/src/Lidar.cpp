#include "dor/sim/Lidar.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

#include "dor/sim/Labels.hpp"
#include "dor/sim/Random.hpp"

namespace dor::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

void appendLinspace(std::vector<double>& out, double from, double to, int n) {
  for (int i = 0; i < n; ++i) out.push_back(from + (to - from) * i / (n - 1));
}

std::vector<double> presetDegrees(int beams) {
  std::vector<double> deg;
  switch (beams) {
    case 16:
      appendLinspace(deg, 15.0, -15.0, 16);
      break;
    case 64:
      appendLinspace(deg, 2.0, -8.33, 32);
      appendLinspace(deg, -8.83, -24.8, 32);
      break;
    case 128:
      appendLinspace(deg, 15.0, 5.6, 16);
      appendLinspace(deg, 5.0, -8.0, 80);
      appendLinspace(deg, -8.55, -25.0, 32);
      break;
    default:
      throw std::invalid_argument("unsupported beam count " + std::to_string(beams) + " (16, 64 or 128)");
  }
  return deg;
}

// Top beam first.
std::vector<double> tableDegrees(const LidarConfig& config) {
  if (config.elevations_deg.empty()) return presetDegrees(config.beams);
  std::vector<double> deg = config.elevations_deg;
  std::sort(deg.begin(), deg.end(), std::greater<>());
  if (deg.size() < 2 || deg.front() == deg.back() || deg.front() > 90.0 || deg.back() < -90.0)
    throw std::invalid_argument("elevations_deg needs at least 2 distinct elevations within +-90 deg");
  return deg;
}

int scaledBeams(const LidarConfig& config, std::size_t table_size) {
  return std::max(2, static_cast<int>(std::lround(table_size * std::sqrt(config.points_scale))));
}

}  // namespace

Eigen::Vector3d rigOrigin(const std::vector<RigSensor>& rig) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& sensor : rig) sum += sensor.pose.translation();
  return sum / static_cast<double>(rig.size() + 1);
}

void validate(const LidarConfig& config) {
  tableDegrees(config);
  if (!(config.points_scale > 0.0 && config.points_scale <= 64.0))
    throw std::invalid_argument("points_scale must be in (0, 64]");
  if (!(config.azimuth_res_deg > 0.0 && config.azimuth_res_deg <= 10.0))
    throw std::invalid_argument("azimuth_res_deg must be in (0, 10]");
  if (!(config.min_range >= 0.0 && config.max_range > config.min_range))
    throw std::invalid_argument("ranges must satisfy 0 <= min_range < max_range");
  if (config.range_noise < 0.0 || config.intensity_noise < 0.0 || config.dropout < 0.0 ||
      config.dropout >= 1.0)
    throw std::invalid_argument("noise must be >= 0 and dropout in [0, 1)");
}

std::vector<double> beamElevations(const LidarConfig& config) {
  validate(config);
  const std::vector<double> preset = tableDegrees(config);
  const int n = scaledBeams(config, preset.size());
  std::vector<double> out(static_cast<std::size_t>(n));
  // Resample by beam index so a denser head keeps the table's uneven spacing.
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) * (preset.size() - 1) / (n - 1);
    const auto k = std::min(static_cast<std::size_t>(u), preset.size() - 2);
    const double f = u - static_cast<double>(k);
    out[static_cast<std::size_t>(i)] = ((1.0 - f) * preset[k] + f * preset[k + 1]) * kDeg;
  }
  return out;
}

int azimuthColumns(const LidarConfig& config) {
  validate(config);
  const double base = 360.0 / config.azimuth_res_deg;
  const std::size_t table_size = tableDegrees(config).size();
  const double scale = config.points_scale * table_size / scaledBeams(config, table_size);
  return std::max(8, static_cast<int>(std::lround(base * scale)));
}

LidarScan scan(const RayCaster& caster, const Eigen::Isometry3d& sensor_pose, const LidarConfig& config,
               uint64_t seed) {
  const std::vector<double> elevations = beamElevations(config);
  const int columns = azimuthColumns(config);
  const int beams = static_cast<int>(elevations.size());
  std::vector<double> cos_az(columns), sin_az(columns);
  for (int c = 0; c < columns; ++c) {
    const double az = 2.0 * M_PI * c / columns;
    cos_az[c] = std::cos(az);
    sin_az[c] = std::sin(az);
  }
  const Eigen::Matrix3d rotation = sensor_pose.linear();

  std::vector<std::vector<Point>> points(beams);
  std::vector<std::vector<uint32_t>> labels(beams);
  auto scanBeam = [&](int b) {
    const double ce = std::cos(elevations[b]), se = std::sin(elevations[b]);
    auto& pts = points[b];
    auto& lbl = labels[b];
    pts.reserve(columns);
    lbl.reserve(columns);
    for (int c = 0; c < columns; ++c) {
      const Eigen::Vector3d local(ce * cos_az[c], ce * sin_az[c], se);
      const auto hit = caster.cast(rotation * local);
      if (!hit || hit->range > config.max_range || hit->range < config.min_range) continue;
      Rng rng(hashKeys(seed, static_cast<uint64_t>(b), static_cast<uint64_t>(c)));
      const double incidence = std::abs(hit->normal.dot(rotation * local));
      const double rel = hit->range / config.max_range;
      double p_drop = config.dropout + 0.12 * rel * rel;
      if (hit->reflectivity < 0.1f) p_drop += 0.15;
      if (incidence < 0.1) p_drop += 0.3;
      const double u_drop = rng.uniform();
      const double range = hit->range + config.range_noise * rng.normal();
      const double i_noise = config.intensity_noise * rng.normal();
      if (u_drop < p_drop) continue;
      const double falloff = 1.0 - 0.35 * rel;
      double intensity = hit->reflectivity * (0.45 + 0.55 * incidence) * falloff + i_noise;
      intensity = std::round(std::clamp(intensity, 0.0, 1.0) * 100.0) / 100.0;  // KITTI's 0.01 steps
      Point p;
      p.x = static_cast<float>(range * local.x());
      p.y = static_cast<float>(range * local.y());
      p.z = static_cast<float>(range * local.z());
      p.intensity = static_cast<float>(intensity);
      pts.push_back(p);
      lbl.push_back(hit->label);
    }
  };

  tbb::parallel_for(0, beams, scanBeam);

  LidarScan out;
  std::size_t total = 0;
  for (const auto& p : points) total += p.size();
  out.cloud->reserve(total);
  out.labels.reserve(total);
  for (int b = 0; b < beams; ++b) {
    out.cloud->insert(out.cloud->end(), points[b].begin(), points[b].end());
    out.labels.insert(out.labels.end(), labels[b].begin(), labels[b].end());
  }
  out.cloud->width = static_cast<uint32_t>(out.cloud->size());
  out.cloud->height = 1;
  out.cloud->is_dense = true;
  return out;
}

}  // namespace dor::sim
