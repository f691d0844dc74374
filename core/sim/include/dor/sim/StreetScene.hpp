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
// The ego starts at x = 0 in the right inner lane (y = -1.75) driving +x. Scripted objects
// (names; position at t = 0; velocity):
//   car-slow-ahead       moving car, right outer lane, 40 m ahead, +5 m/s
//   car-fast-ahead       moving car, ego lane, 22 m ahead, +15 m/s
//   car-fast-oncoming    moving car, left inner lane, 45 m ahead, -15 m/s
//   car-slow-behind      moving car, left inner lane, 20 m behind, -5 m/s (driving away)
//   truck-passing        moving truck (9 m), left outer lane, 15.5 m ahead, -8 m/s: drives
//                        between the sensor and parked-car-occluded, hiding more of it each frame
//   cyclist              moving bicyclist, right outer lane (y = -6.2), 28 m ahead, +5 m/s
//   pedestrian-sidewalk  moving person, right sidewalk, 14 m ahead, +1.4 m/s; mostly hidden
//                        behind the parked cars (legs and torso)
//   pedestrian-crossing  moving person stepping out between parked cars on the right, 20 m
//                        ahead, crossing towards the centre at 1.3 m/s; legs hidden by
//                        parked-car-by-crossing
//   parked-car-occluded  (left, 13 m ahead), parked-car-right (9 m), parked-car-by-crossing
//   (15.2 m), parked-truck (right, 30 m behind), bicyclist-waiting (static, right parking lane,
//   12 m behind), person-standing (left sidewalk, 6 m), bicycle-parked-1/2 (right sidewalk, 3 m)
// Trees keep their crowns above 2.2 m so walkers pass under them. Objects keep constant
// velocity, so sequences much longer than ~5 s may drive movers through other objects.
// Everything else (buildings, trees, bushes, poles, signs, fences, parked cars) is procedural
// over x in [x_begin, x_end].
Scene buildStreetScene(const SceneConfig& config, double x_begin, double x_end);

}  // namespace dor::sim
