#pragma once
/// @file The parts catalogue: RoboGen's modules with their dimensions and masses, one data table
/// (SPEC §1, §9). Every other piece of code (overlap check, simulator, CAD export, BOM) reads it from here.

#include <optional>
#include <span>
#include <string_view>

namespace recolab::body {

enum class PartType : unsigned char {
  Core,             ///< core brick: root, IMU, controller, battery; 4 child slots
  FixedBrick,       ///< passive brick; 3 child slots
  ParametricJoint,  ///< rigid bar of evolvable length and tilt; 1 child slot
  ActiveHinge,      ///< servo-driven hinge; 1 child slot, one motor output
  PassiveHinge,     ///< free hinge; 1 child slot
  LightSensor,      ///< leaf; one input
  IrSensor,         ///< leaf; one input (distance raycast)
};
inline constexpr int kPartTypeCount = 7;

/// One row of the catalogue. Lengths in metres, masses in kilograms.
struct PartSpec {
  PartType type;
  std::string_view name;         ///< ReCoLab JSON name ("core", "fixed_brick", ...)
  std::string_view robogenType;  ///< RoboGen's type ("CoreComponent", ...)
  int childSlots;                ///< slots children can attach to (the parent-side slot not counted)
  int paramCount;                ///< evolvable parameters, each normalised to [0,1]
  int inputs;                    ///< sensor input neurons this part contributes
  int outputs;                   ///< motor output neurons this part contributes
  double mass;                   ///< total mass of the part, kg
  bool printable;                ///< has 3D-printed parts (CAD export)
};

/// The catalogue row of `type`.
const PartSpec& partSpec(PartType type);
/// All rows, in enum order.
std::span<const PartSpec> partCatalogue();
/// Lookup by ReCoLab name or by RoboGen type name (case-sensitive).
std::optional<PartType> partTypeFromName(std::string_view name);
std::optional<PartType> partTypeFromRobogen(std::string_view robogenType);

inline bool isSensor(PartType t) {
  return t == PartType::LightSensor || t == PartType::IrSensor;
}
inline bool isMotor(PartType t) {
  return t == PartType::ActiveHinge;
}

/// Dimensions from RoboGen's sources (SPEC §9), in metres and kilograms. The single source of truth.
namespace dims {
inline constexpr double kBrickSize = 0.041;     ///< core / fixed brick edge (x and y)
inline constexpr double kBrickHeight = 0.0355;  ///< core / fixed brick height (z)
inline constexpr double kCoreMass = 0.0445;
inline constexpr double kBrickMass = 0.0102;
inline constexpr double kSlotWidth = 0.034;  ///< connection slot plate edge
inline constexpr double kSlotThickness = 0.0015;
inline constexpr double kHingeSlotMass = 0.002;  ///< each of the two slots of a hinge
inline constexpr double kServoLength = 0.0275, kServoWidth = 0.0365, kServoHeight = 0.01625,
                        kServoMass = 0.013;
inline constexpr double kFrameLength = 0.0205, kFrameWidth = 0.036, kFrameHeight = 0.013, kFrameMass = 0.001;
inline constexpr double kPassiveLeafLength = 0.0205, kPassiveLeafWidth = 0.020, kPassiveLeafThickness = 0.002;
inline constexpr double kPassiveLeafMass = 0.001;
inline constexpr double kBarMinLength = 0.02, kBarMaxLength = 0.10;  ///< parametric joint bar length range
inline constexpr double kBarMinTiltDeg = -90.0, kBarMaxTiltDeg = 90.0;
inline constexpr double kBarSlotMass = 0.001;
inline constexpr double kBarMassPerMetre = 0.137;  ///< 1.37 g per cm
inline constexpr double kBarRadius = 0.005;
inline constexpr double kLightSensorRadius = 0.004, kLightSensorHeight = 0.006, kLightSensorMass = 0.002;
inline constexpr double kIrSensorX = 0.0055, kIrSensorY = 0.0233, kIrSensorZ = 0.023, kIrSensorMass = 0.002;
}  // namespace dims

}  // namespace recolab::body
