#include "dor/sim/Scenarios.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "dor/sim/Labels.hpp"

namespace dor::sim {
namespace {

using Eigen::Vector3d;

const std::vector<double> kTimes = {0.0, 0.1, 0.3, 0.5};

// Generated once per case with the cheapest sensor; the structure, not the density, is tested.
const GeneratedSequence& sequenceOf(const std::string& name, uint32_t seed = 1) {
  static std::map<std::pair<std::string, uint32_t>, GeneratedSequence> cache;
  const auto key = std::make_pair(name, seed);
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, generateScenario(name, seed, sensorProfile("vlp-16"), kTimes)).first;
  return it->second;
}

const ObjectInfo& object(const GeneratedSequence& seq, const std::string& name) {
  for (const auto& o : seq.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no object " + name);
}

Vector3d position(const ObjectInfo& o, double t) {
  return o.poseAt(t).block<3, 1>(0, 3);
}

// The ego sensor's position in the sequence frame (the sensor frame of frame 0) at frame i.
Vector3d ego(const GeneratedSequence& seq, int i) {
  return seq.frames[static_cast<std::size_t>(i)].pose.block<3, 1>(0, 3);
}

// Half extents of an object's box across and along its heading.
double halfWidth(const ObjectInfo& o) {
  return 0.5 * (o.box_max.y() - o.box_min.y());
}

int pointsOf(const GeneratedFrame& f, uint16_t instance) {
  int n = 0;
  for (const uint32_t l : f.labels) n += label::instanceOf(l) == instance ? 1 : 0;
  return n;
}

TEST(Scenarios, EveryCaseHasMoversAndStaticClutter) {
  ASSERT_EQ(scenarios().size(), 19u);
  for (const auto& info : scenarios()) {
    const auto& seq = sequenceOf(info.name);
    ASSERT_EQ(seq.frames.size(), kTimes.size()) << info.name;
    std::set<uint16_t> instances;
    int movers = 0, seen_movers = 0;
    const auto& a = seq.frames[0];
    for (const auto& o : seq.objects) {
      EXPECT_TRUE(instances.insert(o.instance).second)
          << info.name << ": instance " << o.instance << " twice";
      EXPECT_EQ(o.moving, label::isMoving(o.semantic)) << info.name << " " << o.name;
      if (!o.moving) {
        EXPECT_TRUE(o.velocity.isZero() && o.acceleration.isZero()) << info.name << " " << o.name;
        continue;
      }
      ++movers;
      seen_movers += pointsOf(a, o.instance) >= 10 ? 1 : 0;
      EXPECT_GT(std::max(o.velocityAt(0.5).norm(), o.velocity.norm()), 0.4) << info.name << " " << o.name;
    }
    EXPECT_GE(movers, 1) << info.name;
    EXPECT_GE(seen_movers, 1) << info.name;
    std::set<uint16_t> classes;
    for (const uint32_t l : a.labels) classes.insert(label::semanticOf(l));
    for (const uint16_t c : {label::kRoad, label::kBuilding, label::kCar, label::kPole, label::kVegetation})
      EXPECT_TRUE(classes.count(c)) << info.name << ": no point of class " << c;
    for (const uint32_t l : a.labels)
      if (label::isMoving(label::semanticOf(l))) {
        ASSERT_NE(label::instanceOf(l), 0) << info.name;
      }
  }
  EXPECT_THROW(generateScenario("nope", 1, sensorProfile("vlp-16"), kTimes), std::invalid_argument);
}

TEST(Scenarios, ObjectNamesAreUnique) {
  for (const auto& info : scenarios()) {
    SceneConfig config;
    std::set<std::string> names;
    for (const auto& o : buildScenario(info.name, 3, config).objects)
      EXPECT_TRUE(names.insert(o.name).second) << info.name << ": " << o.name << " twice";
  }
}

// Same seed, same scene; another seed moves things around.
TEST(Scenarios, DeterministicPerSeedAndJitteredAcrossSeeds) {
  for (const auto& [name, mover] :
       std::vector<std::pair<std::string, std::string>>{{"oncoming", "car-oncoming-1"},
                                                        {"junction-crossing", "car-crossing-left"},
                                                        {"pedestrian-group", "walker-1"}}) {
    SceneConfig c1, c2, c3;
    const Scene a = buildScenario(name, 5, c1), b = buildScenario(name, 5, c2),
                c = buildScenario(name, 6, c3);
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (std::size_t i = 0; i < a.objects.size(); ++i) {
      EXPECT_EQ(a.objects[i].name, b.objects[i].name);
      EXPECT_TRUE(a.objects[i].pose.isApprox(b.objects[i].pose, 0.0));
    }
    EXPECT_EQ(c1.ego_speed, c2.ego_speed);
    ASSERT_GE(a.find(mover), 0) << mover;
    const auto& o5 = a.objects[static_cast<std::size_t>(a.find(mover))];
    const int k = c.find(o5.name);
    ASSERT_GE(k, 0);
    const auto& o6 = c.objects[static_cast<std::size_t>(k)];
    EXPECT_FALSE(o5.pose.translation().isApprox(o6.pose.translation(), 1e-3)) << name;
    EXPECT_NE(o5.velocity.norm(), o6.velocity.norm()) << name;
  }
}

// No mover runs into anything at the frame times: no point of another object lies well inside a
// mover's box, and the mover's own points lie in its box.
TEST(Scenarios, MoversCollideWithNothing) {
  for (const auto& info : scenarios()) {
    for (const uint32_t seed : {1u, 2u}) {
      const auto& seq = sequenceOf(info.name, seed);
      std::map<uint16_t, const ObjectInfo*> movers;
      for (const auto& o : seq.objects)
        if (o.moving) movers[o.instance] = &o;
      for (const auto& f : seq.frames)
        for (std::size_t k = 0; k < f.frame.size(); ++k) {
          const auto& p = (*f.frame.cloud)[k];
          const Vector3d q = (f.pose * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>();
          const uint16_t instance = label::instanceOf(f.labels[k]);
          for (const auto& [id, o] : movers) {
            if (id == instance)
              ASSERT_TRUE(o->contains(q, f.time, 0.12)) << info.name << ": " << o->name << " t " << f.time;
            else
              ASSERT_FALSE(o->contains(q, f.time, -0.1))
                  << info.name << " seed " << seed << ": a point of instance " << instance << " inside "
                  << o->name << " at t " << f.time;
          }
        }
    }
  }
}

TEST(Scenarios, EgoMotions) {
  auto travelled = [](const GeneratedSequence& seq) { return (ego(seq, 3) - ego(seq, 0)).norm(); };
  EXPECT_NEAR(travelled(sequenceOf("ego-standing")), 0.0, 1e-9);
  EXPECT_NEAR(travelled(sequenceOf("ego-slow")), 0.5 * 2.0, 0.5 * 0.3 + 1e-6);
  EXPECT_NEAR(travelled(sequenceOf("ego-fast")), 0.5 * 15.0, 0.5 * 1.5 + 1e-6);
  const auto& turning = sequenceOf("ego-turning");
  const Eigen::Matrix4d t = turning.transformBToA(0, 3);
  const double yaw = std::atan2(t(1, 0), t(0, 0));
  EXPECT_NEAR(yaw, 0.5 * 0.35, 0.5 * 0.05 + 1e-6);  // left, 0.3 to 0.4 rad/s
}

TEST(Scenarios, LeadingCarsKeepTheirDistanceOrOpenOrCloseIt) {
  for (const auto& [name, change] : std::vector<std::pair<std::string, double>>{
           {"leading-same-speed", 0.0}, {"leading-faster", 1.5}, {"leading-slower", -1.5}}) {
    for (const uint32_t seed : {1u, 2u}) {
      const auto& seq = sequenceOf(name, seed);
      const auto& leader = object(seq, "leader");
      const double d0 = position(leader, 0.0).x() - ego(seq, 0).x();
      const double d1 = position(leader, 0.5).x() - ego(seq, 3).x();
      EXPECT_GT(d0, 8.0) << name;
      EXPECT_NEAR(position(leader, 0.0).y(), 0.0, 1e-9) << name << ": not in the ego lane";
      EXPECT_NEAR(d1 - d0, change, change == 0.0 ? 0.1 : 0.16) << name << " seed " << seed;
    }
  }
  const auto& following = sequenceOf("following");
  const auto& follower = object(following, "follower");
  const double d0 = ego(following, 0).x() - position(follower, 0.0).x();
  const double d1 = ego(following, 3).x() - position(follower, 0.5).x();
  EXPECT_GT(d0, 8.0);
  EXPECT_NEAR(d1, d0, 0.25);
}

TEST(Scenarios, PassingOvertakingAndOncomingTraffic) {
  const auto& passing = sequenceOf("passing");
  const double ego_speed = passing.config.ego_speed;
  const auto& passed = object(passing, "car-passed");
  EXPECT_LT(passed.velocity.x(), ego_speed - 3.0);
  EXPECT_LT(std::abs(position(passed, 0.0).x()), 6.0);          // beside the ego
  EXPECT_NEAR(std::abs(position(passed, 0.0).y()), 3.5, 1e-9);  // the adjacent lane

  const auto& overtaking = sequenceOf("overtaking");
  const auto& car = object(overtaking, "car-overtaking");
  EXPECT_GT(car.velocity.x(), overtaking.config.ego_speed + 3.5);
  EXPECT_LT(position(car, 0.0).x(), 0.0);  // from behind

  const auto& oncoming = sequenceOf("oncoming");
  for (const char* name : {"car-oncoming-1", "car-oncoming-2", "truck-oncoming"})
    EXPECT_LT(object(oncoming, name).velocity.x(), -7.0) << name;
}

TEST(Scenarios, CrossingCarsCrossTheEgoPath) {
  for (const uint32_t seed : {1u, 2u, 3u}) {
    const auto& seq = sequenceOf("junction-crossing", seed);
    for (const char* name : {"car-crossing-right", "car-crossing-left"}) {
      const auto& car = object(seq, name);
      EXPECT_NEAR(car.velocity.x(), 0.0, 1e-9) << name;
      EXPECT_GT(std::abs(car.velocity.y()), 7.9) << name;
      EXPECT_GT(position(car, 0.0).x(), ego(seq, 3).x() + 10.0) << name << ": ahead of the ego";
      // Its box reaches the ego's lane (y = 0 in the sequence frame) within the 0.5 s.
      const double y0 = position(car, 0.0).y(), y1 = position(car, 0.5).y(), half_length = car.box_max.x();
      EXPECT_LT(std::min(y0, y1) - half_length, 0.0) << name << " seed " << seed;
      EXPECT_GT(std::max(y0, y1) + half_length, 0.0) << name << " seed " << seed;
    }
  }
}

TEST(Scenarios, PullingAwayStartsFromRest) {
  for (const uint32_t seed : {1u, 2u, 3u}) {
    const auto& seq = sequenceOf("pulling-away", seed);
    int movers = 0;
    for (const auto& o : seq.objects) {
      if (!o.moving) continue;
      ++movers;
      EXPECT_TRUE(o.velocityAt(0.0).isZero()) << o.name;
      const double v = o.velocityAt(0.5).norm();
      EXPECT_GE(v, 0.5) << o.name;
      EXPECT_LE(v, 2.0) << o.name;
      EXPECT_NEAR((position(o, 0.5) - position(o, 0.0)).norm(), 0.25 * v, 1e-9) << o.name;
    }
    EXPECT_EQ(movers, 3);
    EXPECT_NEAR(seq.config.ego_speed, 0.0, 1e-12);
  }
}

TEST(Scenarios, PedestrianGroupsWalkTogether) {
  const auto& seq = sequenceOf("pedestrian-group");
  int walkers = 0, standing = 0;
  for (const auto& o : seq.objects) {
    if (o.semantic == label::kPerson) ++standing;
    if (o.semantic != label::kMovingPerson) continue;
    ++walkers;
    EXPECT_GT(o.velocity.norm(), 1.0) << o.name;
    EXPECT_LT(o.velocity.norm(), 1.7) << o.name;
    double nearest = 1e9;
    for (const auto& other : seq.objects)
      if (&other != &o && other.semantic == label::kMovingPerson)
        nearest = std::min(nearest, (position(other, 0.0) - position(o, 0.0)).norm());
    EXPECT_LT(nearest, 1.5) << o.name;
  }
  EXPECT_EQ(walkers, 9);
  EXPECT_EQ(standing, 3);
}

// Side gaps: a mover's side to the parked cars' or the wall's near face.
TEST(Scenarios, MoversPassCloseToParkedCarsAndWalls) {
  for (const uint32_t seed : {1u, 2u, 3u}) {
    const auto& seq = sequenceOf("parked-beside-movers", seed);
    const auto& mover = object(seq, "car-squeezing");
    double gap = 1e9;
    for (const auto& o : seq.objects) {
      if (o.name.rfind("parked-right-", 0) != 0) continue;
      gap = std::min(gap,
                     (position(mover, 0.0).y() - halfWidth(mover)) - (position(o, 0.0).y() + halfWidth(o)));
    }
    EXPECT_GE(gap, 0.1 - 1e-6) << seed;
    EXPECT_LE(gap, 0.3 + 1e-6) << seed;

    for (const char* name : {"mover-beside-wall", "mover-beside-hedge"}) {
      const auto& s = sequenceOf(name, seed);
      const bool hedge = std::string(name) == "mover-beside-hedge";
      const auto& edge = object(s, hedge ? "hedge" : "wall");
      const double face = (edge.pose * Eigen::Vector4d(0, edge.box_max.y(), 0, 1)).y();
      for (const char* m : {"car-beside", "van-beside"}) {
        const auto& car = object(s, m);
        const double side_gap = position(car, 0.0).y() - halfWidth(car) - face;
        EXPECT_GE(side_gap, hedge ? 0.1 : 0.3 - 1e-6) << name << " " << m;  // the hedge's bumps reach out
        EXPECT_LE(side_gap, 0.7 + 1e-6) << name << " " << m;
      }
    }
  }
}

// A truck drives between the ego and parked cars, hiding more of them frame by frame.
TEST(Scenarios, TruckHidesParkedCars) {
  const auto& seq = sequenceOf("truck-hiding-parked");
  int before = 0, after = 0;
  for (const auto& o : seq.objects)
    if (o.name.rfind("parked-left-", 0) == 0) {
      before += pointsOf(seq.frames[0], o.instance);
      after += pointsOf(seq.frames[3], o.instance);
    }
  EXPECT_GT(before, 100);
  EXPECT_LT(after, 0.8 * before);
}

}  // namespace
}  // namespace dor::sim
