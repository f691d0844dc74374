#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>

#include "dor/ui/ColourMaps.hpp"

class vtkRenderer;

namespace dor {
struct FramePair;
struct PipelineResult;
}  // namespace dor

namespace dor::ui {

struct GroundTruth;

// The four views of the tool.
enum class ViewKind { A, B, Clusters, Removed };
constexpr int kViewCount = 4;
const char* viewTitle(ViewKind kind);
const char* viewFileName(ViewKind kind);  // "a", "b", "clusters", "removed"
// Colour modes apply to the two cloud views; the other two have one fixed scheme.
bool viewHasColourModes(ViewKind kind);

// What the views show. Pointers are borrowed for the duration of update().
struct SceneData {
  const dor::FramePair* pair = nullptr;
  const dor::PipelineResult* result = nullptr;  // null until the first run
  const GroundTruth* truth = nullptr;           // null or empty when there is none
};

// A point shown in a view, as an index into its frame's ORIGINAL input.
struct PointRef {
  int frame = 0;  // 0: A, 1: B
  int index = -1;
  bool operator==(const PointRef& o) const { return frame == o.frame && index == o.index; }
};

struct ViewStyle {
  ColourMode mode = ColourMode::Height;
  ValueRange heightRange{-2.5, 1.5, true};  // m, resolved by the caller (see autoRanges)
  ValueRange intensityRange{0, 1, true};
  double pointSize = 2;
  int fontSize = 15;          // px, legend and title
  int highlightCluster = -1;  // cluster id, -1 for none
  PointRef marker;            // the picked point, marked in every view (index -1: none)
  int widthPx = 0;            // the view's width: a longer title wraps (0: never)
  bool legend = true;
  bool title = true;
};

// The palette index of each cluster's colour: its id, or for a cluster of B tracked to one of
// A, that one's, so that one object has one colour in both frames.
std::unordered_map<int, int> clusterColourIds(const dor::PipelineResult& result);

// Auto colour ranges from frame A: 2nd to 98th percentile of height and intensity.
struct AutoRanges {
  ValueRange height, intensity;
};
AutoRanges autoRanges(const dor::FramePair& pair);

// Builds and updates one view's props in a renderer. Knows nothing of widgets: the window and
// the offscreen renderer draw through it.
class ViewScene {
 public:
  ViewScene(vtkRenderer* renderer, ViewKind kind);
  ~ViewScene();
  ViewScene(const ViewScene&) = delete;
  ViewScene& operator=(const ViewScene&) = delete;

  ViewKind kind() const { return kind_; }
  // Rebuilds the props when what this view shows has changed; returns whether it did (the
  // caller then redraws). A decision change, say, leaves the cloud views as they are.
  bool update(const SceneData& data, const ViewStyle& style);
  void invalidate() { fingerprint_ = 0; }
  // The point under display position (x, y) (VTK display coordinates: origin bottom left,
  // device pixels), within a few pixels.
  std::optional<PointRef> pick(double x, double y) const;
  // The original point behind a shown point id; for tests of the index map.
  PointRef pointRef(long long shownId) const;
  long long shownPoints() const;

 private:
  struct Impl;
  std::size_t contentFingerprint(const SceneData& data, const ViewStyle& style) const;
  ViewKind kind_;
  std::size_t fingerprint_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dor::ui
