#include "StreetBuilder.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "dor/sim/Labels.hpp"

namespace dor::sim::street {

using Eigen::Vector3d;
using namespace label;

namespace {

void addLampPost(Builder& b, double x, double side) {
  auto& post = b.add(b.numbered("lamp-post"), kPole, placement(x, side * 9.5, kSidewalkTop));
  post.parts.push_back(part(makeUprightCylinder({0, 0, -0.05}, 0.09, 7.6), kPole, 0.35));
  post.parts.push_back(part(makeBox({0, -side * 0.9, 7.45}, {0.08, 1.8, 0.08}), kPole, 0.35));
  post.parts.push_back(part(makeBox({0, -side * 1.8, 7.35}, {0.5, 0.3, 0.15}), kPole, 0.5));
}

void addSign(Builder& b, double x, double side) {
  auto& sign = b.add(b.numbered("sign"), kTrafficSign, placement(x, side * 9.6, kSidewalkTop));
  sign.parts.push_back(part(makeUprightCylinder({0, 0, -0.05}, 0.04, 2.3), kPole, 0.35));
  sign.parts.push_back(part(makeBox({0, 0, 2.5}, {0.04, 0.6, 0.6}), kTrafficSign, 0.95));
}

}  // namespace

Eigen::Isometry3d placement(double x, double y, double z, double yaw) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = Vector3d(x, y, z);
  return p;
}

Part part(const Primitive& primitive, uint16_t semantic, double reflectivity, Pattern pattern) {
  Part p;
  p.primitive = primitive;
  p.semantic = semantic;
  p.reflectivity = static_cast<float>(reflectivity);
  p.pattern = pattern;
  return p;
}

SceneObject& Builder::add(std::string name, uint16_t semantic, const Eigen::Isometry3d& pose,
                          const Motion& motion, bool has_instance) {
  SceneObject o;
  o.name = std::move(name);
  o.semantic = semantic;
  o.moving = isMoving(semantic);
  o.instance = has_instance ? next_instance++ : 0;
  o.pose = pose;
  o.velocity = motion.velocity;
  o.acceleration = motion.acceleration;
  scene.objects.push_back(std::move(o));
  return scene.objects.back();
}

SceneObject& addCar(Builder& b, const std::string& name, const Eigen::Isometry3d& pose, const Motion& motion,
                    double length) {
  auto& rng = b.rng;
  const uint16_t cls = motion.moving() ? kMovingCar : kCar;
  auto& car = b.add(name, cls, pose, motion);
  const double l = length, w = rng.uniform(1.72, 1.9), paint = rng.uniform(0.12, 0.6);
  const double wheel = 0.32, cabin_x = -0.08 * l;
  car.parts.push_back(part(makeBox({0, 0, 0.675}, {l, w, 0.75}), cls, paint));
  car.parts.push_back(part(makeBox({cabin_x, 0, 1.27}, {0.52 * l, w - 0.14, 0.44}), cls, 0.08));
  car.parts.push_back(part(makeBox({cabin_x, 0, 1.5}, {0.46 * l, w - 0.22, 0.04}), cls, paint));
  for (const double sx : {-1.0, 1.0})
    for (const double sy : {-1.0, 1.0})
      car.parts.push_back(
          part(makeWheel({sx * (0.5 * l - 0.75), sy * (0.5 * w - 0.12), wheel}, wheel, 0.22), cls, 0.06));
  return car;
}

SceneObject& addTruck(Builder& b, const std::string& name, const Eigen::Isometry3d& pose,
                      const Motion& motion, double length) {
  auto& rng = b.rng;
  const uint16_t cls = motion.moving() ? kMovingTruck : kTruck;
  auto& truck = b.add(name, cls, pose, motion);
  const double l = length, cargo = l - 2.4;
  truck.parts.push_back(part(makeBox({0.5 * l - 1.1, 0, 1.7}, {2.2, 2.4, 2.4}), cls, rng.uniform(0.3, 0.6)));
  truck.parts.push_back(part(makeBox({0.5 * l - 0.05, 0, 2.25}, {0.1, 2.2, 1.0}), cls, 0.08));
  truck.parts.push_back(
      part(makeBox({-0.5 * l + 0.5 * cargo, 0, 2.3}, {cargo, 2.5, 2.6}), cls, rng.uniform(0.35, 0.7)));
  truck.parts.push_back(part(makeBox({-0.2, 0, 0.8}, {l - 0.4, 1.2, 0.4}), cls, 0.1));
  for (const double x : {0.5 * l - 1.2, -0.5 * l + 2.7, -0.5 * l + 1.6})
    for (const double sy : {-1.0, 1.0})
      truck.parts.push_back(part(makeWheel({x, sy * 1.05, 0.5}, 0.5, 0.3), cls, 0.06));
  return truck;
}

