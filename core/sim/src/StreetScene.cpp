#include "dor/sim/StreetScene.hpp"

#include <vector>

#include "StreetBuilder.hpp"
#include "dor/sim/Labels.hpp"

namespace dor::sim {
namespace {

using Eigen::Vector3d;
using namespace label;
using namespace street;

constexpr double kCrossingX = 20.0;  // m, where a pedestrian steps out from the right

void addScripted(Builder& b) {
  auto& rng = b.rng;
  const Vector3d still = Vector3d::Zero();
  // Moving traffic. Oncoming vehicles face -x.
  addCar(b, "car-slow-ahead", placement(40.0, -5.25, 0), Vector3d(5.0, 0, 0), rng.uniform(4.0, 4.7));
  addCar(b, "car-fast-ahead", placement(22.0, -1.75, 0), Vector3d(15.0, 0, 0), rng.uniform(4.0, 4.7));
  addCar(b, "car-fast-oncoming", placement(45.0, 1.75, 0, M_PI), Vector3d(-15.0, 0, 0),
         rng.uniform(4.0, 4.7));
  addCar(b, "car-slow-behind", placement(-20.0, 1.75, 0, M_PI), Vector3d(-5.0, 0, 0), rng.uniform(4.0, 4.7));
  addTruck(b, "truck-passing", placement(15.5, 5.25, 0, M_PI), Vector3d(-8.0, 0, 0), 9.0);
  addBicycle(b, "cyclist", kMovingBicyclist, placement(28.0, -6.2, 0), Vector3d(5.0, 0, 0));
  addPerson(b, "pedestrian-sidewalk", kMovingPerson, placement(14.0, -10.6, kSidewalkTop),
            Vector3d(1.4, 0, 0), 0.15);
  addPerson(b, "pedestrian-crossing", kMovingPerson, placement(kCrossingX, -8.3, 0, M_PI / 2),
            Vector3d(0, 1.3, 0), 0.12);
  // Static objects the scenarios rely on.
  addCar(b, "parked-car-occluded", placement(13.0, kParkingY, 0, M_PI), still, 4.4);
  addCar(b, "parked-car-right", placement(9.0, -kParkingY, 0), still, 4.4);
  addCar(b, "parked-car-by-crossing", placement(kCrossingX - 4.8, -kParkingY, 0), still, 4.4);
  addTruck(b, "parked-truck", placement(-30.0, -7.85, 0), still, 8.0);
  addBicycle(b, "bicyclist-waiting", kBicyclist, placement(-12.0, -8.3, 0), still);
  addPerson(b, "person-standing", kPerson, placement(6.0, 10.8, kSidewalkTop, -M_PI / 2), still, 0.0);
  addBicycle(b, "bicycle-parked-1", kBicycle, placement(3.0, -12.4, kSidewalkTop, M_PI / 2), still);
  addBicycle(b, "bicycle-parked-2", kBicycle, placement(3.8, -12.4, kSidewalkTop, M_PI / 2), still);
}

}  // namespace

Scene buildStreetScene(const SceneConfig& config, double x_begin, double x_end) {
  Builder b(config.seed);
  addRoad(b);
  addSidewalks(b, x_begin, x_end);
  addScripted(b);
  const std::vector<Interval> parking_right = {{6.0, kCrossingX + 3.5}, {-35.0, -25.0}, {-14.5, -9.5}};
  const std::vector<Interval> parking_left = {{10.0, 16.0}};
  const std::vector<Interval> walk_right = {{1.0, 6.0}}, walk_left = {{4.0, 8.0}};
  for (const double side : {-1.0, 1.0}) {
    addBuildings(b, x_begin, x_end, side);
    addSidewalkFurniture(b, x_begin, x_end, side, side > 0 ? walk_left : walk_right);
    addParkedCars(b, x_begin, x_end, side, side > 0 ? parking_left : parking_right);
  }
  return std::move(b.scene);
}

}  // namespace dor::sim
