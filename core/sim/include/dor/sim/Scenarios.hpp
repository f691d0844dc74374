#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dor/sim/Scene.hpp"
#include "dor/sim/SceneConfig.hpp"
#include "dor/sim/SensorProfile.hpp"
#include "dor/sim/Sequence.hpp"

namespace dor::sim {

// The traffic case library: each case is a street (or a junction) with its ego motion, its
// movers and static clutter (buildings, trees, poles, parked cars), deterministic per seed and
// jittered per seed (positions, speeds, car sizes). Movers carry moving classes (252-259),
// every object an instance id, and ObjectInfo gives each one's velocity and acceleration.
// The ego starts at x = 0 in the right inner lane driving +x (street frame, StreetScene.hpp).
struct ScenarioInfo {
  std::string name;         // "leading-same-speed"
  std::string description;  // one line
};
const std::vector<ScenarioInfo>& scenarios();

// The case's scene in the street frame and its ego motion (seed, motion, speed, acceleration,
// yaw rate set in `config`; its sensors untouched). Throws std::invalid_argument naming the
// known cases.
Scene buildScenario(const std::string& name, uint32_t seed, SceneConfig& config);

// The case seen by `sensor` at `times` (s, ascending from 0); frames are named
// "<name> seed <seed> frame I".
GeneratedSequence generateScenario(const std::string& name, uint32_t seed, const SensorProfile& sensor,
                                   const std::vector<double>& times);

}  // namespace dor::sim
