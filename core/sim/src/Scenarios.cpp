#include "dor/sim/Scenarios.hpp"

#include <cmath>
#include <functional>
#include <utility>

#include "FindByName.hpp"
#include "StreetBuilder.hpp"
#include "dor/sim/Labels.hpp"

namespace dor::sim {
namespace {

using Eigen::Vector3d;
using namespace label;
using namespace street;

constexpr double kStreetBegin = -140.0, kStreetEnd = 150.0;  // m, beyond the sensors' reach
constexpr double kJunctionHalf = 9.0;                        // m, half width of the cross street's road
constexpr double kArmLength = 140.0;                         // m, of each cross street arm

Vector3d along(double yaw, double value = 1.0) {
  return Vector3d(std::cos(yaw), std::sin(yaw), 0.0) * value;
}

// One case being built: its movers, what they keep clear, then the street around them.
class Case {
 public:
  Case(const std::string& name, uint32_t seed, SceneConfig& config)
      : b(seed, hashName(name)), rng(hashKeys(seed, hashName(name), 1)), config_(config) {
    config_.seed = seed;
    config_.motion = SceneConfig::Motion::Straight;
    config_.ego_speed = 0.0;
    config_.ego_accel = 0.0;
  }

  double around(double value, double spread) { return value + rng.uniform(-spread, spread); }
  double carLength() { return rng.uniform(3.9, 4.8); }
  double egoSpeed() const { return config_.ego_speed; }

  void ego(double speed, SceneConfig::Motion motion = SceneConfig::Motion::Straight, double yaw_rate = 0.0) {
    config_.ego_speed = speed;
    config_.motion = motion;
    config_.yaw_rate = yaw_rate;
  }

  // Where a mover starts and how it goes. Written as a braced list, so that the random draws in
  // it happen in order (function arguments have none).
  struct Drive {
    double x, y, yaw;    // m, m, rad: the heading
    double speed;        // m/s along the heading at t = 0
    double accel = 0.0;  // m/s^2 along the heading
    double z = 0.0;      // m, feet on the sidewalk
  };
  SceneObject& car(const std::string& name, const Drive& d) {
    return addCar(b, name, placement(d.x, d.y, 0, d.yaw), motion(d), carLength());
  }
  // `length`: m, drawn from [min_length, max_length].
  SceneObject& truck(const std::string& name, const Drive& d, double min_length, double max_length) {
    return addTruck(b, name, placement(d.x, d.y, 0, d.yaw), motion(d), rng.uniform(min_length, max_length));
  }
  SceneObject& cyclist(const std::string& name, const Drive& d) {
    const Motion m = motion(d);
    return addBicycle(b, name, m.moving() ? kMovingBicyclist : kBicyclist, placement(d.x, d.y, 0, d.yaw), m);
  }
  SceneObject& walker(const std::string& name, const Drive& d) {
    const Motion m = motion(d);
    const double stride = m.moving() ? rng.uniform(0.1, 0.17) : 0.0;
    return addPerson(b, name, m.moving() ? kMovingPerson : kPerson, placement(d.x, d.y, d.z, d.yaw), m,
                     stride);
  }

  // No procedural parked car (trees) on that side (-1 right, +1 left) within [lo, hi].
  void reserveParking(double side, double lo, double hi) { parking_[side > 0].push_back({lo, hi}); }
  void keepTreesClear(double side, double lo, double hi) { trees_[side > 0].push_back({lo, hi}); }

  // A row of `count` parked cars on one side from x, 0.8 to 2 m apart; returns the widest car's
  // half width.
  double parkedRow(const std::string& name, double side, double x, int count) {
    const double x_start = x;
    double half_width = 0.0;
    for (int i = 1; i <= count; ++i) {
      const double len = carLength();
      auto& car = addCar(b, name + "-" + std::to_string(i),
                         placement(x + 0.5 * len, side * kParkingY, 0, side > 0 ? M_PI : 0.0), Motion{}, len);
      half_width = std::max(half_width, car.localBounds().hi.y());
      x += len + rng.uniform(0.8, 2.0);
    }
    reserveParking(side, x_start - 1.0, x + 1.0);
    return half_width;
  }

  // Moves an object sideways so that its side is `gap` m (drawn from [min_gap, max_gap]) from the
  // line y = face, on the road side.
  void besideLine(SceneObject& o, double face, double min_gap, double max_gap) {
    const double gap = rng.uniform(min_gap, max_gap), half_width = o.localBounds().hi.y();
    o.pose.translation().y() = face + (face < 0 ? 1.0 : -1.0) * (gap + half_width);
  }

