#include "dor/sim/Geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dor::sim {
namespace {

constexpr double kEps = 1e-6;
constexpr double kTiny = 1e-12;
constexpr double kInf = std::numeric_limits<double>::infinity();

double hitPlane(const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d& n) {
  if (std::abs(d.z()) < kTiny) return kInf;
  const double t = -o.z() / d.z();
  if (t <= kEps) return kInf;
  n = Eigen::Vector3d::UnitZ();
  return t;
}

double hitBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h,
              Eigen::Vector3d& n) {
  double t_near = -kInf, t_far = kInf;
  int axis_near = 0, axis_far = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < kTiny) {
      if (std::abs(o[i]) > h[i]) return kInf;
      continue;
    }
    const double inv = 1.0 / d[i];
    double t1 = (-h[i] - o[i]) * inv, t2 = (h[i] - o[i]) * inv;
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_near) t_near = t1, axis_near = i;
    if (t2 < t_far) t_far = t2, axis_far = i;
    if (t_near > t_far) return kInf;
  }
  if (t_far <= kEps) return kInf;
  const bool outside = t_near > kEps;
  n = Eigen::Vector3d::Zero();
  n[outside ? axis_near : axis_far] = 1.0;
  return outside ? t_near : t_far;
}

double hitCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double hz,
                   Eigen::Vector3d& n) {
  double best = kInf;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > kTiny) {
    const double b = 2.0 * (o.x() * d.x() + o.y() * d.y());
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) {
      const double s = std::sqrt(disc);
      for (const double t : {(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)}) {
        if (t > kEps && std::abs(o.z() + t * d.z()) <= hz) {
          best = t;
          n = Eigen::Vector3d(o.x() + t * d.x(), o.y() + t * d.y(), 0.0) / r;
          break;
        }
      }
    }
  }
  if (std::abs(d.z()) > kTiny) {
    for (const double cap : {-hz, hz}) {
      const double t = (cap - o.z()) / d.z();
      if (t <= kEps || t >= best) continue;
      const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
      if (x * x + y * y <= r * r) {
        best = t;
        n = Eigen::Vector3d::UnitZ();
      }
    }
  }
  return best;
}

double hitEllipsoid(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h,
                    Eigen::Vector3d& n) {
  const Eigen::Vector3d os = o.cwiseQuotient(h), ds = d.cwiseQuotient(h);
  const double a = ds.squaredNorm(), b = 2.0 * os.dot(ds), c = os.squaredNorm() - 1.0;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return kInf;
  const double s = std::sqrt(disc);
  double t = (-b - s) / (2.0 * a);
  if (t <= kEps) t = (-b + s) / (2.0 * a);
  if (t <= kEps) return kInf;
  n = (o + t * d).cwiseQuotient(h.cwiseProduct(h)).normalized();
  return t;
}

}  // namespace

void Aabb::extend(const Aabb& other) {
  lo = lo.cwiseMin(other.lo);
  hi = hi.cwiseMax(other.hi);
  infinite = infinite || other.infinite;
}

Primitive makeBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size, double yaw) {
  Primitive p;
  p.shape = Shape::Box;
  p.pose.translation() = center;
  p.pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.half = 0.5 * size;
  return p;
}

Primitive makeUprightCylinder(const Eigen::Vector3d& base, double radius, double height) {
  Primitive p;
  p.shape = Shape::Cylinder;
  p.pose.translation() = base + Eigen::Vector3d(0, 0, 0.5 * height);
  p.half = Eigen::Vector3d(radius, radius, 0.5 * height);
  return p;
}

Primitive makeWheel(const Eigen::Vector3d& center, double radius, double width) {
  Primitive p;
  p.shape = Shape::Cylinder;
  p.pose.translation() = center;
  p.pose.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  p.half = Eigen::Vector3d(radius, radius, 0.5 * width);
  return p;
}

Primitive makeEllipsoid(const Eigen::Vector3d& center, const Eigen::Vector3d& semi_axes) {
  Primitive p;
  p.shape = Shape::Ellipsoid;
  p.pose.translation() = center;
  p.half = semi_axes;
  return p;
}

Primitive makePlane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                    const Eigen::Vector3d& x_hint) {
  Primitive p;
  p.shape = Shape::Plane;
  const Eigen::Vector3d z = normal.normalized();
  const Eigen::Vector3d x = (x_hint - x_hint.dot(z) * z).normalized();
  p.pose.linear().col(0) = x;
  p.pose.linear().col(1) = z.cross(x);
  p.pose.linear().col(2) = z;
  p.pose.translation() = point;
  return p;
}

double intersect(const Primitive& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                 Eigen::Vector3d* normal) {
  const Eigen::Matrix3d& r = p.pose.linear();
  const Eigen::Vector3d o = r.transpose() * (origin - p.pose.translation());
  const Eigen::Vector3d d = r.transpose() * dir;
  Eigen::Vector3d n;
  double t = kInf;
  switch (p.shape) {
    case Shape::Plane:
      t = hitPlane(o, d, n);
      break;
    case Shape::Box:
      t = hitBox(o, d, p.half, n);
      break;
    case Shape::Cylinder:
      t = hitCylinder(o, d, p.half.x(), p.half.z(), n);
      break;
    case Shape::Ellipsoid:
      t = hitEllipsoid(o, d, p.half, n);
      break;
  }
  if (normal && t < kInf) {
    *normal = r * n;
    if (normal->dot(dir) > 0.0) *normal = -*normal;
  }
  return t;
}

Aabb bounds(const Primitive& p) {
  Aabb box;
  if (p.shape == Shape::Plane) {
    box.infinite = true;
    box.lo = Eigen::Vector3d::Constant(-kInf);
    box.hi = Eigen::Vector3d::Constant(kInf);
    return box;
  }
  const Eigen::Vector3d local =
      p.shape == Shape::Cylinder ? Eigen::Vector3d(p.half.x(), p.half.x(), p.half.z()) : p.half;
  const Eigen::Vector3d extent = p.pose.linear().cwiseAbs() * local;
  box.lo = p.pose.translation() - extent;
  box.hi = p.pose.translation() + extent;
  return box;
}

bool contains(const Primitive& p, const Eigen::Vector3d& point, double margin) {
  const Eigen::Vector3d q = p.pose.inverse() * point;
  switch (p.shape) {
    case Shape::Plane:
      return q.z() <= margin;
    case Shape::Box:
      return (q.cwiseAbs() - p.half).maxCoeff() <= margin;
    case Shape::Cylinder:
      return std::hypot(q.x(), q.y()) <= p.half.x() + margin && std::abs(q.z()) <= p.half.z() + margin;
    case Shape::Ellipsoid:
      return q.cwiseQuotient(p.half + Eigen::Vector3d::Constant(margin)).norm() <= 1.0;
  }
  return false;
}

}  // namespace dor::sim
