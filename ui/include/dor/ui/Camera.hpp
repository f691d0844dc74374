#pragma once

#include <array>
#include <functional>
#include <vector>

class vtkCamera;
class vtkRenderer;

namespace dor::ui {

using Vec3 = std::array<double, 3>;

// The part of a camera that linked views share. Clipping ranges are not shared: each renderer
// fits its own to its props.
struct CameraState {
  Vec3 position{-20, 0, 22}, focal{18, 0, -2}, up{0, 0, 1};
  double viewAngle = 40;  // deg
  bool parallel = false;
  double parallelScale = 40;

  static CameraState capture(vtkCamera* camera);
  // Exact copy; `orthogonalize` fixes a view-up that is not perpendicular (presets).
  void apply(vtkCamera* camera, bool orthogonalize = false) const;
  bool operator==(const CameraState& o) const;
  bool operator!=(const CameraState& o) const { return !(*this == o); }
};

// Standard views around the sensor at `origin` (frame A: x forward, y left, z up):
//   Home  perspective from above and behind the sensor, looking forward
//   Top   straight down, forward up on screen, ~+-40 m around the sensor
//   Side  from the left (+y), looking across
//   Front from behind at the sensor's height, looking forward along +x
enum class CameraPreset { Home, Top, Side, Front };
CameraState presetCamera(CameraPreset preset, const Vec3& origin);
// Moves the camera so that it looks at `point` from the same direction and distance.
CameraState centredOn(const CameraState& state, const Vec3& point);

// Keeps the cameras of several renderers in step: a change of one (through interaction or
// code) is copied to the others, then `changed` is told which views to redraw. Copying camera
// state, rather than sharing one vtkCamera, keeps views of different aspect ratios undistorted.
class CameraLink {
 public:
  explicit CameraLink(std::function<void(const std::vector<int>&)> changed);
  ~CameraLink();
  CameraLink(const CameraLink&) = delete;
  CameraLink& operator=(const CameraLink&) = delete;

  int add(vtkRenderer* renderer);
  void setLinked(bool linked);
  bool linked() const { return linked_; }
  // Copies view `source`'s camera to the others now (when linked).
  void sync(int source);

 private:
  void modified(int source);
  std::function<void(const std::vector<int>&)> changed_;
  std::vector<vtkRenderer*> renderers_;
  std::vector<unsigned long> tags_;
  std::vector<vtkCamera*> cameras_;
  CameraState last_;
  bool linked_ = true, copying_ = false;
};

}  // namespace dor::ui
