#pragma once

#include <QVTKOpenGLNativeWidget.h>
#include <vtkSmartPointer.h>
#include <QImage>
#include <QPoint>
#include <memory>

#include "dor/ui/ViewScene.hpp"

class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace dor::ui {

// One of the window's four views: a QVTKOpenGLNativeWidget with its own
// vtkGenericOpenGLRenderWindow and renderer, drawn through a ViewScene.
class Viewport : public QVTKOpenGLNativeWidget {
  Q_OBJECT
 public:
  explicit Viewport(ViewKind kind, QWidget* parent = nullptr);
  ~Viewport() override;

  ViewKind kind() const { return kind_; }
  vtkRenderer* renderer() const;
  ViewScene& scene() { return *scene_; }
  // Redraws now (fits the clipping range to the props first).
  void render();
  // The view as shown, for tests; renders first.
  QImage grabImage();

 signals:
  // A click (press and release without dragging) on a shown point.
  void pointPicked(const dor::ui::PointRef& point);
  void clickedEmpty();

 protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  ViewKind kind_;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  std::unique_ptr<ViewScene> scene_;
  QPoint pressPos_;
  bool pressed_ = false;
};

}  // namespace dor::ui
