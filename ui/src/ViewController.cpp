#include "dor/ui/ViewController.hpp"

#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <QTimer>
#include <QWidget>
#include <algorithm>
#include <chrono>

#include "dor/core/Pipeline.hpp"
#include "dor/ui/GroundTruth.hpp"
#include "dor/ui/Viewport.hpp"

namespace dor::ui {

ViewController::ViewController(QWidget* viewParent) : QObject(viewParent) {
  link_ = std::make_unique<CameraLink>([this](const std::vector<int>& which) { scheduleRender(which); });
  for (const ViewKind kind : kGridOrder) {
    auto* view = new Viewport(kind, viewParent);
    view->setObjectName(QString("view-") + viewFileName(kind));
    views_[static_cast<std::size_t>(kind)] = view;
    connect(view, &Viewport::pointPicked, this, &ViewController::pointPicked);
    connect(view, &Viewport::clickedEmpty, this, &ViewController::clickedEmpty);
  }
  // Linked in ViewKind order, so that a link index is static_cast<int>(kind).
  for (const auto* view : views_) link_->add(view->renderer());
}

ViewController::~ViewController() {
  // The link observes the views' cameras: it goes before them.
  link_.reset();
}

void ViewController::setPair(std::shared_ptr<const dor::FramePair> pair,
                             std::shared_ptr<const GroundTruth> truth, bool keepCamera) {
  pair_ = std::move(pair);
  truth_ = std::move(truth);
  result_.reset();
  highlight_ = -1;
  marker_ = {};
  autoRanges_ = autoRanges(*pair_);
  if (!keepCamera || !cameraPlaced_) {
    applyCameraPreset(CameraPreset::Home);
    cameraPlaced_ = true;
  }
  refresh();
}

void ViewController::setResult(std::shared_ptr<const dor::PipelineResult> result) {
  result_ = std::move(result);
  refresh();
}

bool ViewController::hasTruth() const {
  return truth_ && truth_->any();
}

SceneData ViewController::sceneData() const {
  return {pair_.get(), result_.get(), truth_.get()};
}

QSize ViewController::viewPixels(ViewKind kind) const {
  const Viewport* v = view(kind);
  const double ratio = v->devicePixelRatioF();
  return {static_cast<int>(v->width() * ratio), static_cast<int>(v->height() * ratio)};
}

ViewStyle ViewController::styleFor(ViewKind kind, QSize pixels) const {
  ViewStyle s = style_;
  s.heightRange = heightOverride_.value_or(autoRanges_.height);
  s.intensityRange = intensityOverride_.value_or(autoRanges_.intensity);
  s.highlightCluster = highlight_;
  s.marker = marker_;
  s.fontSize = fontSizeFor(pixels.width(), pixels.height());
  s.widthPx = pixels.width();
  // An image larger than the view on screen keeps the look of the screen: points grow with it.
  const QSize onScreen = viewPixels(kind);
  if (onScreen.height() > 0 && pixels.height() > onScreen.height())
    s.pointSize = std::min(style_.pointSize * pixels.height() / onScreen.height(), 40.0);
  return s;
}

void ViewController::refresh() {
  if (!pair_) return;
  const auto start = std::chrono::steady_clock::now();
  const SceneData data = sceneData();
  std::vector<int> changed;
  for (auto* v : views_)
    if (v->scene().update(data, styleFor(v->kind(), viewPixels(v->kind()))))
      changed.push_back(static_cast<int>(v->kind()));
  const auto built = std::chrono::steady_clock::now();
  lastSceneMs_ = std::chrono::duration<double, std::milli>(built - start).count();
  for (int i : changed) views_[static_cast<std::size_t>(i)]->render();
  lastRenderMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - built).count();
}

void ViewController::scheduleRender(const std::vector<int>& which) {
  renderQueue_.insert(renderQueue_.end(), which.begin(), which.end());
  if (renderScheduled_) return;
  renderScheduled_ = true;
  QTimer::singleShot(0, this, [this] {
    renderScheduled_ = false;
    auto queue = std::move(renderQueue_);
    renderQueue_.clear();
    std::sort(queue.begin(), queue.end());
    queue.erase(std::unique(queue.begin(), queue.end()), queue.end());
    for (int i : queue) views_[static_cast<std::size_t>(i)]->render();
  });
}

