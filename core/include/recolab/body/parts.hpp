// SPDX-License-Identifier: GPL-3.0-or-later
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
  // RoboGen's rotational components and its IMU-less core (ALLOW_ROTATIONAL_COMPONENTS). Appended, so the
  // numbers above (and part weights stored by older versions) keep their meaning.
  CoreNoImu,     ///< core brick without the IMU: root, no inputs; 4 child slots
  Rotator,       ///< servo turning its far plate about the limb's axis (velocity-driven); 1 child slot
  PassiveWheel,  ///< free wheel on an axle along the limb's axis; leaf
  ActiveWheel,   ///< servo-driven wheel (velocity-driven); leaf, one motor output
  ActiveWheg,    ///< servo-driven three-spoked wheel-leg (velocity-driven); leaf, one motor output
};
inline constexpr int kPartTypeCount = 12;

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
/// The root part: a core, with or without its IMU.
inline bool isCore(PartType t) {
  return t == PartType::Core || t == PartType::CoreNoImu;
}
/// Parts whose motor turns continuously at the speed the brain asks for (RoboGen's RotationMotor), not to
/// an angle (its ServoMotor).
inline bool isRotationMotor(PartType t) {
  return t == PartType::Rotator || t == PartType::ActiveWheel || t == PartType::ActiveWheg;
}
inline bool isMotor(PartType t) {
  return t == PartType::ActiveHinge || isRotationMotor(t);
}

/// Dimensions and masses of RoboGen's part models (lis-epfl/robogen 8b710b9, src/model/components/), in
/// metres and kilograms: the single source of truth for the RoboGen build (geometry.cpp), the CAD export
/// and the docs' parts table (docs/formats.md).
namespace dims {
// Core and fixed brick (CoreComponentModel): a 41 x 41 x 35.5 mm box; slots sit 1.5 mm inside each face.
inline constexpr double kBrickSize = 0.041;     ///< core / fixed brick edge (x and y)
inline constexpr double kBrickHeight = 0.0355;  ///< core / fixed brick height (z)
inline constexpr double kCoreMass = 0.0445;     ///< brick with electronics and battery
inline constexpr double kBrickMass = 0.0102;
inline constexpr double kSlotThickness = 0.0015;  ///< every slot plate
inline constexpr double kSlotWidth = 0.034;       ///< slot plate edge
/// A brick's slot point: this far from its centre along the face normal (41/2 - 1.5 mm).
inline constexpr double kBrickSlotDepth = kBrickSize / 2 - kSlotThickness;
/// Extra gap between two bricks (or core and brick) joined face to face (RoboGen's 2 x slot thickness).
inline constexpr double kBrickBrickGap = 2 * kSlotThickness;
// Active hinge (ActiveHingeModel): slot plate, frame, servo, slot plate; hinge inside the frame.
inline constexpr double kHingeSlotMass = 0.002;  ///< each of the two slot plates
inline constexpr double kFrameLength = 0.0205, kFrameWidth = 0.036, kFrameHeight = 0.013, kFrameMass = 0.001;
inline constexpr double kFrameRotationOffset = 0.014;  ///< hinge axis from the frame's near end
inline constexpr double kServoLength = 0.0275, kServoWidth = 0.0365, kServoHeight = 0.01625,
                        kServoMass = 0.013;
inline constexpr double kServoRotationOffset = 0.0215;  ///< servo's far end from the hinge axis
inline constexpr double kServoPositionOffset = 0.0005;  ///< frame and servo sideways (+y) offset
// Passive hinge (HingeModel): slot plate, two 20.5 x 2 x 20 mm leaves, slot plate; hinge axis along z.
inline constexpr double kPassiveLeafLength = 0.0205, kPassiveLeafThickness = 0.002,
                        kPassiveLeafHeight = 0.020;
inline constexpr double kPassiveLeafMass = 0.001;
inline constexpr double kPassiveRotationOffset = 0.0185;  ///< hinge axis from a leaf's near end
// Parametric joint (ParametricBrickModel): slot plate, 6 mm fixed bar, a 5 mm cylinder, the bar of the
// evolved length (+ the cylinder radius) tilted about the cylinder's axis, slot plate.
inline constexpr double kBarMinLength = 0.02, kBarMaxLength = 0.10;  ///< parameter range, m
inline constexpr double kBarMinTiltDeg = -90.0, kBarMaxTiltDeg = 90.0;
inline constexpr double kBarSlotMass = 0.001;
inline constexpr double kBarMassPerMetre = 0.137;  ///< 1.37 g per cm
inline constexpr double kBarWidth = 0.020, kBarThickness = 0.010;
inline constexpr double kBarRadius = 0.005;       ///< the hinge-like cylinder (20 mm long, along y)
inline constexpr double kBarFixedLength = 0.006;  ///< the untilted piece next to the parent
// Sensors (LightSensorModel, IrSensorModel): a slot-sized base plate and the sensor on it; both read at
// 6 mm from the base centre along the outward axis.
inline constexpr double kLightSensorMass = 0.002;  ///< split equally over base, platform and cylinder
inline constexpr double kLightPlatformThickness = 0.002, kLightPlatformWidth = 0.016;
inline constexpr double kLightSensorRadius = 0.004, kLightSensorHeight = 0.006;
inline constexpr double kIrSensorMass = 0.002;  ///< split equally over base and platform
inline constexpr double kIrSensorX = 0.0055, kIrSensorY = 0.0233, kIrSensorZ = 0.023;  ///< platform
inline constexpr double kSensorDisplacement = 0.006;
// Rotational components (RotateJointModel, PassiveWheelModel, ActiveWheelModel, ActiveWhegModel): a slot
// plate, then (active ones) a 36.8 x 14 x 14 mm servo along the limb; the turning piece's axis is the
// limb's axis (+x of the part frame). Cylinders lie along that axis.
inline constexpr double kRotationalSlotMass = 0.002;  ///< the parent-side slot plate of each
inline constexpr double kRotServoLength = 0.0368, kRotServoWidth = 0.014, kRotServoHeight = 0.014,
                        kRotServoMass = 0.011;
inline constexpr double kRotatorConnectionThickness = 0.009, kRotatorConnectionWidth = 0.034,
                        kRotatorConnectionMass = 0.002;                  ///< the rotator's turning plate
inline constexpr double kWheelMinRadius = 0.03, kWheelMaxRadius = 0.08;  ///< wheel and wheg radius range, m
inline constexpr double kWheelThickness = 0.003;
inline constexpr double kWheelAttachmentThickness = 0.006;  ///< active wheel/wheg: from servo end inwards
inline constexpr double kPassiveWheelMass = 0.004, kActiveWheelMass = 0.005;
inline constexpr double kAxleRadius = 0.005, kAxleLength = 0.00925, kAxleMass = 0.002;
inline constexpr double kWheelAxleOffset = 0.004625;  ///< passive wheel's centre from the plate's face
inline constexpr double kWhegMass = 0.003;            ///< hub and three spokes, a quarter each
inline constexpr double kWhegThickness = 0.004, kWhegWidth = 0.004;
inline constexpr double kWhegBaseRadius = 0.009;  ///< hub radius for a 30 mm wheg; it scales with the radius
/// Torque of a rotational motor (RotationMotor::DEFAULT_MAX_FORCE_ROTATIONAL: 4 kg·cm), N·m, and its speed
/// range: a brain output of 0..1 asks for -2π..2π rad/s (60 rpm either way).
inline constexpr double kRotationMaxTorque = 4 * 9.81 / 100;
inline constexpr double kRotationMaxSpeed = 6.283185307179586;
}  // namespace dims

}  // namespace recolab::body