  Scene street() {
    addRoad(b);
    addSidewalks(b, kStreetBegin, kStreetEnd);
    for (const double side : {-1.0, 1.0}) {
      addBuildings(b, kStreetBegin, kStreetEnd, side);
      addSidewalkFurniture(b, kStreetBegin, kStreetEnd, side, trees_[side > 0]);
      addParkedCars(b, kStreetBegin, kStreetEnd, side, parking_[side > 0]);
    }
    return std::move(b.scene);
  }

  // The main street crossed at x = xj by a street along y (its road |x - xj| < 9), each of its
  // two arms built as a street of its own and turned into place.
  Scene junction(double xj) {
    const double corner = kJunctionHalf + (kSidewalkEnd - kKerbY);
    addRoad(b);
    addSidewalks(b, kStreetBegin, xj - corner, "-west");
    addSidewalks(b, xj + corner, kStreetEnd, "-east");
    for (const double side : {-1.0, 1.0}) {
      addBuildings(b, kStreetBegin, xj - corner - 1.0, side, xj - corner - 1.0);
      addBuildings(b, xj + corner + 1.0, kStreetEnd, side);
      for (const auto& [lo, hi] :
           {std::pair(kStreetBegin, xj - corner), std::pair(xj + corner, kStreetEnd)}) {
        addSidewalkFurniture(b, lo, hi, side, trees_[side > 0]);
        addParkedCars(b, lo, hi, side, parking_[side > 0]);
      }
    }
    for (const double arm : {1.0, -1.0}) {  // north (+y), south (-y)
      const std::size_t first = b.scene.objects.size();
      for (const double side : {-1.0, 1.0}) {
        const std::string s = std::string(arm > 0 ? "north-" : "south-") + (side > 0 ? "left" : "right");
        auto& walk = b.add("sidewalk-" + s, kSidewalk, Eigen::Isometry3d::Identity(), Motion{}, false);
        walk.parts.push_back(
            part(makeBox({0.5 * (kKerbY + kArmLength), side * 0.5 * (kKerbY + kSidewalkEnd), -0.175},
                         {kArmLength - kKerbY, kSidewalkEnd - kKerbY, 0.65}),
                 kSidewalk, 0.32));
        addBuildings(b, 2.0 * corner + 6.0, kArmLength, side);
        addSidewalkFurniture(b, corner + 1.0, kArmLength, side, {});
        addParkedCars(b, corner + 3.0, kArmLength, side, {});
      }
      b.transformFrom(first, placement(xj, 0, 0, arm * M_PI / 2));
    }
    return std::move(b.scene);
  }

  Builder b;  // shapes and the street around the movers
  Rng rng;    // the case's jitter

 private:
  static Motion motion(const Drive& d) { return Motion(along(d.yaw, d.speed), along(d.yaw, d.accel)); }

