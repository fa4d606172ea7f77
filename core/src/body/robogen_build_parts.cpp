// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's part models in its float build (robogen_build_detail.hpp): each part's constants (floats, as its
// model declares them) and its createModel + initModel: the part's boxes and cylinders near the origin, its
// fixed sub-bodies merged (Model::fixBodies), its hinge joint.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-tree-slp-vectorize")  // float-exact only without it: see robogen_build.cpp
#endif
#include <string>

#include "recolab/body/geometry.hpp"
#include "recolab/common/error.hpp"
#include "robogen_build_detail.hpp"

namespace recolab::body::detail {
namespace {

// RoboGen's constants (float, as declared in the part models); CoreComponentModel's width and slot
// thickness are in robogen_build_detail.hpp.
const float kRobogenCoreMass = static_cast<float>(mm(10.2 + 34.3)),
            kRobogenBrickMass = static_cast<float>(mm(10.2));
const float kCoreHeight = static_cast<float>(mm(35.5));
// ActiveHingeModel
const float kAhMassServo = static_cast<float>(mm(13)), kAhMassSlot = static_cast<float>(mm(2)),
            kAhMassFrame = static_cast<float>(mm(1)), kAhSlotWidth = static_cast<float>(mm(34)),
            kAhSlotThickness = static_cast<float>(mm(1.5)), kAhFrameLength = static_cast<float>(mm(20.5)),
            kAhFrameHeight = static_cast<float>(mm(13.0)), kAhFrameWidth = static_cast<float>(mm(36)),
            kAhFrameRotOffset = static_cast<float>(mm(14)), kAhServoLength = static_cast<float>(mm(27.5)),
            kAhServoHeight = static_cast<float>(mm(16.25)), kAhServoWidth = static_cast<float>(mm(36.5)),
            kAhServoRotOffset = static_cast<float>(mm(21.5)), kAhServoPosOffset = static_cast<float>(mm(0.5));
// HingeModel
const float kHMassSlot = static_cast<float>(mm(2)), kHMassFrame = static_cast<float>(mm(1)),
            kHSlotWidth = static_cast<float>(mm(34)), kHSlotThickness = static_cast<float>(mm(1.5)),
            kHConnLength = static_cast<float>(mm(20.5)), kHConnHeight = static_cast<float>(mm(20)),
            kHConnThickness = static_cast<float>(mm(2)), kHConnRotOffset = static_cast<float>(mm(18.5));
// ParametricBrickModel
const float kPMassSlot = static_cast<float>(mm(1)), kPMassPerM = static_cast<float>(mm(1.37) * 100.),
            kPSlotWidth = static_cast<float>(mm(34)), kPSlotThickness = static_cast<float>(mm(1.5)),
            kPConnWidth = static_cast<float>(mm(20)), kPConnThickness = static_cast<float>(mm(10)),
            kPCylRadius = static_cast<float>(mm(5)), kPFixedBarLength = static_cast<float>(mm(6));
// LightSensorModel, IrSensorModel
const float kLMass = static_cast<float>(mm(2)), kLBaseWidth = static_cast<float>(mm(34)),
            kLBaseThickness = static_cast<float>(mm(1.5)), kLPlatThickness = static_cast<float>(mm(2)),
            kLPlatWidth = static_cast<float>(mm(16)), kLCylHeight = static_cast<float>(mm(6)),
            kLCylRadius = static_cast<float>(mm(4));
const float kIMass = static_cast<float>(mm(2)), kIBaseWidth = static_cast<float>(mm(34)),
            kIBaseThickness = static_cast<float>(mm(1.5)), kIPlatWidth = static_cast<float>(mm(23.3)),
            kIPlatHeight = static_cast<float>(mm(23)), kIPlatThickness = static_cast<float>(mm(5.5));

}  // namespace

// createModel + initModel
Part Builder::makePart(const BodyNode& n) {
  Part p;
  p.id = n.id;
  auto box = [&](float mass, V3f pos, float lx, float ly, float lz) {
    const int id = addBox(mass, pos, lx, ly, lz);
    return id;
  };
  switch (n.type) {
    case PartType::Core:
    case PartType::CoreNoImu:
    case PartType::FixedBrick: {
      p.kind = Kind::CoreComponent;
      p.isCore = n.type != PartType::FixedBrick;
      const int b = box(p.isCore ? kRobogenCoreMass : kRobogenBrickMass, {0, 0, 0}, kCoreWidth, kCoreWidth,
                        kCoreHeight);
      p.nodes = {b};
      p.root = p.tail = b;
      break;
    }
    case PartType::ActiveHinge: {
      p.kind = Kind::Hinge;
      p.slotHalf = kAhSlotThickness / 2;
      const int root = box(kAhMassSlot, {0, 0, 0}, kAhSlotThickness, kAhSlotWidth, kAhSlotWidth);
      const double xFrame = kAhFrameLength / 2 + kAhSlotThickness / 2;
      const int frame = box(kAhMassFrame, {static_cast<float>(xFrame), kAhServoPosOffset, 0}, kAhFrameLength,
                            kAhFrameWidth, kAhFrameHeight);
      const double xServo =
          xFrame + (kAhFrameRotOffset - (kAhFrameLength / 2)) + kAhServoRotOffset - kAhServoLength / 2;
      const int servo = box(kAhMassServo, {static_cast<float>(xServo), kAhServoPosOffset, 0}, kAhServoLength,
                            kAhServoWidth, kAhServoHeight);
      const double xTail = xServo + kAhServoLength / 2 + kAhSlotThickness / 2;
      const int tail =
          box(kAhMassSlot, {static_cast<float>(xTail), 0, 0}, kAhSlotThickness, kAhSlotWidth, kAhSlotWidth);
      fixBodies({root, frame}, false);
      attachWithHinge(n.id, frame, servo, {0, 1, 0}, {kAhSlotThickness / 2 + kAhFrameRotOffset, 0, 0});
      fixBodies({servo, tail}, false);
      p.nodes = {root, tail, frame, servo};
      p.root = root;
      p.tail = tail;
      break;
    }
    case PartType::PassiveHinge: {
      p.kind = Kind::Hinge;
      p.slotHalf = kHSlotThickness / 2;
      const float separation = 0;
      const int root = box(kHMassSlot, {0, 0, 0}, kHSlotThickness, kHSlotWidth, kHSlotWidth);
      const double xPartA = kHSlotThickness / 2 + separation + kHConnLength / 2;
      const int partA =
          box(kHMassFrame, {static_cast<float>(xPartA), 0, 0}, kHConnLength, kHConnThickness, kHConnHeight);
      const double xPartB = xPartA + (kHConnLength / 2 - (kHConnLength - kHConnRotOffset)) * 2;
      const int partB =
          box(kHMassFrame, {static_cast<float>(xPartB), 0, 0}, kHConnLength, kHConnThickness, kHConnHeight);
      const double xTail = xPartB + kHConnLength / 2 + separation + kHSlotThickness / 2;
      const int tail =
          box(kHMassSlot, {static_cast<float>(xTail), 0, 0}, kHSlotThickness, kHSlotWidth, kHSlotWidth);
      fixBodies({root, partA}, false);
      attachWithHinge(
          n.id, partA, partB, {0, 0, 1},
          {static_cast<float>(xPartA + (kHConnLength / 2 - (kHConnLength - kHConnRotOffset))), 0, 0});
      fixBodies({partB, tail}, false);
      p.nodes = {root, tail, partA, partB};
      p.root = root;
      p.tail = tail;
      break;
    }
    case PartType::ParametricJoint: {
      p.kind = Kind::Param;
      p.slotHalf = kPSlotThickness / 2;
      const BarParams bar = barParams(n.params);
      // RoboGen's evolvable parameters are floats (robogen.proto); the tilt in degrees, rotation 0
      const float lengthParam = static_cast<float>(bar.length);
      const float angleA = static_cast<float>(bar.tiltRad * 180.0 / kPi), angleB = 0.0f;
      const float connLength = lengthParam + kPCylRadius;
      const int root = box(kPMassSlot, {0, 0, 0}, kPSlotThickness, kPSlotWidth, kPSlotWidth);
      const V3f fixedBarPos{static_cast<float>(kPSlotThickness / 2. + kPFixedBarLength / 2.), 0, 0};
      const int fixedBar =
          box(kPMassPerM * kPFixedBarLength, fixedBarPos, kPFixedBarLength, kPConnWidth, kPConnThickness);
      fixBodies({root, fixedBar}, false);
      const V3f cylPos{static_cast<float>(fixedBarPos.x + kPFixedBarLength / 2.), 0, 0};
      const int cyl = addCylinder(kPMassPerM * kPCylRadius, cylPos, 2, kPCylRadius, kPConnWidth);
      fixBodies({fixedBar, cyl}, false);
      const int conn = box(kPMassPerM * connLength, {0, 0, 0}, connLength, kPConnWidth, kPConnThickness);
      const Quat rotA = makeRotate(static_cast<double>(inDegreesF(angleA)), 0, 1, 0);
      const V3f connPos = cylPos + rotA * V3f{static_cast<float>(connLength / 2.), 0, 0};
      setAttitude(conn, rotA);
      setPosition(conn, connPos);
      fixBodies({cyl, conn}, false);
      const int tail = box(kPMassSlot, {0, 0, 0}, kPSlotThickness, kPSlotWidth, kPSlotWidth);
      const Quat rotB = makeRotate(static_cast<double>(inDegreesF(angleB)), 1, 0, 0) * rotA;
      const V3f tailPos = connPos + rotB * V3f{connLength / 2 + kPSlotThickness / 2, 0, 0};
      setAttitude(tail, rotB);
      setPosition(tail, tailPos);
      fixBodies({conn, tail}, false);
      p.nodes = {root, tail, conn, fixedBar, cyl};
      p.root = root;
      p.tail = tail;
      break;
    }
    case PartType::LightSensor: {
      p.kind = Kind::Sensor;
      p.slotHalf = kLBaseThickness / 2;
      const int root =
          box(static_cast<float>(kLMass / 3.0), {0, 0, 0}, kLBaseThickness, kLBaseWidth, kLBaseWidth);
      const int plat = box(static_cast<float>(kLMass / 3.0),
                           {static_cast<float>(kLBaseThickness / 2.0 + kLPlatThickness / 2.0), 0, 0},
                           kLPlatThickness, kLPlatWidth, kLPlatWidth);
      fixBodies({root, plat}, false);
      const int cyl =
          addCylinder(static_cast<float>(kLMass / 3.0),
                      {static_cast<float>(kLBaseThickness / 2.0 + kLPlatThickness + kLCylHeight / 2.0), 0, 0},
                      1, kLCylRadius, kLCylHeight);
      fixBodies({plat, cyl}, false);
      p.nodes = {root, plat, cyl};
      p.root = p.tail = root;
      break;
    }
    case PartType::IrSensor: {
      p.kind = Kind::Sensor;
      p.slotHalf = kIBaseThickness / 2;
      const int root =
          box(static_cast<float>(kIMass / 2.0), {0, 0, 0}, kIBaseThickness, kIBaseWidth, kIBaseWidth);
      const int plat = box(static_cast<float>(kIMass / 2.0),
                           {static_cast<float>(kIBaseThickness / 2.0 + kIPlatThickness / 2.0), 0, 0},
                           kIPlatThickness, kIPlatWidth, kIPlatHeight);
      fixBodies({root, plat}, false);
      p.nodes = {root, plat};
      p.root = p.tail = root;
      break;
    }
    default:
      throw Error("robogenBuildPoses: part '" + n.id + "' (" + std::string(partSpec(n.type).robogenType) +
                  ") is not emulated (only RoboGen's planar non-rotational parts are)");
  }
  setOrientationToParentSlot(p, n.orientation);
  return p;
}

}  // namespace recolab::body::detail
