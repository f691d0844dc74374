#pragma once

#include <cmath>
#include <cstdint>

namespace dor {

// The square cell of `size` holding the plane coordinates (x, y), as one hash key.
inline std::uint64_t cellKey(double x, double y, double size) {
  const auto i = static_cast<std::int32_t>(std::floor(x / size));
  const auto j = static_cast<std::int32_t>(std::floor(y / size));
  return (std::uint64_t{static_cast<std::uint32_t>(i)} << 32) | static_cast<std::uint32_t>(j);
}

}  // namespace dor