Image ViewController::render(int view, QSize size) const {
  if (!pair_) throw std::runtime_error("nothing to draw yet: open a pair first");
  const SceneData data = sceneData();
  if (view >= 0 && view < kViewCount) {
    const auto kind = static_cast<ViewKind>(view);
    return renderView(kind, data, styleFor(kind, size), cameraState(kind), size.width(), size.height());
  }
  // Each view of the grid is a quarter of the image.
  const QSize quarter(size.width() / 2, size.height() / 2);
  std::array<ViewStyle, kViewCount> styles;
  std::array<CameraState, kViewCount> cameras;
  for (std::size_t k = 0; k < kGridOrder.size(); ++k) {
    styles[k] = styleFor(kGridOrder[k], quarter);
    cameras[k] = cameraState(kGridOrder[k]);
  }
  return renderGrid(data, styles, cameras, size.width(), size.height());
}

// ---------------------------------------------------------------------------------------------
// Style

void ViewController::setHighlight(int clusterId, bool centre, bool redraw) {
  highlight_ = clusterId;
  if (centre && result_ && clusterId >= 0) {
    for (const auto& c : result_->clusters) {
      if (c.id != clusterId) continue;
      const Vec3 at = {c.centroid.x(), c.centroid.y(), c.centroid.z()};
      if (link_->linked()) {
        centredOn(cameraState(ViewKind::A), at).apply(views_[0]->renderer()->GetActiveCamera());
      } else {
        for (auto* v : views_)
          centredOn(CameraState::capture(v->renderer()->GetActiveCamera()), at)
              .apply(v->renderer()->GetActiveCamera());
      }
    }
  }
  if (redraw) refresh();
}

void ViewController::setMarker(const PointRef& point, bool redraw) {
  marker_ = point;
  if (redraw) refresh();
}

void ViewController::setColourMode(ColourMode mode) {
  style_.mode = mode;
  refresh();
}

void ViewController::setPointSize(double size) {
  style_.pointSize = std::clamp(size, 1.0, 10.0);
  refresh();
}

bool ViewController::setColourRange(ColourMode mode, const ValueRange& range) {
  if (!range.automatic && range.hi <= range.lo) return false;
  const std::optional<ValueRange> value = range.automatic ? std::nullopt : std::optional<ValueRange>(range);
  if (mode == ColourMode::Height)
    heightOverride_ = value;
  else if (mode == ColourMode::Intensity)
    intensityOverride_ = value;
  refresh();
  return true;
}

ValueRange ViewController::colourRange(ColourMode mode) const {
  if (mode == ColourMode::Intensity) return intensityOverride_.value_or(autoRanges_.intensity);
  return heightOverride_.value_or(autoRanges_.height);
}

// ---------------------------------------------------------------------------------------------
// Cameras

Vec3 ViewController::sensorOrigin() const {
  if (!pair_) return {0, 0, 0};
  const auto& o = pair_->a.sensor_origin;
  return {o.x(), o.y(), o.z()};
}

void ViewController::applyCameraPreset(CameraPreset preset) {
  const CameraState state = presetCamera(preset, sensorOrigin());
  if (link_->linked())
    state.apply(views_[0]->renderer()->GetActiveCamera(), true);
  else
    for (auto* v : views_) state.apply(v->renderer()->GetActiveCamera(), true);
  scheduleRender({0, 1, 2, 3});
}

void ViewController::setLinked(bool linked) {
  link_->setLinked(linked);
  if (linked) link_->sync(0);
}

bool ViewController::linked() const {
  return link_->linked();
}

CameraState ViewController::cameraState(ViewKind kind) const {
  return CameraState::capture(view(kind)->renderer()->GetActiveCamera());
}

}  // namespace dor::ui
