#include "dor/sim/Sequence.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "SimTestUtil.hpp"
#include "dor/sim/Labels.hpp"

namespace dor::sim {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector3d;

const ObjectInfo& byName(const GeneratedSequence& seq, const std::string& name) {
  for (const auto& o : seq.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no object " + name);
}

std::map<uint16_t, const ObjectInfo*> byInstance(const GeneratedSequence& seq) {
  std::map<uint16_t, const ObjectInfo*> out;
  for (const auto& o : seq.objects) out[o.instance] = &o;
  return out;
}

Vector3d toSequence(const GeneratedFrame& f, const Point& p) {
  return (f.pose * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>();
}

int pointsOf(const GeneratedFrame& f, uint16_t instance) {
  int n = 0;
  for (const uint32_t l : f.labels) n += label::instanceOf(l) == instance ? 1 : 0;
  return n;
}

// Rays of frame f that hit the object when it stands alone, and those that still see it in
// the full scene.
std::pair<int, int> visibility(const GeneratedSequence& seq, int frame, uint16_t instance) {
  const auto& f = seq.frames[frame];
  const Eigen::Isometry3d pose(f.pose);
  const auto parts = seq.scene->partsAt(f.time);
  std::vector<WorldPart> mine;
  for (const auto& p : parts)
    if (label::instanceOf(p.label) == instance) mine.push_back(p);
  const RayCaster alone(mine, pose.translation()), full(parts, pose.translation());
  const auto elevations = beamElevations(seq.config.lidar);
  const int columns = azimuthColumns(seq.config.lidar);
  int seen_alone = 0, seen = 0;
  for (const double e : elevations)
    for (int c = 0; c < columns; ++c) {
      const double az = 2 * M_PI * c / columns;
      const Vector3d d =
          pose.linear() * Vector3d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), std::sin(e));
      if (!alone.cast(d)) continue;
      ++seen_alone;
      const auto hit = full.cast(d);
      seen += hit && label::instanceOf(hit->label) == instance ? 1 : 0;
    }
  return {seen_alone, seen};
}

TEST(Sequence, SameSeedSameFramesDifferentSeedDifferent) {
  const auto& a = test::defaultSequence();
  const auto b = generateSequence(SceneConfig{});
  SceneConfig other;
  other.seed = 2;
  const auto c = generateSequence(other);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    ASSERT_EQ(a.frames[i].frame.size(), b.frames[i].frame.size());
    EXPECT_EQ(test::xyzi(*a.frames[i].frame.cloud), test::xyzi(*b.frames[i].frame.cloud));
    EXPECT_EQ(a.frames[i].labels, b.frames[i].labels);
  }
  EXPECT_NE(a.frames[0].labels, c.frames[0].labels);
}

TEST(Sequence, SceneHasTheScriptedCast) {
  const auto& seq = test::defaultSequence();
  std::set<std::pair<int, int>> speeds;  // (speed, direction) of moving vehicles
  std::set<uint16_t> moving_classes, static_classes;
  for (const auto& o : seq.objects) {
    EXPECT_NE(o.instance, 0);
    EXPECT_EQ(o.moving, label::isMoving(o.semantic)) << o.name;
    EXPECT_EQ(o.moving, o.velocity.norm() > 0) << o.name;
    (o.moving ? moving_classes : static_classes).insert(o.semantic);
    if (o.semantic == label::kMovingCar)
      speeds.insert({static_cast<int>(std::lround(o.velocity.norm())), o.velocity.x() > 0 ? 1 : -1});
  }
  EXPECT_EQ(seq.movingObjectCount(), 8u);
  EXPECT_EQ(moving_classes, (std::set<uint16_t>{252, 253, 254, 258}));
  for (const uint16_t c : {10, 11, 18, 30, 31, 50, 51, 70, 80, 81})
    EXPECT_TRUE(static_classes.count(c)) << "no static object of class " << c;
  EXPECT_EQ(speeds, (std::set<std::pair<int, int>>{{5, 1}, {5, -1}, {15, 1}, {15, -1}}));
  for (const char* name : {"truck-passing", "parked-car-occluded", "pedestrian-sidewalk",
                           "pedestrian-crossing", "cyclist", "parked-truck"})
    EXPECT_NO_THROW(byName(seq, name));
  std::set<uint16_t> labelled;
  for (const uint32_t l : seq.frames[0].labels) labelled.insert(label::semanticOf(l));
  for (const uint16_t c : {10, 18, 40, 48, 50, 60, 70, 71, 72, 80, 252, 253, 254, 258})
    EXPECT_TRUE(labelled.count(c)) << "no point of class " << c;
}

