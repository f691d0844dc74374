#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace dor {

// The square cell of `size` holding the plane coordinates (x, y), as one hash key. A point
// absurdly far out (beyond 2^31 cells) shares the outermost cell rather than overflowing.
inline std::uint64_t cellKey(double x, double y, double size) {
  const auto index = [size](double v) {
    return static_cast<std::int32_t>(std::clamp(std::floor(v / size), -2147483648.0, 2147483647.0));
  };
  return (std::uint64_t{static_cast<std::uint32_t>(index(x))} << 32) | static_cast<std::uint32_t>(index(y));
}

}  // namespace dor