SceneObject& addBicycle(Builder& b, const std::string& name, uint16_t cls, const Eigen::Isometry3d& pose,
                        const Motion& motion) {
  auto& rng = b.rng;
  auto& bike = b.add(name, cls, pose, motion);
  const double metal = rng.uniform(0.3, 0.6), cloth = rng.uniform(0.15, 0.5);
  for (const double x : {-0.55, 0.55})
    bike.parts.push_back(part(makeWheel({x, 0, 0.34}, 0.34, 0.05), cls, 0.1));
  bike.parts.push_back(part(makeBox({0, 0, 0.62}, {0.9, 0.05, 0.07}), cls, metal));
  bike.parts.push_back(part(makeBox({-0.22, 0, 0.55}, {0.06, 0.05, 0.45}), cls, metal));
  bike.parts.push_back(part(makeBox({0.45, 0, 0.85}, {0.06, 0.5, 0.05}), cls, metal));
  if (cls == kBicycle) return bike;
  bike.parts.push_back(part(makeBox({-0.08, 0, 0.82}, {0.4, 0.32, 0.5}), cls, cloth));
  bike.parts.push_back(part(makeEllipsoid({0.05, 0, 1.3}, {0.26, 0.2, 0.3}), cls, cloth));
  bike.parts.push_back(part(makeBox({0.3, 0, 1.2}, {0.45, 0.42, 0.08}), cls, cloth));
  bike.parts.push_back(part(makeEllipsoid({0.2, 0, 1.7}, {0.12, 0.11, 0.13}), cls, 0.25));
  return bike;
}

SceneObject& addPerson(Builder& b, const std::string& name, uint16_t cls, const Eigen::Isometry3d& pose,
                       const Motion& motion, double stride) {
  auto& rng = b.rng;
  auto& person = b.add(name, cls, pose, motion);
  const double cloth = rng.uniform(0.12, 0.5), s = rng.uniform(0.95, 1.06);
  for (const double side : {-1.0, 1.0})
    person.parts.push_back(
        part(makeBox({side * stride, side * 0.1, 0.43 * s}, {0.15, 0.14, 0.86 * s}), cls, cloth));
  person.parts.push_back(part(makeEllipsoid({0, 0, 1.2 * s}, {0.15, 0.22, 0.32 * s}), cls, cloth));
  for (const double side : {-1.0, 1.0})
    person.parts.push_back(
        part(makeBox({-side * stride * 0.6, side * 0.28, 1.15 * s}, {0.1, 0.08, 0.6 * s}), cls, cloth));
  person.parts.push_back(part(makeEllipsoid({0, 0, 1.62 * s}, {0.1, 0.09, 0.12 * s}), cls, 0.25));
  return person;
}

void addTree(Builder& b, double x, double y) {
  auto& rng = b.rng;
  auto& tree = b.add(b.numbered("tree"), kVegetation, placement(x, y, kSidewalkTop));
  const double trunk = rng.uniform(2.2, 3.2), r = rng.uniform(0.12, 0.24);
  const double rxy = rng.uniform(1.4, 2.4), rz = rng.uniform(1.4, 2.6);
  tree.parts.push_back(
      part(makeUprightCylinder({0, 0, -0.05}, r, trunk + 0.6), kTrunk, rng.uniform(0.25, 0.4)));
  tree.parts.push_back(
      part(makeEllipsoid({0, 0, trunk + rz}, {rxy, rxy * 0.9, rz}), kVegetation, rng.uniform(0.4, 0.6)));
  if (rng.chance(0.5))
    tree.parts.push_back(
        part(makeEllipsoid({rng.uniform(-0.8, 0.8), rng.uniform(-0.6, 0.6), trunk + 1.5 * rz},
                           {0.7 * rxy, 0.7 * rxy, 0.6 * rz}),
             kVegetation, rng.uniform(0.4, 0.6)));
}

void addBush(Builder& b, double x, double y, double z) {
  auto& rng = b.rng;
  auto& bush = b.add(b.numbered("bush"), kVegetation, placement(x, y, z));
  const Vector3d r(rng.uniform(0.5, 1.2), rng.uniform(0.5, 1.0), rng.uniform(0.4, 0.8));
  bush.parts.push_back(part(makeEllipsoid({0, 0, 0.7 * r.z()}, r), kVegetation, rng.uniform(0.35, 0.55)));
}

void addRoad(Builder& b) {
  auto& road = b.add("road", kRoad, Eigen::Isometry3d::Identity(), Motion{}, false);
  road.parts.push_back(
      part(makePlane(Vector3d::Zero(), Vector3d::UnitZ()), kRoad, 0.28, Pattern::LaneMarkings));
}

void addSidewalks(Builder& b, double x0, double x1, const std::string& suffix) {
  const double cx = 0.5 * (x0 + x1), len = x1 - x0;
  for (const double side : {-1.0, 1.0}) {
    const std::string s = (side > 0 ? "left" : "right") + suffix;
    auto& walk = b.add("sidewalk-" + s, kSidewalk, Eigen::Isometry3d::Identity(), Motion{}, false);
    walk.parts.push_back(
        part(makeBox({cx, side * 0.5 * (kKerbY + kSidewalkEnd), -0.175}, {len, kSidewalkEnd - kKerbY, 0.65}),
             kSidewalk, 0.32));
    auto& grass = b.add("terrain-" + s, kTerrain, Eigen::Isometry3d::Identity(), Motion{}, false);
    grass.parts.push_back(
        part(makeBox({cx, side * (kSidewalkEnd + 25.0), -0.2}, {len, 50.0, 2.0 * (kTerrainTop + 0.2)}),
             kTerrain, 0.45));
  }
}

