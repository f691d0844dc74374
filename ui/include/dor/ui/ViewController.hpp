#pragma once

#include <QObject>
#include <QSize>
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "dor/ui/Camera.hpp"
#include "dor/ui/ColourMaps.hpp"
#include "dor/ui/OffscreenRenderer.hpp"
#include "dor/ui/ViewScene.hpp"

class QWidget;

namespace dor {
struct FramePair;
struct PipelineResult;
}  // namespace dor

namespace dor::ui {

struct GroundTruth;
class Viewport;

// The four views and how they look: what they show (the pair, the shown result, the ground
// truth), their style (colour mode and ranges, point size, the selected cluster, the picked
// point's marker), their cameras (presets, linking) and when they are drawn. Screenshots at
// any size go through the same styles.
class ViewController : public QObject {
  Q_OBJECT
 public:
  // Creates the views as children of `viewParent`; the caller lays them out.
  explicit ViewController(QWidget* viewParent);
  ~ViewController() override;

  Viewport* view(ViewKind kind) const { return views_[static_cast<std::size_t>(kind)]; }
  const std::array<Viewport*, kViewCount>& views() const { return views_; }

  // A new pair: colour ranges follow it; the camera goes home unless `keepCamera`.
  void setPair(std::shared_ptr<const dor::FramePair> pair, std::shared_ptr<const GroundTruth> truth,
               bool keepCamera);
  void setResult(std::shared_ptr<const dor::PipelineResult> result);
  bool hasTruth() const;

  // The selected cluster (-1: none), drawn highlighted; `centre` moves the cameras onto it.
  // Without `redraw` the change shows with the next refresh (several changes, one redraw).
  void setHighlight(int clusterId, bool centre, bool redraw = true);
  int highlight() const { return highlight_; }
  // The picked point's marker (index -1: none).
  void setMarker(const PointRef& point, bool redraw = true);
  const PointRef& marker() const { return marker_; }

  void setColourMode(ColourMode mode);
  ColourMode colourMode() const { return style_.mode; }
  void setPointSize(double size);  // clamped to [1, 10]
  double pointSize() const { return style_.pointSize; }
  // A range with automatic = true goes back to the data's percentiles. Returns false (and
  // changes nothing) for an empty range.
  bool setColourRange(ColourMode mode, const ValueRange& range);
  // The range shown for a continuous mode (the override or the automatic one).
  ValueRange colourRange(ColourMode mode) const;

  void applyCameraPreset(CameraPreset preset);
  void setLinked(bool linked);
  bool linked() const;
  CameraState cameraState(ViewKind kind) const;

  // Rebuilds the views whose content changed and draws them now.
  void refresh();
  // Draws these views (ViewKind values) once control returns to the event loop.
  void scheduleRender(const std::vector<int>& which);
  // The style of view `kind` drawn `pixels` large: text follows the size, and so do points
  // when the image is larger than the view on screen.
  ViewStyle styleFor(ViewKind kind, QSize pixels) const;
  // `view` in 0..3 (ViewKind) or -1 for the grid. Throws std::runtime_error.
  Image render(int view, QSize size) const;

  double lastSceneMs() const { return lastSceneMs_; }
  double lastRenderMs() const { return lastRenderMs_; }

 signals:
  void pointPicked(const dor::ui::PointRef& point);
  void clickedEmpty();

 private:
  SceneData sceneData() const;
  Vec3 sensorOrigin() const;
  QSize viewPixels(ViewKind kind) const;

  std::array<Viewport*, kViewCount> views_{};
  std::unique_ptr<CameraLink> link_;
  std::shared_ptr<const dor::FramePair> pair_;
  std::shared_ptr<const GroundTruth> truth_;
  std::shared_ptr<const dor::PipelineResult> result_;
  ViewStyle style_;
  AutoRanges autoRanges_;
  std::optional<ValueRange> heightOverride_, intensityOverride_;
  int highlight_ = -1;
  PointRef marker_;
  std::vector<int> renderQueue_;
  bool renderScheduled_ = false;
  bool cameraPlaced_ = false;
  double lastSceneMs_ = 0, lastRenderMs_ = 0;
};

}  // namespace dor::ui