TEST(Sequence, CarsAreBodyCabinAndWheels) {
  const auto& seq = test::defaultSequence();
  for (const auto& o : seq.scene->objects) {
    if (o.semantic != label::kCar && o.semantic != label::kMovingCar) continue;
    int boxes = 0, wheels = 0;
    double top = 0.0;
    for (const auto& p : o.parts) {
      boxes += p.primitive.shape == Shape::Box ? 1 : 0;
      wheels += p.primitive.shape == Shape::Cylinder ? 1 : 0;
      top = std::max(top, bounds(p.primitive).hi.z());
    }
    EXPECT_GE(boxes, 2) << o.name;
    EXPECT_EQ(wheels, 4) << o.name;
    EXPECT_GT(top, 1.4) << o.name;
  }
}

// Every point carrying an instance lies inside that object's box at its frame's time (moving
// ones included), and no other point lies well inside a moving object's box.
TEST(Sequence, LabelsAgreeWithObjectBoxes) {
  const auto curve = generateSequence(test::curveConfig(0.3, 3));
  for (const auto* seq : {&test::defaultSequence(), &curve}) {
    const auto objects = byInstance(*seq);
    for (const auto& f : seq->frames) {
      std::map<uint16_t, int> moving_points;
      for (std::size_t k = 0; k < f.frame.size(); ++k) {
        const uint16_t inst = label::instanceOf(f.labels[k]);
        const Vector3d p = toSequence(f, (*f.frame.cloud)[k]);
        if (inst != 0) {
          ASSERT_TRUE(objects.count(inst));
          const ObjectInfo& o = *objects.at(inst);
          ASSERT_TRUE(o.contains(p, f.time, 0.12)) << o.name << " point " << k << " t " << f.time;
          EXPECT_EQ(label::semanticOf(f.labels[k]) >= 252, o.moving);
          if (o.moving) ++moving_points[inst];
        }
        for (const auto& [id, o] : objects) {
          if (o->moving && id != inst) {
            ASSERT_FALSE(o->contains(p, f.time, -0.15)) << "foreign point inside " << o->name;
          }
        }
      }
      if (seq == &test::defaultSequence() && f.time == 0.0) {
        EXPECT_EQ(moving_points.size(), 8u) << "every moving object is seen";
      }
    }
  }
}

// Occlusion is real: re-casting each point's ray finds the point's surface first, at the
// point's range within the range noise.
TEST(Sequence, EveryPointIsTheFirstHitOnItsRay) {
  const auto& seq = test::defaultSequence();
  for (int i = 0; i < static_cast<int>(seq.frames.size()); ++i) {
    const auto& f = seq.frames[i];
    const RayCaster caster = casterForFrame(seq, i);
    const Eigen::Matrix3d r = f.pose.block<3, 3>(0, 0);
    double sum = 0.0, sum2 = 0.0;
    int label_mismatch = 0;
    for (std::size_t k = 0; k < f.frame.size(); ++k) {
      const auto& p = (*f.frame.cloud)[k];
      const Vector3d local(p.x, p.y, p.z);
      const auto hit = caster.cast((r * local).normalized());
      ASSERT_TRUE(hit) << "point " << k;
      const double residual = local.norm() - hit->range;
      ASSERT_LT(std::abs(residual), 0.12) << "point " << k << " is not on the first surface";
      sum += residual;
      sum2 += residual * residual;
      label_mismatch += hit->label != f.labels[k] ? 1 : 0;
    }
    const double n = static_cast<double>(f.frame.size());
    EXPECT_NEAR(sum / n, 0.0, 0.001);
    EXPECT_NEAR(std::sqrt(sum2 / n), seq.config.lidar.range_noise, 0.002);
    EXPECT_LE(label_mismatch, static_cast<int>(n * 1e-4));
  }
}

// A static object becomes occluded by a moving one: the truck in the left outer lane drives
// between the sensor and the parked car.
TEST(Sequence, PassingTruckHidesParkedCar) {
  SceneConfig c;
  c.frames = 3;
  const auto seq = generateSequence(c);
  const auto& car = byName(seq, "parked-car-occluded");
  const auto& truck = byName(seq, "truck-passing");
  const int p0 = pointsOf(seq.frames[0], car.instance), p1 = pointsOf(seq.frames[1], car.instance),
            p2 = pointsOf(seq.frames[2], car.instance);
  EXPECT_GT(p0, 200);
  EXPECT_LT(p1, 0.8 * p0);
  EXPECT_LT(p2, 0.5 * p0);
  const auto [alone, seen] = visibility(seq, 1, car.instance);
  EXPECT_GT(alone, 1000);
  EXPECT_LT(seen, alone / 2);
  EXPECT_GT(pointsOf(seq.frames[1], truck.instance), 1000);
}

// Moving objects partly hidden by parked cars.
TEST(Sequence, PedestriansArePartlyOccluded) {
  const auto& seq = test::defaultSequence();
  for (const char* name : {"pedestrian-sidewalk", "pedestrian-crossing"}) {
    const auto [alone, seen] = visibility(seq, 0, byName(seq, name).instance);
    EXPECT_GT(seen, 10) << name;
    EXPECT_LT(seen, 0.7 * alone) << name;
  }
}

