#include "dor/ui/ColourMaps.hpp"

#include <algorithm>
#include <cmath>

namespace dor::ui {
namespace {

// Piecewise-linear map through control colours spaced evenly over [0, 1].
template <std::size_t N>
Rgb interpolate(const std::array<Rgb, N>& stops, double t) {
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * (N - 1);
  const auto i = std::min(static_cast<std::size_t>(t), N - 2);
  const double f = t - static_cast<double>(i);
  Rgb out{};
  for (std::size_t c = 0; c < 3; ++c)
    out[c] = static_cast<std::uint8_t>(std::lround(stops[i][c] + f * (stops[i + 1][c] - stops[i][c])));
  return out;
}

}  // namespace

const char* colourModeName(ColourMode mode) {
  switch (mode) {
    case ColourMode::Height:
      return "height";
    case ColourMode::Intensity:
      return "intensity";
    case ColourMode::Label:
      return "label";
    case ColourMode::Cluster:
      return "cluster";
    case ColourMode::Truth:
      return "ground truth";
    case ColourMode::Outcome:
      return "errors against the truth";
  }
  return "?";
}

Rgb heightColour(double t) {
  // Viridis, sampled.
  static constexpr std::array<Rgb, 6> stops = {
      {{68, 1, 84}, {65, 68, 135}, {42, 120, 142}, {34, 168, 132}, {122, 209, 81}, {253, 231, 37}}};
  return interpolate(stops, t);
}

Rgb intensityColour(double t) {
  // Inferno-like, lifted at the dark end so low returns stay visible on a dark background.
  static constexpr std::array<Rgb, 5> stops = {
      {{50, 40, 90}, {120, 40, 120}, {200, 70, 80}, {245, 150, 30}, {252, 250, 160}}};
  return interpolate(stops, t);
}

Rgb clusterColour(int id) {
  // Tableau 20 without its greys, ordered so that consecutive ids differ in hue. Red is left
  // out: it means "removed" in this tool.
  static constexpr std::array<Rgb, 16> palette = {{{31, 119, 180},
                                                   {255, 187, 120},
                                                   {44, 160, 44},
                                                   {197, 176, 213},
                                                   {255, 127, 14},
                                                   {158, 218, 229},
                                                   {148, 103, 189},
                                                   {152, 223, 138},
                                                   {227, 119, 194},
                                                   {23, 190, 207},
                                                   {188, 189, 34},
                                                   {174, 199, 232},
                                                   {140, 86, 75},
                                                   {247, 182, 210},
                                                   {219, 219, 141},
                                                   {196, 156, 148}}};
  if (id < 0) return colours::kDimmed;
  return palette[static_cast<std::size_t>(id) % palette.size()];
}

Rgb labelColour(std::uint8_t label) {
  switch (label) {
    case 0:
      return {170, 190, 215};  // static
    case 1:
      return {120, 95, 60};  // ground
    case 2:
      return {200, 80, 220};  // noise
    case 3:
      return colours::kRemoved;
  }
  return {255, 255, 255};
}

Rgb truthColour(bool moving) {
  return moving ? colours::kMissed : labelColour(0);
}

Rgb outcomeColour(bool moving, bool removed) {
  if (moving) return removed ? colours::kRemoved : colours::kMissed;
  return removed ? colours::kWronglyRemoved : Rgb{105, 110, 120};
}

ValueRange percentileRange(std::vector<float> values, double lo, double hi) {
  values.erase(std::remove_if(values.begin(), values.end(), [](float v) { return !std::isfinite(v); }),
               values.end());
  if (values.empty()) return {0, 1, true};
  auto at = [&](double pct) {
    const auto k =
        static_cast<std::size_t>(std::lround(pct / 100.0 * static_cast<double>(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    return static_cast<double>(values[k]);
  };
  ValueRange range{at(lo), at(hi), true};
  if (range.hi <= range.lo) range.hi = range.lo + 1;
  return range;
}

}  // namespace dor::ui
