#pragma once

#include <cstdint>

// SemanticKITTI label ids. A .label value packs the class in the lower 16 bits and the
// instance id in the upper 16 bits.
namespace dor::sim::label {

constexpr uint16_t kUnlabeled = 0;
constexpr uint16_t kCar = 10;
constexpr uint16_t kBicycle = 11;
constexpr uint16_t kTruck = 18;
constexpr uint16_t kPerson = 30;
constexpr uint16_t kBicyclist = 31;
constexpr uint16_t kRoad = 40;
constexpr uint16_t kSidewalk = 48;
constexpr uint16_t kBuilding = 50;
constexpr uint16_t kFence = 51;
constexpr uint16_t kOtherStructure = 52;  // walls
constexpr uint16_t kLaneMarking = 60;
constexpr uint16_t kVegetation = 70;
constexpr uint16_t kTrunk = 71;
constexpr uint16_t kTerrain = 72;
constexpr uint16_t kPole = 80;
constexpr uint16_t kTrafficSign = 81;
constexpr uint16_t kMovingCar = 252;
constexpr uint16_t kMovingBicyclist = 253;
constexpr uint16_t kMovingPerson = 254;
constexpr uint16_t kMovingTruck = 258;

constexpr bool isMoving(uint16_t semantic) {
  return semantic >= 252 && semantic <= 259;
}

// The moving counterpart of a movable class; other classes are returned unchanged.
constexpr uint16_t movingClass(uint16_t semantic) {
  switch (semantic) {
    case kCar:
      return kMovingCar;
    case kTruck:
      return kMovingTruck;
    case kBicycle:
    case kBicyclist:
      return kMovingBicyclist;
    case kPerson:
      return kMovingPerson;
    default:
      return semantic;
  }
}

constexpr uint32_t pack(uint16_t semantic, uint16_t instance) {
  return static_cast<uint32_t>(semantic) | (static_cast<uint32_t>(instance) << 16);
}
constexpr uint16_t semanticOf(uint32_t packed) {
  return static_cast<uint16_t>(packed & 0xFFFFu);
}
constexpr uint16_t instanceOf(uint32_t packed) {
  return static_cast<uint16_t>(packed >> 16);
}

}  // namespace dor::sim::label
