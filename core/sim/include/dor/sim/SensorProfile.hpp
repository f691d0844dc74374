#pragma once

#include <string>
#include <vector>

#include "dor/sim/Lidar.hpp"
#include "dor/sim/SceneConfig.hpp"

namespace dor::sim {

// A real sensor (or rig of sensors) as the generator models it: the published beam elevation
// table, azimuth step, range noise, dropout and mount height.
struct SensorProfile {
  std::string name;            // "hdl-64e", the key for --sensor
  std::string description;     // one line, for tables and help
  LidarConfig lidar;           // the primary sensor; its mount height places the vehicle
  std::vector<RigSensor> rig;  // further sensors, each cast from its own origin (rigOrigin)
};

// hdl-64e (KITTI; the 64-beam preset), vlp-16, vlp-32c, vlp-32c-dual (two VLP-32C stacked, the
// lower one upside down), os1-128.
const std::vector<SensorProfile>& sensorProfiles();
// Throws std::invalid_argument naming the known profiles.
const SensorProfile& sensorProfile(const std::string& name);
// Sets config's sensors (lidar and rig) to the profile's.
void applyProfile(const SensorProfile& profile, SceneConfig& config);

// deg, the median angle between adjacent beams within 10 deg of the horizon (where the
// objects are), over all of the profile's sensors as mounted.
double lineSpacingDeg(const SensorProfile& profile);

}  // namespace dor::sim
