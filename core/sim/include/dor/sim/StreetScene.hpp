#pragma once

#include "dor/sim/Scene.hpp"
#include "dor/sim/SceneConfig.hpp"

namespace dor::sim {

// A procedural street in the street frame: x along the street, y to the left, z up, road at
// z = 0. Deterministic for config.seed. Layout across the street (m):
//   |y| < 9   road: lanes centred at +-1.75 and +-5.25, parking lanes at +-7.95 (right-hand
//             traffic), lane markings painted at y = 0, +-3.5 (dashed), +-7
//   9..13     raised sidewalk (15 cm kerb): lamp posts, signs, trees
//   > 13      terrain (grass) with building blocks from ~13.5, alleys between them
// The ego starts at x = 0 in the right inner lane driving +x. Scripted objects (names; position
// at t = 0, velocity):
//   car-slow-ahead       moving car, right outer lane 14 m ahead, +5 m/s
//   car-fast-ahead       moving car, ego lane 22 m ahead, +15 m/s
//   car-fast-oncoming    moving car, left inner lane 45 m ahead, -15 m/s
//   car-slow-behind      moving car, left inner lane 20 m behind, -5 m/s (driving away)
//   truck-passing        moving truck, left outer lane, -8 m/s: passes between the sensor and
//                        parked-car-occluded, hiding more of it every frame
//   cyclist              moving bicyclist, right lane edge 30 m ahead, +5 m/s
//   pedestrian-sidewalk  moving person on the right sidewalk, +1.4 m/s, legs hidden by
//                        parked-car-right
//   pedestrian-crossing  moving person stepping out between parked cars on the left 34 m
//                        ahead, crossing at 1.3 m/s, partly hidden by parked-car-by-crossing
//   parked-car-occluded, parked-car-right, parked-car-by-crossing, parked-truck (30 m behind),
//   bicyclist-waiting (static, right parking lane 12 m behind), person-standing (left
//   sidewalk), bicycle-parked-1/2 (right sidewalk)
// Everything else (buildings, trees, bushes, poles, signs, fences, parked cars) is procedural
// over x in [x_begin, x_end].
Scene buildStreetScene(const SceneConfig& config, double x_begin, double x_end);

}  // namespace dor::sim