TEST(Sequence, EgoMotionStraightAndCurve) {
  const auto& straight = test::defaultSequence();
  EXPECT_TRUE(straight.frames[0].pose.isApprox(Matrix4d::Identity(), 1e-12));
  const Matrix4d t = straight.transformBToA(0, 1);
  EXPECT_NEAR(t(0, 3), 0.9, 1e-9);
  EXPECT_NEAR(t.col(3).segment(1, 2).norm(), 0.0, 1e-9);
  EXPECT_TRUE(t.topLeftCorner(3, 3).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_TRUE((straight.transformBToA(1, 0) * t).isApprox(Matrix4d::Identity(), 1e-12));
  EXPECT_THROW(straight.transformBToA(0, 2), std::out_of_range);

  const auto curve = generateSequence(test::curveConfig(0.1, 2));
  const Matrix4d c = curve.transformBToA(0, 1);
  const double yaw = std::atan2(c(1, 0), c(0, 0));
  EXPECT_NEAR(yaw, 0.15 * 0.1, 1e-9);
  EXPECT_NEAR(c.col(3).head(3).norm(), 0.9, 1e-3);
  EXPECT_NEAR(c(2, 3), 0.0, 1e-12);
  EXPECT_GT(c(1, 3), 0.0);  // turning left
}

TEST(Sequence, FrameTimesFollowTheGap) {
  SceneConfig c = test::curveConfig(0.3, 5);
  c.lidar.points_scale = 0.1;
  const auto seq = generateSequence(c);
  ASSERT_EQ(seq.frames.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(seq.frames[i].time, 0.3 * i);
  // Moving objects move by velocity * time between frames.
  const auto& truck = byName(seq, "truck-passing");
  const Matrix4d moved = truck.poseAt(seq.frames[4].time);
  EXPECT_TRUE((moved.block<3, 1>(0, 3) - truck.pose.block<3, 1>(0, 3)).isApprox(truck.velocity * 1.2, 1e-12));
  EXPECT_NEAR(truck.velocity.norm(), 8.0, 1e-12);
}

// Integrating the IMU naively over the gap recovers the true transform.
TEST(Sequence, ImuIntegratesToTheTrueTransform) {
  for (const double gap : {0.1, 0.5}) {
    for (const bool curve : {false, true}) {
      SceneConfig c = curve ? test::curveConfig(gap, 2) : SceneConfig{};
      c.gap = gap;
      c.lidar.points_scale = 0.05;
      const auto seq = generateSequence(c);
      ASSERT_EQ(seq.imu.size(), static_cast<std::size_t>(std::lround(gap * 100)) + 1);
      Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
      Vector3d p = Vector3d::Zero();
      for (std::size_t k = 0; k + 1 < seq.imu.size(); ++k) {
        const auto& a = seq.imu[k];
        const auto& b = seq.imu[k + 1];
        const double dt = b.time - a.time;
        EXPECT_NEAR(dt, 0.01, 1e-12);
        const Vector3d w = 0.5 * (a.angular_velocity + b.angular_velocity) * dt;
        const Eigen::Matrix3d step = w.norm() > 0
                                         ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()
                                         : Eigen::Matrix3d::Identity();
        const Eigen::Matrix3d mid = r * Eigen::AngleAxisd(0.5 * w.norm(), w.normalized()).toRotationMatrix();
        p += mid * (0.5 * (a.linear_velocity + b.linear_velocity) * dt);
        r = r * step;
      }
      const Matrix4d truth = seq.transformBToA(0, 1);
      EXPECT_LT((p - truth.block<3, 1>(0, 3)).norm(), 0.01 + 0.01 * gap) << gap << " " << curve;
      const Eigen::AngleAxisd err(r.transpose() * truth.block<3, 3>(0, 0));
      EXPECT_LT(std::abs(err.angle()), 0.003) << gap << " " << curve;
    }
  }
}

TEST(Sequence, RejectsBadConfig) {
  auto bad = [](auto edit) {
    SceneConfig c;
    edit(c);
    return c;
  };
  EXPECT_THROW(generateSequence(bad([](SceneConfig& c) { c.lidar.beams = 32; })), std::invalid_argument);
  EXPECT_THROW(generateSequence(bad([](SceneConfig& c) { c.frames = 0; })), std::invalid_argument);
  EXPECT_THROW(generateSequence(bad([](SceneConfig& c) { c.gap = 0.0; })), std::invalid_argument);
  EXPECT_THROW(generateSequence(bad([](SceneConfig& c) { c.lidar.points_scale = -1; })),
               std::invalid_argument);
}

}  // namespace
}  // namespace dor::sim
