#include "dor/sim/Scene.hpp"

#include "dor/sim/Labels.hpp"

namespace dor::sim {

Eigen::Isometry3d SceneObject::poseAt(double t) const {
  Eigen::Isometry3d p = pose;
  p.translation() += velocity * t + 0.5 * t * t * acceleration;
  return p;
}

Aabb SceneObject::localBounds() const {
  Aabb box;
  bool first = true;
  for (const auto& part : parts) {
    const Aabb b = bounds(part.primitive);
    if (first) {
      box = b;
      first = false;
    } else {
      box.extend(b);
    }
  }
  return box;
}

std::vector<WorldPart> Scene::partsAt(double t) const {
  std::vector<WorldPart> out;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto& object = objects[i];
    const Eigen::Isometry3d pose = object.poseAt(t);
    for (const auto& part : object.parts) {
      WorldPart w;
      w.primitive = part.primitive;
      w.primitive.pose = pose * part.primitive.pose;
      w.box = bounds(w.primitive);
      w.label = label::pack(part.semantic, object.instance);
      w.reflectivity = part.reflectivity;
      w.pattern = part.pattern;
      w.object = static_cast<int>(i);
      out.push_back(w);
    }
  }
  return out;
}

void SceneObject::transform(const Eigen::Isometry3d& transform) {
  pose = transform * pose;
  velocity = transform.linear() * velocity;
  acceleration = transform.linear() * acceleration;
}

void Scene::transform(const Eigen::Isometry3d& transform) {
  for (auto& object : objects) object.transform(transform);
}

int Scene::find(const std::string& name) const {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace dor::sim
