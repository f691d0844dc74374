#pragma once

// Small scenes with known answers, built in the test code.
#include <random>

#include "dor/core/Frame.hpp"

namespace dor::test {

inline void addPlane(Cloud& cloud, float size, float spacing, float z, float noise, std::mt19937& rng,
                     float intensity = 0.2f) {
  std::normal_distribution<float> n(0.f, noise);
  for (float x = -size; x <= size; x += spacing)
    for (float y = -size; y <= size; y += spacing) cloud.push_back(Point{x, y, z + n(rng), intensity});
}

// Surface samples of an axis-aligned box (all six faces) at the given spacing.
inline void addBox(Cloud& cloud, const Eigen::Vector3f& center, const Eigen::Vector3f& size, float spacing,
                   float intensity = 0.5f) {
  const Eigen::Vector3f lo = center - size / 2, hi = center + size / 2;
  for (float x = lo.x(); x <= hi.x() + 1e-4f; x += spacing)
    for (float y = lo.y(); y <= hi.y() + 1e-4f; y += spacing)
      for (float z = lo.z(); z <= hi.z() + 1e-4f; z += spacing) {
        const bool onFace = std::abs(x - lo.x()) < 1e-3f || std::abs(x - hi.x()) < spacing / 2 ||
                            std::abs(y - lo.y()) < 1e-3f || std::abs(y - hi.y()) < spacing / 2 ||
                            std::abs(z - lo.z()) < 1e-3f || std::abs(z - hi.z()) < spacing / 2;
        if (onFace) cloud.push_back(Point{x, y, z, intensity});
      }
}

inline void addOutliers(Cloud& cloud, int count, float extent, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-extent, extent);
  for (int i = 0; i < count; ++i) cloud.push_back(Point{u(rng), u(rng), u(rng) + extent + 5.f, 0.f});
}

inline Frame frameOf(const Cloud& cloud, const std::string& name) {
  Frame f;
  *f.cloud = cloud;
  f.cloud->width = static_cast<std::uint32_t>(cloud.size());
  f.cloud->height = 1;
  f.has_intensity = true;
  f.source = name;
  return f;
}

}  // namespace dor::test
