#include "dor/ui/Viewport.hpp"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include <QMouseEvent>

namespace dor::ui {
namespace {

// Trackball camera without VTK's single-key bindings ('e'/'q' quit, 'w' wireframe, 'r' reset,
// ...): the window's own shortcuts handle the keyboard.
class QuietTrackballStyle : public vtkInteractorStyleTrackballCamera {
 public:
  static QuietTrackballStyle* New();
  vtkTypeMacro(QuietTrackballStyle, vtkInteractorStyleTrackballCamera);
  void OnChar() override {}
  void OnKeyPress() override {}
};
vtkStandardNewMacro(QuietTrackballStyle);

}  // namespace

Viewport::Viewport(ViewKind kind, QWidget* parent)
    : QVTKOpenGLNativeWidget(parent),
      kind_(kind),
      window_(vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New()),
      renderer_(vtkSmartPointer<vtkRenderer>::New()) {
  window_->SetMultiSamples(0);
  setRenderWindow(window_);
  renderer_->SetBackground(colours::kBackground[0], colours::kBackground[1], colours::kBackground[2]);
  window_->AddRenderer(renderer_);
  vtkNew<QuietTrackballStyle> style;
  style->SetDefaultRenderer(renderer_);
  window_->GetInteractor()->SetInteractorStyle(style);
  scene_ = std::make_unique<ViewScene>(renderer_, kind);
  setMinimumSize(200, 150);
  setToolTip(viewTitle(kind));
}

vtkRenderer* Viewport::renderer() const {
  return renderer_;
}

Viewport::~Viewport() {
  scene_.reset();
}

void Viewport::render() {
  renderer_->ResetCameraClippingRange();
  window_->Render();
}

QImage Viewport::grabImage() {
  render();
  return grabFramebuffer();
}

void Viewport::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    pressed_ = true;
    pressPos_ = event->pos();
  }
  QVTKOpenGLNativeWidget::mousePressEvent(event);
}

void Viewport::mouseReleaseEvent(QMouseEvent* event) {
  QVTKOpenGLNativeWidget::mouseReleaseEvent(event);
  if (event->button() != Qt::LeftButton || !pressed_) return;
  pressed_ = false;
  if ((event->pos() - pressPos_).manhattanLength() > 4) return;  // a drag turned the camera
  const double ratio = devicePixelRatioF();
  const auto picked = scene_->pick(event->pos().x() * ratio, (height() - 1 - event->pos().y()) * ratio);
  if (picked)
    emit pointPicked(*picked);
  else
    emit clickedEmpty();
}

}  // namespace dor::ui
