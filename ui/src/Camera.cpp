#include "dor/ui/Camera.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkRenderer.h>

#include <cmath>

namespace dor::ui {

CameraState CameraState::capture(vtkCamera* camera) {
  CameraState s;
  camera->GetPosition(s.position.data());
  camera->GetFocalPoint(s.focal.data());
  camera->GetViewUp(s.up.data());
  s.viewAngle = camera->GetViewAngle();
  s.parallel = camera->GetParallelProjection() != 0;
  s.parallelScale = camera->GetParallelScale();
  return s;
}

void CameraState::apply(vtkCamera* camera, bool orthogonalize) const {
  camera->SetPosition(position.data());
  camera->SetFocalPoint(focal.data());
  camera->SetViewUp(up.data());
  camera->SetViewAngle(viewAngle);
  camera->SetParallelProjection(parallel);
  camera->SetParallelScale(parallelScale);
  if (orthogonalize) camera->OrthogonalizeViewUp();
}

bool CameraState::operator==(const CameraState& o) const {
  auto near = [](const Vec3& a, const Vec3& b) {
    return std::abs(a[0] - b[0]) < 1e-9 && std::abs(a[1] - b[1]) < 1e-9 && std::abs(a[2] - b[2]) < 1e-9;
  };
  return near(position, o.position) && near(focal, o.focal) && near(up, o.up) && viewAngle == o.viewAngle &&
         parallel == o.parallel && parallelScale == o.parallelScale;
}

CameraState presetCamera(CameraPreset preset, const Vec3& o) {
  CameraState s;
  auto at = [&](double x, double y, double z) { return Vec3{o[0] + x, o[1] + y, o[2] + z}; };
  switch (preset) {
    case CameraPreset::Home:
      s.position = at(-14, 0, 19);
      s.focal = at(26, 0, -3);
      s.up = {1, 0, 1};
      s.viewAngle = 45;
      break;
    case CameraPreset::Top:
      // 30 deg view angle: +-40 m vertically at 150 m.
      s.position = at(0, 0, 150);
      s.focal = at(0, 0, 0);
      s.up = {1, 0, 0};
      s.viewAngle = 30;
      break;
    case CameraPreset::Side:
      s.position = at(0, 150, 10);
      s.focal = at(0, 0, -1);
      s.up = {0, 0, 1};
      s.viewAngle = 30;
      break;
    case CameraPreset::Front:
      s.position = at(-12, 0, 3);
      s.focal = at(30, 0, -1);
      s.up = {0, 0, 1};
      s.viewAngle = 50;
      break;
  }
  return s;
}

CameraState centredOn(const CameraState& state, const Vec3& point) {
  CameraState s = state;
  for (int k = 0; k < 3; ++k) {
    const double d = point[static_cast<std::size_t>(k)] - state.focal[static_cast<std::size_t>(k)];
    s.focal[static_cast<std::size_t>(k)] += d;
    s.position[static_cast<std::size_t>(k)] += d;
  }
  return s;
}

CameraLink::CameraLink(std::function<void(const std::vector<int>&)> changed) : changed_(std::move(changed)) {}

CameraLink::~CameraLink() {
  for (std::size_t i = 0; i < cameras_.size(); ++i) cameras_[i]->RemoveObserver(tags_[i]);
  for (auto* c : cameras_) c->UnRegister(nullptr);
}

int CameraLink::add(vtkRenderer* renderer) {
  const int index = static_cast<int>(renderers_.size());
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->Register(nullptr);
  auto* command = vtkCallbackCommand::New();
  struct Data {
    CameraLink* link;
    int index;
  };
  auto* data = new Data{this, index};
  command->SetClientData(data);
  command->SetClientDataDeleteCallback([](void* d) { delete static_cast<Data*>(d); });
  command->SetCallback([](vtkObject*, unsigned long, void* client, void*) {
    auto* d = static_cast<Data*>(client);
    d->link->modified(d->index);
  });
  tags_.push_back(camera->AddObserver(vtkCommand::ModifiedEvent, command));
  command->Delete();
  renderers_.push_back(renderer);
  cameras_.push_back(camera);
  if (index == 0) last_ = CameraState::capture(camera);
  return index;
}

void CameraLink::setLinked(bool linked) {
  linked_ = linked;
}

void CameraLink::modified(int source) {
  if (copying_ || !linked_) return;
  const CameraState now = CameraState::capture(cameras_[static_cast<std::size_t>(source)]);
  // Clipping-range updates also modify a camera; only a change of the shared state counts.
  if (now == last_) return;
  sync(source);
}

void CameraLink::sync(int source) {
  const CameraState state = CameraState::capture(cameras_[static_cast<std::size_t>(source)]);
  last_ = state;
  if (!linked_) return;
  std::vector<int> others;
  copying_ = true;
  for (std::size_t i = 0; i < cameras_.size(); ++i) {
    if (static_cast<int>(i) == source) continue;
    state.apply(cameras_[i]);
    others.push_back(static_cast<int>(i));
  }
  copying_ = false;
  if (changed_ && !others.empty()) changed_(others);
}

}  // namespace dor::ui
