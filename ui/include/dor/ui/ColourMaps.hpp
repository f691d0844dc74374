#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

// Colours of the views, as plain functions so that the window, the headless images and the
// tests agree on them. Colours are 8-bit RGB.
namespace dor::ui {

using Rgb = std::array<std::uint8_t, 3>;

// Truth and Outcome need ground truth (SemanticKITTI labels): the true moving points, and the
// result judged against them (true/false positives and negatives).
enum class ColourMode { Height, Intensity, Label, Cluster, Truth, Outcome };
constexpr int kColourModeCount = 6;
const char* colourModeName(ColourMode mode);

// A value range a continuous colour map spans. Auto ranges come from the data's percentiles.
struct ValueRange {
  double lo = 0, hi = 1;
  bool automatic = true;
};

// Continuous maps over t in [0, 1] (clamped): a perceptual blue-green-yellow for height and a
// dark-to-bright one for intensity.
Rgb heightColour(double t);
Rgb intensityColour(double t);
// Categorical palette for clusters: neighbouring ids get clearly different colours.
Rgb clusterColour(int id);
// Per label (dor::PointLabel value): static, ground, noise, dynamic.
Rgb labelColour(std::uint8_t label);
// Ground truth: a truly moving point or not.
Rgb truthColour(bool moving);
// The result against the truth: removed and moving (right), kept and moving (missed), removed
// and static (wrongly removed), kept and static.
Rgb outcomeColour(bool moving, bool removed);

// The fixed colours of the views.
namespace colours {
constexpr Rgb kRemoved = {255, 0, 0};           // removed objects, saturated red
constexpr Rgb kRemovedInB = {255, 150, 0};      // the same objects' boxes in frame B
constexpr Rgb kStaticScene = {150, 150, 150};   // the static scene in the removed view
constexpr Rgb kDimmed = {70, 70, 75};           // ground and noise in the clusters view
constexpr Rgb kHighlight = {255, 255, 0};       // the selected cluster
constexpr Rgb kMarker = {0, 230, 255};          // the picked point
constexpr Rgb kMissed = {255, 0, 255};          // truly moving, kept
constexpr Rgb kWronglyRemoved = {255, 160, 0};  // truly static, removed
constexpr Rgb kAmbiguous = {150, 90, 255};      // a close call, on whichever side (violet)
constexpr std::array<double, 3> kBackground = {0.09, 0.09, 0.11};
}  // namespace colours

// The [lo, hi] percentiles (0..100) of the finite values; {0, 1} when there are none.
ValueRange percentileRange(std::vector<float> values, double lo = 2, double hi = 98);

}  // namespace dor::ui
