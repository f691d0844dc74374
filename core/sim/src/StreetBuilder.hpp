#pragma once

// Building blocks of the generated streets (the demo street and the scenario library), in the
// street frame: x along the street, y to the left, z up, road at z = 0. Layout across the
// street is described in StreetScene.hpp.

#include <Eigen/Geometry>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "dor/sim/Random.hpp"
#include "dor/sim/Scene.hpp"

namespace dor::sim::street {

constexpr double kKerbY = 9.0;         // m, road edge
constexpr double kSidewalkTop = 0.15;  // m
constexpr double kSidewalkEnd = 13.0;  // m
constexpr double kTerrainTop = 0.1;    // m
constexpr double kParkingY = 7.95;     // m, parking lane centre
constexpr double kInnerLaneY = 1.75;   // m, inner lane centre
constexpr double kOuterLaneY = 5.25;   // m, outer lane centre

Eigen::Isometry3d placement(double x, double y, double z, double yaw = 0.0);
Part part(const Primitive& primitive, uint16_t semantic, double reflectivity,
          Pattern pattern = Pattern::None);

struct Interval {
  double lo, hi;
  bool overlaps(double a, double b) const { return a < hi && b > lo; }
};

// How an object moves: constant acceleration from `velocity` at t = 0 (m/s, m/s^2).
struct Motion {
  Motion(const Eigen::Vector3d& v = Eigen::Vector3d::Zero(),
         const Eigen::Vector3d& a = Eigen::Vector3d::Zero())
      : velocity(v), acceleration(a) {}
  bool moving() const { return velocity.squaredNorm() > 0 || acceleration.squaredNorm() > 0; }
  Eigen::Vector3d velocity, acceleration;
};

class Builder {
 public:
  // `stream` keys the random numbers, so that other streets of one seed differ from the demo's.
  explicit Builder(uint32_t seed, uint64_t stream = 0x5CE4E) : rng(hashKeys(seed, stream)) {}

  // The reference stays valid until the next add.
  SceneObject& add(std::string name, uint16_t semantic, const Eigen::Isometry3d& pose,
                   const Motion& motion = {}, bool has_instance = true);
  // Moves the objects added from index `first` on: new = transform * old.
  void transformFrom(std::size_t first, const Eigen::Isometry3d& transform);
  std::string numbered(const std::string& kind) { return kind + "-" + std::to_string(++count[kind]); }

  Scene scene;
  Rng rng;

 private:
  uint16_t next_instance = 1;
  std::map<std::string, int> count;
};

// Vehicles: origin at the centre of the footprint on the road, x forward. Moving when `motion`
// is. Each returns the object it added.
SceneObject& addCar(Builder& b, const std::string& name, const Eigen::Isometry3d& pose, const Motion& motion,
                    double length);
SceneObject& addTruck(Builder& b, const std::string& name, const Eigen::Isometry3d& pose,
                      const Motion& motion, double length);
// A bicycle, with a rider unless `cls` is a bicycle's. Origin between the wheels on the ground.
SceneObject& addBicycle(Builder& b, const std::string& name, uint16_t cls, const Eigen::Isometry3d& pose,
                        const Motion& motion);
// Origin between the feet, facing x.
SceneObject& addPerson(Builder& b, const std::string& name, uint16_t cls, const Eigen::Isometry3d& pose,
                       const Motion& motion, double stride);

void addTree(Builder& b, double x, double y);
void addBush(Builder& b, double x, double y, double z);
// The road plane with its lane markings; infinite, so one per scene.
void addRoad(Builder& b);
// Sidewalks and terrain on both sides over x in [x0, x1], named "sidewalk-left<suffix>", ...
void addSidewalks(Builder& b, double x0, double x1, const std::string& suffix = "");
// Building blocks, alleys, fences and bushes on one side (side +1 left, -1 right), from x0 on
// until one passes x1; none reaches past `hard_end` (a cross street).
void addBuildings(Builder& b, double x0, double x1, double side,
                  double hard_end = std::numeric_limits<double>::infinity());
// Lamp posts, signs and trees (trees not within `keep_clear`).
void addSidewalkFurniture(Builder& b, double x0, double x1, double side,
                          const std::vector<Interval>& keep_clear);
// Parked cars and the odd truck in the parking lane, not within `reserved`.
void addParkedCars(Builder& b, double x0, double x1, double side, const std::vector<Interval>& reserved);

}  // namespace dor::sim::street
