// SPDX-License-Identifier: GPL-3.0-or-later
// The body tree: counts, structural and physical constraints, canonical order, I/O layout and JSON.

#include "recolab/body/body.hpp"

#include <algorithm>
#include <numeric>
#include <set>

#include "recolab/body/geometry.hpp"
#include "recolab/common/range.hpp"

namespace recolab::body {

namespace {

void countNode(const BodyNode& n, BodyStats& s) {
  ++s.parts;
  if (isMotor(n.type)) ++s.motors;
  if (isSensor(n.type)) ++s.sensors;
  if (isCore(n.type)) ++s.cores;
  for (const auto& c : n.children) countNode(c, s);
}

// Children of `n` in slot order (stable for equal slots, which checkBody rejects anyway).
std::vector<const BodyNode*> childrenBySlot(const BodyNode& n) {
  std::vector<const BodyNode*> out;
  out.reserve(n.children.size());
  for (const auto& c : n.children) out.push_back(&c);
  std::stable_sort(out.begin(), out.end(),
                   [](const BodyNode* a, const BodyNode* b) { return a->parentSlot < b->parentSlot; });
  return out;
}

void preorderInto(const BodyNode& n, std::vector<const BodyNode*>& out) {
  out.push_back(&n);
  for (const BodyNode* c : childrenBySlot(n)) preorderInto(*c, out);
}

// Structural problems of the subtree at `n` (ids, types, params, slots), or nullopt.
std::optional<std::string> checkNode(const BodyNode& n, bool isRoot, std::set<std::string>& ids) {
  if (n.id.empty()) return "a part has an empty id";
  if (!ids.insert(n.id).second) return "duplicate part id '" + n.id + "'";
  const int type = static_cast<int>(n.type);
  if (type < 0 || type >= kPartTypeCount) return "part '" + n.id + "' has an invalid type";
  if (isRoot && !isCore(n.type)) return "the root part '" + n.id + "' is not a core";
  if (!isRoot && isCore(n.type)) return "second core '" + n.id + "': a body has exactly one core";
  if (n.orientation < 0 || n.orientation > 3)
    return "part '" + n.id + "': orientation must be 0..3, got " + std::to_string(n.orientation);
  const PartSpec& spec = partSpec(n.type);
  if (static_cast<int>(n.params.size()) != spec.paramCount)
    return "part '" + n.id + "': " + std::string(spec.name) + " needs " + std::to_string(spec.paramCount) +
           " parameters, got " + std::to_string(n.params.size());
  for (double p : n.params) {
    if (!(p >= 0.0 && p <= 1.0))
      return "part '" + n.id + "': parameter " + std::to_string(p) + " not in [0, 1]";
  }
  std::vector<bool> used(static_cast<std::size_t>(spec.childSlots), false);
  for (const auto& c : n.children) {
    if (c.parentSlot < 0 || c.parentSlot >= spec.childSlots)
      return "part '" + c.id + "': slot " + std::to_string(c.parentSlot) + " out of range for " +
             std::string(spec.name) + " '" + n.id + "' (" + std::to_string(spec.childSlots) + " child slots)";
    if (used[static_cast<std::size_t>(c.parentSlot)])
      return "part '" + n.id + "': two children in slot " + std::to_string(c.parentSlot);
    used[static_cast<std::size_t>(c.parentSlot)] = true;
    if (auto r = checkNode(c, false, ids)) return r;
  }
  return std::nullopt;
}

Json nodeToJson(const BodyNode& n, bool isRoot) {
  Json j = Json::object();
  j["id"] = n.id;
  j["type"] = std::string(partSpec(n.type).name);
  if (!isRoot) j["slot"] = n.parentSlot;
  j["orientation"] = n.orientation;
  if (!n.params.empty()) j["params"] = n.params;
  if (!n.children.empty()) {
    Json arr = Json::array();
    for (const auto& c : n.children) arr.push_back(nodeToJson(c, false));
    j["children"] = std::move(arr);
  }
  return j;
}

// Decodes a node; structural errors (unknown type, bad slot, duplicate id, second core) name the field.
BodyNode nodeFromJson(const JsonCursor& c, bool isRoot, std::set<std::string>& ids) {
  c.requireObject();
  BodyNode n;
  const JsonCursor idc = c["id"];
  n.id = idc.getString();
  if (n.id.empty()) idc.fail("part id must not be empty");
  if (!ids.insert(n.id).second) idc.fail("duplicate part id '" + n.id + "'");
  const JsonCursor tc = c["type"];
  const std::string typeName = tc.getString();
  auto type = partTypeFromName(typeName);
  if (!type) tc.fail("unknown part type '" + typeName + "'");
  n.type = *type;
  if (isRoot && !isCore(n.type)) tc.fail("the root part must be a core, got '" + typeName + "'");
  if (!isRoot && isCore(n.type)) tc.fail("second core: a body has exactly one core");
  n.orientation = static_cast<int>(c.getIntIn("orientation", 0, 0, 3));
  n.parentSlot = isRoot ? 0 : c.getIntField("slot", 0);
  const PartSpec& spec = partSpec(n.type);
  if (auto pc = c.optional("params")) {
    pc->requireArray();
    if (static_cast<int>(pc->size()) != spec.paramCount)
      pc->fail(std::string(spec.name) + " takes " + std::to_string(spec.paramCount) + " parameters, got " +
               std::to_string(pc->size()));
    for (std::size_t i = 0; i < pc->size(); ++i) {
      const JsonCursor pi = pc->at(i);
      const double v = pi.getDouble();
      if (const std::string why = ValueRange{0.0, 1.0}.problem(v); !why.empty()) pi.fail("parameter " + why);
      n.params.push_back(v);
    }
  } else {
    n.params.assign(static_cast<std::size_t>(spec.paramCount),
                    0.5);  // mid-range default for hand-written files
  }
  if (auto cc = c.optional("children")) {
    cc->requireArray();
    std::vector<bool> used(static_cast<std::size_t>(spec.childSlots), false);
    for (std::size_t i = 0; i < cc->size(); ++i) {
      const JsonCursor ci = cc->at(i);
      BodyNode child = nodeFromJson(ci, false, ids);
      if (child.parentSlot < 0 || child.parentSlot >= spec.childSlots) {
        const JsonCursor sc = ci.has("slot") ? ci["slot"] : ci;
        sc.fail("slot " + std::to_string(child.parentSlot) + " out of range: " + std::string(spec.name) +
                " '" + n.id + "' has " + std::to_string(spec.childSlots) + " child slots");
      }
      if (used[static_cast<std::size_t>(child.parentSlot)])
        ci.fail("slot " + std::to_string(child.parentSlot) + " of '" + n.id + "' is already taken");
      used[static_cast<std::size_t>(child.parentSlot)] = true;
      n.children.push_back(std::move(child));
    }
  }
  return n;
}

}  // namespace

BodyStats stats(const Body& body) {
  BodyStats s;
  countNode(body.root, s);
  return s;
}

std::optional<std::string> checkBody(const Body& body, const BodyConstraints& constraints) {
  std::set<std::string> ids;
  if (auto r = checkNode(body.root, true, ids)) return r;
  if (body.model == BodyModel::Recolab3) {
    for (const BodyNode* n : preorder(body)) {
      if (static_cast<int>(n->type) > static_cast<int>(PartType::IrSensor))
        return "part '" + n->id + "' is a " + std::string(partSpec(n->type).name) +
               ", which the recolab-r3 body model (physics revisions 1-3) does not have";
    }
  }
  const BodyStats s = stats(body);
  if (s.sensors > constraints.maxSensors)
    return "too many sensors: " + std::to_string(s.sensors) + " > " + std::to_string(constraints.maxSensors);
  if (s.motors > constraints.maxMotors)
    return "too many motors: " + std::to_string(s.motors) + " > " + std::to_string(constraints.maxMotors);
  if (constraints.maxParts > 0 && s.parts > constraints.maxParts)
    return "too many parts: " + std::to_string(s.parts) + " > " + std::to_string(constraints.maxParts);
  if (constraints.checkOverlap) {
    if (auto r = findOverlap(assemble(body))) return r;
  }
  return std::nullopt;
}

std::vector<const BodyNode*> preorder(const Body& body) {
  std::vector<const BodyNode*> out;
  preorderInto(body.root, out);
  return out;
}

IoLayout ioLayout(const Body& body) {
  IoLayout io;
  // The core's IMU first (a CoreComponentNoIMU has none), then every sensor in pre-order.
  for (const BodyNode* n : preorder(body)) {
    const PartSpec& spec = partSpec(n->type);
    for (int i = 0; i < spec.inputs; ++i) io.inputs.push_back({n->id, i, n->type});
    for (int i = 0; i < spec.outputs; ++i) io.outputs.push_back({n->id, i, n->type});
  }
  return io;
}

bool listsEveryPart(const Body& body, const std::vector<std::string>& order) {
  std::vector<std::string> ids;
  for (const BodyNode* n : preorder(body)) ids.push_back(n->id);
  return order.size() == ids.size() && std::is_permutation(ids.begin(), ids.end(), order.begin());
}

Json toJson(const Body& body) {
  Json j = nodeToJson(body.root, true);
  if (body.model != BodyModel::Robogen) j["model"] = std::string(bodyModelName(body.model));
  // Written only while it still lists the body's parts (an edited body no longer has RoboGen's order).
  if (!body.robogenPartOrder.empty() && listsEveryPart(body, body.robogenPartOrder))
    j["robogenPartOrder"] = body.robogenPartOrder;
  return j;
}

Body bodyFromJson(const JsonCursor& cursor) {
  std::set<std::string> ids;
  Body b;
  b.root = nodeFromJson(cursor, true, ids);
  if (auto mc = cursor.optional("model")) {
    const std::string name = mc->getString();
    auto m = bodyModelFromName(name);
    if (!m) mc->fail("unknown body model '" + name + "' (expected " + wordList(kBodyModelWords) + ")");
    b.model = *m;
  }
  if (auto oc = cursor.optional("robogenPartOrder")) {
    oc->requireArray();
    for (std::size_t i = 0; i < oc->size(); ++i) b.robogenPartOrder.push_back(oc->at(i).getString());
    if (!listsEveryPart(b, b.robogenPartOrder))
      oc->fail("must list every part id of the body exactly once (the order of the RoboGen file's parts)");
  }
  return b;
}

std::string freshPartId(const Body& body) {
  long long maxN = 0;
  std::set<std::string> ids;
  for (const BodyNode* n : preorder(body)) {
    ids.insert(n->id);
    const std::string& id = n->id;
    if (id.size() >= 2 && id[0] == 'P' && id.size() < 18 &&
        std::all_of(id.begin() + 1, id.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) {
      maxN = std::max(maxN, std::stoll(id.substr(1)));
    }
  }
  std::string id = "P" + std::to_string(maxN + 1);
  while (ids.count(id)) id = "P" + std::to_string(++maxN + 1);  // only if "P<huge>" ids exist
  return id;
}

}  // namespace recolab::body
