#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace dor::sim {

enum class Shape : uint8_t { Plane, Box, Cylinder, Ellipsoid };

// A solid in its own frame, placed by `pose` (primitive frame -> parent frame).
//   Box:       centred, half extents `half` (m)
//   Cylinder:  axis z, radius half.x(), half height half.z(), capped
//   Ellipsoid: centred, semi-axes `half`
//   Plane:     z = 0, infinite; `half` unused
struct Primitive {
  Shape shape = Shape::Box;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5);
};

// Axis-aligned bounds; `infinite` for planes.
struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  bool infinite = false;

  void extend(const Aabb& other);
};

// Box from its centre, full size (m) and yaw about z (rad).
Primitive makeBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size, double yaw = 0.0);
// Upright cylinder standing on `base` (centre of its bottom cap).
Primitive makeUprightCylinder(const Eigen::Vector3d& base, double radius, double height);
// Cylinder with its axis along the parent's y axis (wheels), centred at `center`.
Primitive makeWheel(const Eigen::Vector3d& center, double radius, double width);
Primitive makeEllipsoid(const Eigen::Vector3d& center, const Eigen::Vector3d& semi_axes);
// Plane through `point` with normal `normal`; the primitive's x axis follows `x_hint`
// projected onto the plane (lane markings are laid out in those coordinates).
Primitive makePlane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                    const Eigen::Vector3d& x_hint = Eigen::Vector3d::UnitX());

// Distance along the ray origin + t * dir (dir unit length) to the first surface with
// t > 1e-6, or +infinity. `normal`, when given, receives the unit surface normal facing the ray.
double intersect(const Primitive& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                 Eigen::Vector3d* normal = nullptr);

// Conservative bounds in the parent frame.
Aabb bounds(const Primitive& p);

// True if `point` (parent frame) lies inside the solid grown by `margin` (m); planes: below.
bool contains(const Primitive& p, const Eigen::Vector3d& point, double margin = 0.0);

}  // namespace dor::sim
