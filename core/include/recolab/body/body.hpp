// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The body genotype: a tree of parts rooted at the core, its constraints, and its I/O layout.

#include <optional>
#include <string>
#include <vector>

#include "recolab/body/parts.hpp"
#include "recolab/common/json.hpp"
#include "recolab/common/words.hpp"

namespace recolab::body {

/// One part in the tree. Children are attached to the child slots of this part; each child records which.
struct BodyNode {
  std::string id;  ///< unique within the robot ("Core", "P7"); neurons refer to it
  PartType type = PartType::Core;
  int orientation = 0;         ///< rotation about the parent slot axis, in quarter turns 0..3
  int parentSlot = 0;          ///< index of the parent's child slot this node sits in (0 for the root)
  std::vector<double> params;  ///< evolvable parameters normalised to [0,1]; size = partSpec(type).paramCount
  std::vector<BodyNode> children;

  bool operator==(const BodyNode&) const = default;
};

/// How a body tree is built into a robot (geometry.hpp). `Robogen` is RoboGen's own build (its part
/// layouts, its face numbering and its planar orientation rules; physics revision 4 on): a body means what
/// the same RoboGen robot file means. `Recolab3` is the build of physics revisions 1-3 (ReCoLab's earlier
/// part layouts, orientations about the outward slot axis), kept so runs stored with those revisions resume
/// exactly as they were computed.
enum class BodyModel : unsigned char { Robogen, Recolab3 };
/// The body models' words in the JSON form (common/words.hpp).
inline constexpr EnumWord<BodyModel> kBodyModelWords[] = {{BodyModel::Robogen, "robogen"},
                                                          {BodyModel::Recolab3, "recolab-r3"}};
/// "robogen" or "recolab-r3", as in the JSON form.
inline std::string_view bodyModelName(BodyModel m) {
  return wordOf(kBodyModelWords, m);
}
inline std::optional<BodyModel> bodyModelFromName(std::string_view name) {
  return fromWord(kBodyModelWords, name);
}

/// The whole body. A default-constructed Body is a lone core, built as RoboGen builds it.
struct Body {
  BodyNode root{"Core", PartType::Core, 0, 0, {}, {}};
  BodyModel model = BodyModel::Robogen;
  /// The part ids in the order of the RoboGen file the body was read from (its "body"/"part" list), empty
  /// for bodies not read from a RoboGen file. RoboGen creates part i of that list at (200 i, 200 i, 200) m
  /// before connecting it, so its float roundings depend on the order (body::robogenBuildPoses, used by
  /// sim.partPlacement "robogen"). Used only while it lists exactly the body's part ids: an edited or
  /// mutated body is built, exported to RoboGen and written in the pre-order (body::robogenPartOrder). In
  /// ReCoLab's JSON as "robogenPartOrder" while valid. Provenance, not design: not compared by ==.
  std::vector<std::string> robogenPartOrder;
  /// Same design: the tree and the model (robogenPartOrder is not compared).
  bool operator==(const Body& o) const { return root == o.root && model == o.model; }
};

/// Limits checked on every body (SPEC §1). Defaults are the Arduino Leonardo's I/O.
struct BodyConstraints {
  int maxSensors = 3;
  int maxMotors = 8;
  int maxParts = 0;          ///< 0 = no limit
  bool checkOverlap = true;  ///< reject bodies whose parts intersect
  bool operator==(const BodyConstraints&) const = default;
};

/// Counts of a body.
struct BodyStats {
  int parts = 0, motors = 0, sensors = 0, cores = 0;
};
BodyStats stats(const Body& body);

/// Why a body is not acceptable, or nullopt if it is (structure, counts and overlap).
std::optional<std::string> checkBody(const Body& body, const BodyConstraints& constraints);

/// Pre-order (depth-first, children in slot order) list of nodes: the canonical part order.
std::vector<const BodyNode*> preorder(const Body& body);

/// Whether `order` lists every part id of `body` exactly once (a valid Body::robogenPartOrder).
bool listsEveryPart(const Body& body, const std::vector<std::string>& order);

/// What one brain input or output is attached to.
struct IoChannel {
  std::string partId;
  int ioId = 0;       ///< index within the part (IMU: 0..5 = ax, ay, az, wx, wy, wz)
  PartType partType;  ///< Core for the IMU channels
};
/// Inputs: 6 IMU channels of the core, then one per sensor in pre-order. Outputs: one per active hinge in
/// pre-order. The simulator's sensor vector and the brain's input neurons both follow this order.
struct IoLayout {
  std::vector<IoChannel> inputs;
  std::vector<IoChannel> outputs;
};
inline constexpr int kImuInputs = 6;
IoLayout ioLayout(const Body& body);

/// JSON (ReCoLab's own format: nested "children"); fromJson throws FieldError naming the bad field.
/// A node is {"id": "P3", "type": "active_hinge", "slot": 0, "orientation": 1, "params": [..],
/// "children": [..]}; "slot" (the parent's child slot, absent on the core), "orientation" (0..3),
/// "params" (normalised, default 0.5 each) and "children" are optional. Type names are the catalogue's
/// `name` (RoboGen type names are accepted too). Unknown types, a second core, slots out of range or taken
/// twice, and duplicate ids are rejected while parsing. The root object may carry "model" (bodyModelName;
/// absent = "robogen"); it is written only for the legacy build.
Json toJson(const Body& body);
Body bodyFromJson(const JsonCursor& cursor);

/// A fresh node id not used in `body` ("P<n>").
std::string freshPartId(const Body& body);

}  // namespace recolab::body
