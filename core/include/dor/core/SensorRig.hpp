#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dor/core/Frame.hpp"

namespace dor {

// The sensors a frame's points were measured from, in the coordinates the frame is judged in:
// each sensor's origin and each point's sensor. One sensor for an ordinary frame.
struct FrameSensors {
  std::vector<Eigen::Vector3f> origins{Eigen::Vector3f::Zero()};  // m, per sensor, at least one
  std::vector<std::uint8_t> of;  // per point of the frame's cloud; empty: every point is sensor 0's

  std::size_t count() const { return origins.size(); }
  int sensorOf(int point) const { return of.empty() ? 0 : of[static_cast<std::size_t>(point)]; }
  const Eigen::Vector3f& originOf(int point) const {
    return origins[static_cast<std::size_t>(sensorOf(point))];
  }
  // The sensor that measured most of `members`, the lowest index on a tie.
  int dominant(const Indices& members) const;
  // `indices` by sensor, each in the order given.
  std::vector<Indices> split(const Indices& indices) const;
  // The origins moved by `transform`, as the frame's points are (double, as transformCloud is
  // handed its matrix).
  FrameSensors transformed(const Eigen::Matrix4d& transform) const;
};

// The frame's sensors in its own coordinates: Frame::sensor_origins and point_sensor, or its one
// sensor at sensor_origin. Throws std::invalid_argument naming the frame when point_sensor does
// not hold one valid sensor per point.
FrameSensors sensorsOf(const Frame& frame);

// A rig as a user describes it (a JSON file, `dor run --rig`, the GUI's input):
//   {"sensors": [{"name": "upper", "origin": [0, 0, 0], "rings": [0, 31]},
//                {"name": "lower", "origin": [0.1, 0, -0.5], "rings": [32, 63]}]}
// `origin`: the sensor's position in the clouds' own coordinates (m); only the position matters to
// visibility. Each point's sensor comes from the cloud's `sensor` field (an index into
// `sensors`), else from its `ring` field through the sensors' inclusive `rings` ranges.
struct SensorRig {
  struct Sensor {
    std::string name;
    Eigen::Vector3f origin = Eigen::Vector3f::Zero();
    std::optional<std::pair<int, int>> rings;  // first and last ring, inclusive
  };
  std::vector<Sensor> sensors;
};

// Throws std::runtime_error "<path>: <problem>" on a missing or malformed file: not JSON, no
// sensors, more than 255 of them, an origin that is not three finite numbers, a ring range that
// is not two ascending numbers or that overlaps another sensor's.
SensorRig readSensorRig(const std::string& path);

// Gives the frame the rig's origins and each point its sensor. Throws std::runtime_error
// "<frame.source>: <problem>" when a rig of several sensors meets a frame without a `sensor` or
// a `ring` field (or rings without the sensors' ranges), a sensor index beyond the rig, or a ring
// no sensor's range holds. A rig of one sensor only sets the frame's origin.
void applySensorRig(const SensorRig& rig, Frame& frame);

}  // namespace dor
