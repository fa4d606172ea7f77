// SPDX-License-Identifier: GPL-3.0-or-later
// The parts catalogue (SPEC §1, §9): one row per part type, masses summed from the dims table so the
// numbers cannot drift apart from the geometry.

#include "recolab/body/parts.hpp"

#include <array>

namespace recolab::body {

namespace {

using namespace dims;

// Parametric joint: two slot plates plus a bar; the catalogue mass is the one at the default (mid-range)
// length. The exact mass for given parameters comes from partGeometry().
constexpr double kBarDefaultLength = 0.5 * (kBarMinLength + kBarMaxLength);

constexpr std::array<PartSpec, kPartTypeCount> kCatalogue{{
    {PartType::Core, "core", "CoreComponent", 4, 0, 6, 0, kCoreMass, false},
    {PartType::FixedBrick, "fixed_brick", "FixedBrick", 3, 0, 0, 0, kBrickMass, true},
    {PartType::ParametricJoint, "parametric_joint", "ParametricJoint", 1, 2, 0, 0,
     2 * kBarSlotMass + kBarMassPerMetre*(kBarFixedLength + kBarRadius + kBarDefaultLength + kBarRadius),
     true},
    {PartType::ActiveHinge, "active_hinge", "ActiveHinge", 1, 0, 0, 1,
     2 * kHingeSlotMass + kFrameMass + kServoMass, true},
    {PartType::PassiveHinge, "passive_hinge", "PassiveHinge", 1, 0, 0, 0,
     2 * kHingeSlotMass + 2 * kPassiveLeafMass, true},
    {PartType::LightSensor, "light_sensor", "LightSensor", 0, 0, 1, 0, kLightSensorMass, false},
    {PartType::IrSensor, "ir_sensor", "IrSensor", 0, 0, 1, 0, kIrSensorMass, false},
    {PartType::CoreNoImu, "core_no_imu", "CoreComponentNoIMU", 4, 0, 0, 0, kCoreMass, false},
    {PartType::Rotator, "rotator", "Rotator", 1, 0, 0, 1,
     kRotationalSlotMass + kRotServoMass + kRotatorConnectionMass, false},
    {PartType::PassiveWheel, "passive_wheel", "PassiveWheel", 0, 1, 0, 0,
     kRotationalSlotMass + kAxleMass + kPassiveWheelMass, false},
    {PartType::ActiveWheel, "active_wheel", "ActiveWheel", 0, 1, 0, 1,
     kRotationalSlotMass + kRotServoMass + kActiveWheelMass, false},
    {PartType::ActiveWheg, "active_wheg", "ActiveWheg", 0, 1, 0, 1,
     kRotationalSlotMass + kRotServoMass + kWhegMass, false},
}};

}  // namespace

const PartSpec& partSpec(PartType type) {
  return kCatalogue[static_cast<std::size_t>(type)];
}

std::span<const PartSpec> partCatalogue() {
  return kCatalogue;
}

std::optional<PartType> partTypeFromName(std::string_view name) {
  for (const auto& s : kCatalogue) {
    if (s.name == name || s.robogenType == name) return s.type;
  }
  return std::nullopt;
}

std::optional<PartType> partTypeFromRobogen(std::string_view robogenType) {
  for (const auto& s : kCatalogue) {
    if (s.robogenType == robogenType) return s.type;
  }
  // Older RoboGen files name the infrared sensor "IrSensor" and some tools write "IRSensor".
  if (robogenType == "IRSensor") return PartType::IrSensor;
  return std::nullopt;
}

}  // namespace recolab::body
