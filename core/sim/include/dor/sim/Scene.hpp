#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "dor/sim/Geometry.hpp"

namespace dor::sim {

// Lane markings paint lines on a road plane in its own (x along the street, y across) frame.
enum class Pattern : uint8_t { None, LaneMarkings };

// One solid of an object, in the object's frame.
struct Part {
  Primitive primitive;
  uint16_t semantic = 0;      // SemanticKITTI class of the points it returns
  float reflectivity = 0.3f;  // [0, 1], before incidence and range falloff
  Pattern pattern = Pattern::None;
};

// A rigid object moving at constant acceleration (zero velocity and acceleration for static ones).
struct SceneObject {
  std::string name;       // unique; scripted objects have fixed names (see StreetScene.hpp)
  uint16_t instance = 0;  // 0 for ground surfaces (road, sidewalk, terrain)
  uint16_t semantic = 0;  // class of the object as a whole
  bool moving = false;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // object -> scene frame at t = 0
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s, scene frame, at t = 0
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2, scene frame
  std::vector<Part> parts;

  Eigen::Isometry3d poseAt(double t) const;  // t in s
  Aabb localBounds() const;                  // over all parts, object frame
  // Re-expresses the object in another frame: new = transform * old.
  void transform(const Eigen::Isometry3d& transform);
};

// A part placed in the scene frame at one instant, ready for ray casting.
struct WorldPart {
  Primitive primitive;
  Aabb box;
  uint32_t label = 0;  // packed class | instance << 16
  float reflectivity = 0.3f;
  Pattern pattern = Pattern::None;
  int object = -1;  // index into Scene::objects
};

struct Scene {
  std::vector<SceneObject> objects;

  std::vector<WorldPart> partsAt(double t) const;
  // Re-expresses the whole scene in another frame: new = transform * old.
  void transform(const Eigen::Isometry3d& transform);
  // Index of the object with this name, or -1.
  int find(const std::string& name) const;
};

}  // namespace dor::sim