  SceneConfig& config_;
  std::vector<Interval> parking_[2], trees_[2];  // [0] right, [1] left
};

// Background traffic of the ego-motion cases: a car ahead in the outer lane, an oncoming car,
// a cyclist near the kerb and a pedestrian on the sidewalk.
void mixedTraffic(Case& c) {
  c.car("car-ahead", {c.around(28, 4), -kOuterLaneY, 0, c.around(10, 2)});
  c.car("car-oncoming", {c.around(40, 8), kInnerLaneY, M_PI, c.around(12, 2)});
  c.cyclist("cyclist", {c.around(8, 3), -6.3, 0, c.around(5, 1)});
  c.walker("pedestrian",
           {c.around(12, 4), -10.7, c.rng.chance(0.5) ? 0.0 : M_PI, c.around(1.4, 0.2), 0, kSidewalkTop});
}

// The ego lane's car ahead, `delta` m/s faster than the ego.
Scene leading(Case& c, double delta) {
  c.car("leader", {c.around(16, 4), -kInnerLaneY, 0, c.egoSpeed() + delta});
  return c.street();
}

// A wall (or hedge) along the right edge of the road and movers driving beside it.
Scene besideEdge(Case& c, bool hedge) {
  c.ego(c.around(8, 1));
  const double face = -c.around(7.3, 0.2), x0 = -40.0, x1 = 90.0;
  c.reserveParking(-1, x0 - 5.0, x1 + 5.0);
  const double height = c.around(hedge ? 1.9 : 2.6, 0.3);
  if (hedge) {
    auto& h = c.b.add("hedge", kVegetation, placement(0, 0, kTerrainTop));
    for (double x = x0; x < x1; x += 0.8) {
      const Vector3d semi{c.around(0.65, 0.1), c.around(0.6, 0.1), c.around(0.5 * height, 0.15)};
      const double y = face - semi.y() + c.around(0, 0.08), reflectivity = c.rng.uniform(0.35, 0.55);
      h.parts.push_back(part(makeEllipsoid({x, y, semi.z()}, semi), kVegetation, reflectivity));
    }
  } else {
    auto& w = c.b.add("wall", kOtherStructure, placement(0.5 * (x0 + x1), face - 0.15, 0));
    const double reflectivity = c.around(0.3, 0.1);
    w.parts.push_back(
        part(makeBox({0, 0, 0.5 * height}, {x1 - x0, 0.3, height}), kOtherStructure, reflectivity));
  }
  c.besideLine(c.car("car-beside", {c.around(12, 4), -kOuterLaneY, 0, c.around(8, 2)}), face, 0.3, 0.7);
  c.besideLine(c.truck("van-beside", {c.around(36, 4), -kOuterLaneY, 0, c.around(6, 1.5)}, 6.0, 7.0), face,
               0.3, 0.7);
  return c.street();
}

struct CaseEntry {
  ScenarioInfo info;
  std::function<Scene(Case&)> build;
};

const std::vector<CaseEntry>& cases() {
  using M = SceneConfig::Motion;
  static const std::vector<CaseEntry> table = {
      {{"ego-standing", "ego at rest; a car ahead, an oncoming car, a cyclist, a pedestrian"},
       [](Case& c) {
         mixedTraffic(c);
         return c.street();
       }},
      {{"ego-slow", "ego at 2 m/s; a car ahead, an oncoming car, a cyclist, a pedestrian"},
       [](Case& c) {
         c.ego(c.around(2, 0.3));
         mixedTraffic(c);
         return c.street();
       }},
      {{"ego-fast", "ego at 15 m/s; a car ahead, an oncoming car, a cyclist, a pedestrian"},
       [](Case& c) {
         c.ego(c.around(15, 1.5));
         mixedTraffic(c);
         return c.street();
       }},
      {{"ego-turning", "ego turning left at a junction at 6 m/s, traffic on both streets"},
       [](Case& c) {
         const double speed = c.around(6, 1);
         c.ego(speed, M::Turn, c.around(0.35, 0.05));
         const double xj = c.around(9, 1.5);
         c.car("car-oncoming", {xj + c.around(28, 4), kInnerLaneY, M_PI, c.around(9, 1.5)});
         c.car("car-leaving", {xj + kInnerLaneY, c.around(20, 4), M_PI / 2, c.around(8, 1.5)});
         c.cyclist("cyclist-south", {xj - kInnerLaneY, -c.around(14, 3), -M_PI / 2, c.around(5, 1)});
         c.walker("pedestrian-crossing", {xj + c.around(4, 3), c.around(11, 0.5), M_PI, c.around(1.3, 0.15)});
         return c.junction(xj);
       }},
      {{"leading-same-speed", "a car ahead in the ego lane at the ego's speed (10 m/s)"},
       [](Case& c) {
         c.ego(c.around(10, 2));
         return leading(c, c.around(0, 0.2));
       }},
      {{"leading-faster", "a car ahead in the ego lane 3 m/s faster than the ego"},
       [](Case& c) {
         c.ego(c.around(10, 2));
         return leading(c, c.around(3, 0.3));
       }},
      {{"leading-slower", "a car ahead in the ego lane 3 m/s slower than the ego"},
       [](Case& c) {
         c.ego(c.around(10, 2));
         return leading(c, -c.around(3, 0.3));
       }},
      {{"following", "a car behind in the ego lane at the ego's speed"},
       [](Case& c) {
         c.ego(c.around(10, 2));
         c.car("follower", {-c.around(14, 4), -kInnerLaneY, 0, c.egoSpeed() + c.around(0, 0.5)});
         return c.street();
       }},
      {{"passing", "the ego passes a slower car beside it and a van ahead in the outer lane"},
       [](Case& c) {
         c.ego(c.around(12, 1.5));
         c.car("car-passed", {c.around(2, 3), -kOuterLaneY, 0, c.around(7, 1)});
         c.truck("van-ahead", {c.around(22, 3), -kOuterLaneY, 0, c.around(8, 1)}, 6.0, 7.0);
         return c.street();
       }},
      {{"overtaking", "a car and a truck overtake the ego in the outer lane"},
       [](Case& c) {
         c.ego(c.around(8, 1));
         c.car("car-overtaking", {-c.around(4, 3), -kOuterLaneY, 0, c.egoSpeed() + c.around(5, 1)});
         c.truck("truck-overtaking", {c.around(14, 2), -kOuterLaneY, 0, c.egoSpeed() + c.around(2.5, 0.5)},
                 9.0, 11.0);
         return c.street();
       }},
      {{"oncoming", "two oncoming cars and an oncoming truck"},
       [](Case& c) {
         c.ego(c.around(10, 2));
         c.car("car-oncoming-1", {c.around(22, 4), kInnerLaneY, M_PI, c.around(12, 2)});
         c.car("car-oncoming-2", {c.around(48, 5), kInnerLaneY, M_PI, c.around(12, 2)});
         c.truck("truck-oncoming", {c.around(32, 5), kOuterLaneY, M_PI, c.around(9, 1.5)}, 9.0, 11.0);
         return c.street();
       }},
      {{"junction-crossing",
        "cars and a cyclist cross the ego's path at a junction, a pedestrian the street"},
       [](Case& c) {
         c.ego(c.around(4, 1));
         const double xj = c.around(24, 3);
         // In the junction during the frames: each reaches the ego's lane within 0.5 s.
         c.car("car-crossing-right", {xj + kInnerLaneY, -c.around(5, 1.5), M_PI / 2, c.around(10, 2)});
         c.car("car-crossing-left", {xj - kInnerLaneY, c.around(2, 1.5), -M_PI / 2, c.around(10, 2)});
         c.cyclist("cyclist-crossing", {xj + kOuterLaneY, -c.around(10, 2), M_PI / 2, c.around(5, 1)});
         c.walker("pedestrian-crossing", {xj + 11.0, -c.around(6, 2), M_PI / 2, c.around(1.3, 0.15)});
         return c.junction(xj);
       }},
      {{"pulling-away", "the ego waits; cars and a cyclist pull away from standstill (0.5-2 m/s by 0.5 s)"},
       [](Case& c) {
         c.car("car-pulling-away-ahead", {c.around(9, 1.5), -kInnerLaneY, 0, 0, c.around(2.5, 1.5)});
         c.car("car-pulling-away-beside", {c.around(3, 3), -kOuterLaneY, 0, 0, c.around(2.5, 1.5)});
         c.cyclist("cyclist-pulling-away", {c.around(14, 2), -6.4, 0, 0, c.around(2, 0.5)});
         return c.street();
       }},
      {{"pedestrian-group", "a group walking on the sidewalk, one crossing the street, one standing"},
       [](Case& c) {
         c.ego(c.around(4, 1));
         const double yaw = c.rng.chance(0.5) ? 0.0 : M_PI, speed = c.around(1.35, 0.15);
         const double x0 = c.around(14, 3), row = c.around(1.15, 0.15);
         c.reserveParking(-1, x0 - 6, x0 + 9);  // a stretch without parked cars, where the group shows
         for (int i = 0; i < 5; ++i)
           c.walker("walker-" + std::to_string(i + 1),
                    {x0 + (i / 2) * row + c.around(0, 0.1), i % 2 ? -11.1 : -10.4, yaw,
                     speed + c.around(0, 0.05), 0, kSidewalkTop});
         // Two abreast, two rows, staggered: partly hidden behind one another.
         const double xc = c.around(19, 2), yc = -c.around(5, 1.5);
         c.reserveParking(-1, xc - 4, xc + 4);
         c.reserveParking(1, xc - 4, xc + 4);
         for (int i = 0; i < 4; ++i)
           c.walker("crosser-" + std::to_string(i + 1),
                    {xc + (i % 2) * 0.8, yc - (i / 2) * 0.9 - (i % 2) * 0.45 + c.around(0, 0.1), M_PI / 2,
                     speed + c.around(0, 0.1)});
         const double xs = c.around(10, 3);
         for (int i = 0; i < 3; ++i)
           c.walker("person-standing-" + std::to_string(i + 1),
                    {xs + 0.7 * i, i == 1 ? 11.2 : 10.5, i == 1 ? -M_PI / 2 : M_PI / 2, 0, 0, kSidewalkTop});
         return c.street();
       }},
      {{"cyclists",
        "a cyclist ahead, an oncoming one, one crossing; a waiting bicyclist and parked bicycles"},
       [](Case& c) {
         c.ego(c.around(8, 1));
         c.cyclist("cyclist-ahead", {c.around(12, 3), -6.4, 0, c.around(5.5, 1)});
         c.cyclist("cyclist-oncoming", {c.around(30, 5), 6.4, M_PI, c.around(5, 1)});
         const double xc = c.around(26, 3);
         c.reserveParking(1, xc - 4, xc + 6);
         c.cyclist("cyclist-crossing", {xc, -c.around(3, 1.5), M_PI / 2 - 0.3, c.around(4, 0.8)});
         const double xw = -c.around(8, 2);
         c.reserveParking(-1, xw - 2, xw + 2);
         c.cyclist("bicyclist-waiting", {xw, -8.3, 0, 0});
         const double xb = c.around(5, 1);
         c.keepTreesClear(-1, xb - 2.5, xb + 3.3);
         for (int i = 0; i < 2; ++i)
           addBicycle(c.b, "bicycle-parked-" + std::to_string(i + 1), kBicycle,
                      placement(xb + 0.8 * i, -12.4, kSidewalkTop, M_PI / 2), Motion{});
         return c.street();
       }},
      {{"parked-beside-movers", "a car and a cyclist pass 0.1-0.3 m from parked cars, an oncoming car too"},
       [](Case& c) {
         c.ego(c.around(6, 1));
         const double right = -kParkingY + c.parkedRow("parked-right", -1, c.around(4, 1), 6);
         const double left = kParkingY - c.parkedRow("parked-left", 1, c.around(15, 2), 4);
         c.besideLine(c.car("car-squeezing", {c.around(14, 4), -kOuterLaneY, 0, c.around(5, 1.5)}), right,
                      0.1, 0.3);
         c.besideLine(c.cyclist("cyclist-squeezing", {c.around(30, 3), -kOuterLaneY, 0, c.around(4, 1)}),
                      right, 0.12, 0.28);
         c.besideLine(c.car("car-oncoming-squeezing", {c.around(25, 4), kOuterLaneY, M_PI, c.around(6, 1.5)}),
                      left, 0.1, 0.3);
         return c.street();
       }},
      {{"mover-beside-wall", "a car and a van drive 0.3-0.7 m from a wall along the road"},
       [](Case& c) { return besideEdge(c, false); }},
      {{"mover-beside-hedge", "a car and a van drive 0.3-0.7 m from a hedge along the road"},
       [](Case& c) { return besideEdge(c, true); }},
      {{"truck-hiding-parked", "trucks pass between the ego and parked cars on both sides"},
       [](Case& c) {
         c.ego(c.around(6, 1));
         c.parkedRow("parked-left", 1, c.around(8, 2), 4);
         c.parkedRow("parked-right", -1, -c.around(2, 2), 4);
         c.truck("truck-oncoming", {c.around(16, 3), kOuterLaneY, M_PI, c.around(8, 1.5)}, 9.0, 11.0);
         c.truck("truck-overtaking", {-c.around(6, 2), -kOuterLaneY, 0, c.egoSpeed() + c.around(4, 1)}, 8.5,
                 9.5);
         return c.street();
       }},
  };
  return table;
}

}  // namespace

const std::vector<ScenarioInfo>& scenarios() {
  static const std::vector<ScenarioInfo> infos = [] {
    std::vector<ScenarioInfo> out;
    for (const auto& c : cases()) out.push_back(c.info);
    return out;
  }();
  return infos;
}

Scene buildScenario(const std::string& name, uint32_t seed, SceneConfig& config) {
  const ScenarioInfo& info = findByName(scenarios(), name, "case");
  Case c(name, seed, config);
  return cases()[static_cast<std::size_t>(&info - scenarios().data())].build(c);
}

GeneratedSequence generateScenario(const std::string& name, uint32_t seed, const SensorProfile& sensor,
                                   const std::vector<double>& times) {
  SceneConfig config;
  applyProfile(sensor, config);
  Scene street = buildScenario(name, seed, config);
  return generateSequence(config, std::move(street), times, name + " seed " + std::to_string(seed));
}

}  // namespace dor::sim