void Builder::transformFrom(std::size_t first, const Eigen::Isometry3d& transform) {
  for (std::size_t i = first; i < scene.objects.size(); ++i) scene.objects[i].transform(transform);
}

void addBuildings(Builder& b, double x0, double x1, double side, double hard_end) {
  auto& rng = b.rng;
  double x = x0;
  while (x < x1) {
    if (rng.chance(0.22)) {
      const double gap = rng.uniform(3.0, 9.0);
      if (x + gap > hard_end) break;
      if (rng.chance(0.5)) {
        auto& fence = b.add(b.numbered("fence"), kFence, placement(x + 0.5 * gap, side * 13.6, 0));
        fence.parts.push_back(part(makeBox({0, 0, 0.8}, {gap, 0.05, 1.5}), kFence, rng.uniform(0.2, 0.4)));
      }
      for (int i = rng.uniformInt(0, 2); i > 0; --i)
        addBush(b, x + rng.uniform(1.0, gap - 1.0), side * rng.uniform(14.5, 20.0), kTerrainTop);
      x += gap;
      continue;
    }
    const double len = rng.uniform(8.0, 28.0), setback = 13.5 + rng.uniform(0.0, 2.5);
    if (x + len > hard_end) break;
    const double depth = rng.uniform(8.0, 16.0), height = rng.uniform(5.0, 21.0);
    const double wall = rng.uniform(0.15, 0.45);
    auto& building =
        b.add(b.numbered("building"), kBuilding, placement(x + 0.5 * len, side * (setback + 0.5 * depth), 0));
    building.parts.push_back(
        part(makeBox({0, 0, 0.5 * height - 0.1}, {len, depth, height + 0.2}), kBuilding, wall));
    if (rng.chance(0.3)) {
      const double extra = rng.uniform(3.0, 8.0);
      building.parts.push_back(
          part(makeBox({0, side * 1.5, height + 0.5 * extra - 0.1}, {0.7 * len, depth - 3.0, extra + 0.2}),
               kBuilding, wall));
    }
    if (rng.chance(0.35))
      building.parts.push_back(part(makeBox({0, -side * (0.5 * depth + 0.6), 3.2}, {0.8 * len, 1.2, 0.2}),
                                    kBuilding, rng.uniform(0.2, 0.6)));
    x += len;
  }
}

void addSidewalkFurniture(Builder& b, double x0, double x1, double side,
                          const std::vector<Interval>& keep_clear) {
  auto& rng = b.rng;
  auto clear = [&](double x, double margin) {
    return std::none_of(keep_clear.begin(), keep_clear.end(),
                        [&](const Interval& i) { return i.overlaps(x - margin, x + margin); });
  };
  std::vector<double> kerb_items;
  for (double x = x0 + rng.uniform(0.0, 20.0); x < x1; x += rng.uniform(24.0, 32.0)) {
    addLampPost(b, x, side);
    kerb_items.push_back(x);
  }
  for (double x = x0 + rng.uniform(5.0, 40.0); x < x1; x += rng.uniform(40.0, 80.0)) {
    const bool free =
        std::none_of(kerb_items.begin(), kerb_items.end(), [&](double k) { return std::abs(k - x) < 1.5; });
    if (free) addSign(b, x, side);
  }
  for (double x = x0 + rng.uniform(0.0, 10.0); x < x1; x += rng.uniform(9.0, 18.0)) {
    const double tx = x + rng.uniform(-1.0, 1.0);
    if (clear(tx, 2.5)) addTree(b, tx, side * 12.0);
  }
}

void addParkedCars(Builder& b, double x0, double x1, double side, const std::vector<Interval>& reserved) {
  auto& rng = b.rng;
  double x = x0 + 5.0;
  while (x < x1 - 5.0) {
    if (rng.chance(0.3)) {
      x += rng.uniform(6.0, 25.0);
      continue;
    }
    const bool truck = rng.chance(0.08);
    const double len = truck ? rng.uniform(6.0, 8.0) : rng.uniform(3.9, 4.8);
    const auto hit = std::find_if(reserved.begin(), reserved.end(),
                                  [&](const Interval& i) { return i.overlaps(x, x + len); });
    if (hit != reserved.end()) {
      x = hit->hi + rng.uniform(0.5, 2.0);
      continue;
    }
    const auto pose = placement(x + 0.5 * len, side * (truck ? 7.85 : kParkingY), 0, side > 0 ? M_PI : 0.0);
    if (truck)
      addTruck(b, b.numbered("parked-truck"), pose, Motion{}, len);
    else
      addCar(b, b.numbered("parked-car"), pose, Motion{}, len);
    x += len + rng.uniform(0.8, 3.0);
  }
}

}  // namespace dor::sim::street
