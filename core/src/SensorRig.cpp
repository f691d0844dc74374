#include "dor/core/SensorRig.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace dor {

int FrameSensors::dominant(const Indices& members) const {
  if (count() == 1) return 0;
  std::vector<int> votes(count(), 0);
  for (int i : members) ++votes[static_cast<std::size_t>(sensorOf(i))];
  return static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
}

std::vector<Indices> FrameSensors::split(const Indices& indices) const {
  if (count() == 1) return {indices};
  std::vector<Indices> out(count());
  for (int i : indices) out[static_cast<std::size_t>(sensorOf(i))].push_back(i);
  return out;
}

FrameSensors FrameSensors::transformed(const Eigen::Matrix4d& transform) const {
  FrameSensors out = *this;
  for (Eigen::Vector3f& o : out.origins)
    o = (transform * o.cast<double>().homogeneous()).head<3>().cast<float>();
  return out;
}

FrameSensors sensorsOf(const Frame& frame) {
  FrameSensors s;
  if (frame.sensor_origins.size() < 2) {
    s.origins = {frame.sensor_origin};
    return s;
  }
  if (frame.point_sensor.size() != frame.size())
    throw std::invalid_argument(frame.source + ": " + std::to_string(frame.point_sensor.size()) +
                                " point sensors for " + std::to_string(frame.size()) + " points");
  for (const std::uint8_t k : frame.point_sensor)
    if (k >= frame.sensor_origins.size())
      throw std::invalid_argument(frame.source + ": a point of sensor " + std::to_string(k) +
                                  " in a rig of " + std::to_string(frame.sensor_origins.size()));
  s.origins = frame.sensor_origins;
  s.of = frame.point_sensor;
  return s;
}

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& problem) {
  throw std::runtime_error(where + ": " + problem);
}

}  // namespace

SensorRig readSensorRig(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open the rig file");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    fail(path, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!json.is_object() || !json.contains("sensors") || !json["sensors"].is_array() ||
      json["sensors"].empty())
    fail(path, "expected {\"sensors\": [{\"origin\": [x, y, z]}, ...]} with at least one sensor");
  if (json["sensors"].size() > 255) fail(path, "more than 255 sensors");
  SensorRig rig;
  for (std::size_t k = 0; k < json["sensors"].size(); ++k) {
    const nlohmann::json& s = json["sensors"][k];
    const std::string where = "sensor " + std::to_string(k);
    if (!s.is_object()) fail(path, where + " is not an object");
    SensorRig::Sensor sensor;
    sensor.name = s.contains("name") && s["name"].is_string() ? s["name"].get<std::string>() : where;
    const auto numbers = [&](const char* key, std::size_t n) {
      const bool ok = s.contains(key) && s[key].is_array() && s[key].size() == n &&
                      std::all_of(s[key].begin(), s[key].end(), [](const nlohmann::json& v) {
                        return v.is_number() && std::isfinite(v.get<double>());
                      });
      if (!ok) fail(path, where + ": '" + key + "' must be " + std::to_string(n) + " finite numbers");
      return s[key].get<std::vector<double>>();
    };
    const std::vector<double> origin = numbers("origin", 3);
    sensor.origin = Eigen::Vector3d(origin[0], origin[1], origin[2]).cast<float>();
    if (s.contains("rings")) {
      const std::vector<double> rings = numbers("rings", 2);
      if (rings[0] < 0 || rings[1] < rings[0] || rings[1] > 65535 || rings[0] != std::floor(rings[0]) ||
          rings[1] != std::floor(rings[1]))
        fail(path, where + ": 'rings' must be two whole numbers, first <= last, within 0..65535");
      sensor.rings = std::make_pair(static_cast<int>(rings[0]), static_cast<int>(rings[1]));
      for (const auto& other : rig.sensors)
        if (other.rings && other.rings->first <= sensor.rings->second &&
            sensor.rings->first <= other.rings->second)
          fail(path, where + ": its rings overlap those of " + other.name);
    }
    rig.sensors.push_back(sensor);
  }
  return rig;
}

void applySensorRig(const SensorRig& rig, Frame& frame) {
  if (rig.sensors.size() == 1) {
    frame.sensor_origin = rig.sensors.front().origin;
    return;
  }
  std::vector<std::uint8_t> sensorOf(frame.size());
  if (!frame.sensor_field.empty()) {
    for (std::size_t i = 0; i < frame.size(); ++i) {
      if (frame.sensor_field[i] >= rig.sensors.size())
        fail(frame.source, "point " + std::to_string(i) + " has sensor " +
                               std::to_string(frame.sensor_field[i]) + ", but the rig has " +
                               std::to_string(rig.sensors.size()) + " sensors");
      sensorOf[i] = static_cast<std::uint8_t>(frame.sensor_field[i]);
    }
  } else if (!frame.ring.empty()) {
    if (std::any_of(rig.sensors.begin(), rig.sensors.end(), [](const auto& s) { return !s.rings; }))
      fail(frame.source,
           "the rig's sensors need 'rings' ranges to assign this cloud's points by their ring field");
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const int ring = frame.ring[i];
      const auto owner = std::find_if(rig.sensors.begin(), rig.sensors.end(), [&](const auto& s) {
        return ring >= s.rings->first && ring <= s.rings->second;
      });
      if (owner == rig.sensors.end())
        fail(frame.source, "point " + std::to_string(i) + " has ring " + std::to_string(ring) +
                               ", which no sensor of the rig holds");
      sensorOf[i] = static_cast<std::uint8_t>(owner - rig.sensors.begin());
    }
  } else {
    fail(frame.source, "a rig of " + std::to_string(rig.sensors.size()) +
                           " sensors needs each point's sensor: the cloud has no 'sensor' or 'ring' field");
  }
  frame.sensor_origins.clear();
  for (const auto& s : rig.sensors) frame.sensor_origins.push_back(s.origin);
  frame.point_sensor = std::move(sensorOf);
  // The reference point: the mean of the sensors' positions.
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  for (const auto& o : frame.sensor_origins) mean += o;
  frame.sensor_origin = mean / static_cast<float>(frame.sensor_origins.size());
}

}  // namespace dor
