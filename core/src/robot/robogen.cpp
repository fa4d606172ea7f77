// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's robot JSON (the protobuf message as JSON): import and export. See robot.hpp for the slot
// mapping; the facts (face numbering, hinge slots, parameter ranges) come from RoboGen's PartList and
// component models.

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <variant>

#include "recolab/body/geometry.hpp"
#include "recolab/body/robogen_build.hpp"
#include "recolab/common/range.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::robot {

namespace {

using body::BodyNode;
using body::PartType;

// RoboGen's faces of a core or brick under ENFORCE_PLANAR (CoreComponentModel.h): LEFT 0 (-x), RIGHT 1
// (+x), FRONT 2 (-y), BACK 3 (+y). ReCoLab's core slots 0..3 point +x, +y, -x, -y; a fixed brick hangs
// from its LEFT face and ReCoLab's brick slots 0..2 are its RIGHT, BACK and FRONT faces (geometry.cpp).
constexpr std::array<int, 4> kCoreToRobogen{1, 3, 0, 2};  // ReCoLab core slot -> RoboGen face
constexpr std::array<int, 3> kBrickToRobogen{1, 3, 2};    // ReCoLab brick slot -> RoboGen face
// Hinges and the parametric joint: slot 0 toward the parent, slot 1 toward the child.
constexpr int kTwoSidedChildSlot = 1;
// The parametric joint's RoboGen parameters: length (m), tilt (degrees), rotation (degrees; 0 in planar
// builds, whose range RoboGen's PartList.cpp fixes to [0, 0]).
constexpr int kRobogenBarParams = 3;

int toRobogenSlot(PartType parentType, int slot) {
  switch (parentType) {
    case PartType::Core:
    case PartType::CoreNoImu:
      return kCoreToRobogen[static_cast<std::size_t>(slot)];
    case PartType::FixedBrick:
      return kBrickToRobogen[static_cast<std::size_t>(slot)];
    default:
      return kTwoSidedChildSlot;
  }
}

// ReCoLab slot for a RoboGen source slot, or a reason it cannot be mapped.
std::variant<int, std::string> fromRobogenSlot(PartType parentType, long long s) {
  if (body::isCore(parentType)) {
    for (int i = 0; i < 4; ++i)
      if (kCoreToRobogen[static_cast<std::size_t>(i)] == s) return i;
    return "core slot " + std::to_string(s) + " out of range (RoboGen's planar core has faces 0-3)";
  }
  if (parentType == PartType::FixedBrick) {
    for (int i = 0; i < 3; ++i)
      if (kBrickToRobogen[static_cast<std::size_t>(i)] == s) return i;
    return "fixed brick slot " + std::to_string(s) +
           " out of range (children use faces 1-3; face 0 faces the parent)";
  }
  if (parentType == PartType::PassiveWheel)
    return std::string(
        "PassiveWheel takes no children: RoboGen's model has no slot of its own for one (its "
        "PassiveWheelModel puts every slot on the parent-side plate, inside the parent)");
  if (body::partSpec(parentType).childSlots == 0)
    return std::string(body::partSpec(parentType).robogenType) + " is a leaf and takes no children";
  if (s == kTwoSidedChildSlot) return 0;
  return std::string(body::partSpec(parentType).robogenType) + " slot " + std::to_string(s) +
         " out of range (its child slot is 1)";
}

const char* robogenNeuronType(brain::NeuronType t) {
  switch (t) {
    case brain::NeuronType::Linear:
      return "simple";
    case brain::NeuronType::Sigmoid:
      return "sigmoid";
    case brain::NeuronType::Oscillator:
      return "oscillator";
  }
  return "sigmoid";
}

void exportNode(const BodyNode& n, Json& parts, Json& connections) {
  Json p = {{"id", n.id},
            {"type", std::string(body::partSpec(n.type).robogenType)},
            {"root", body::isCore(n.type)},
            {"orientation", n.orientation}};
  if (body::isWheel(n.type))
    p["evolvableParam"] = Json::array({{{"paramValue", body::wheelRadius(n.params)}}});
  if (n.type == PartType::ParametricJoint) {
    const body::BarParams bar = body::barParams(n.params);
    p["evolvableParam"] = Json::array({{{"paramValue", bar.length}},
                                       {{"paramValue", bar.tiltRad * 180.0 / std::numbers::pi}},
                                       {{"paramValue", 0.0}}});
  }
  parts.push_back(std::move(p));
  for (const auto& c : n.children) {
    connections.push_back(
        {{"src", n.id}, {"dest", c.id}, {"srcSlot", toRobogenSlot(n.type, c.parentSlot)}, {"destSlot", 0}});
    exportNode(c, parts, connections);
  }
}

struct ImportedPart {
  BodyNode node;
  JsonCursor cursor;
  std::vector<std::size_t> children;  // indices into the part list, in connection order
  bool hasParent = false;
};

BodyNode buildTree(std::vector<ImportedPart>& parts, std::size_t i) {
  BodyNode n = parts[i].node;
  for (std::size_t c : parts[i].children) n.children.push_back(buildTree(parts, c));
  return n;
}

}  // namespace

Json toRobogenJson(const Robot& robot) {
  if (robot.body.model != body::BodyModel::Robogen)
    throw Error(
        "robot '" + robot.name + "' is built with the " + std::string(body::bodyModelName(robot.body.model)) +
        " body model (physics revision 3 or earlier), which RoboGen does not build; only robogen-model "
        "bodies can be exported to RoboGen");
  Json preorderParts = Json::array(), bodyConnections = Json::array();
  exportNode(robot.body.root, preorderParts, bodyConnections);
  // The parts in the order RoboGen builds this body in (the file it came from, else the pre-order), so that
  // RoboGen rounds the exported robot as ReCoLab simulates it (body::robogenPartOrder).
  std::map<std::string, Json> byId;
  for (auto& p : preorderParts) {
    const std::string id = p.at("id").get<std::string>();
    byId.emplace(id, std::move(p));
  }
  Json parts = Json::array();
  for (const std::string& id : body::robogenPartOrder(robot.body)) parts.push_back(std::move(byId.at(id)));
  Json neurons = Json::array();
  for (const auto& n : robot.brain.neurons) {
    if (n.layer != brain::Layer::Input && n.type == brain::NeuronType::Linear)
      throw Error("neuron '" + n.id + "' is linear; RoboGen's brains have only sigmoid and oscillator " +
                  "hidden and output neurons (src/Robot.cpp), so this brain cannot be exported to RoboGen");
    Json j = {{"id", n.id},
              {"layer", n.layer == brain::Layer::Input    ? "input"
                        : n.layer == brain::Layer::Hidden ? "hidden"
                                                          : "output"},
              {"type", robogenNeuronType(n.type)}};
    // RoboGen ties every neuron, hidden ones too, to a body part (src/Robot.cpp); ReCoLab's free hidden
    // neurons sit on the core.
    j["bodyPartId"] = n.bodyPartId.empty() ? robot.body.root.id : n.bodyPartId;
    j["ioId"] = n.ioId;
    j["bias"] = n.bias;
    j["gain"] = n.gain;
    j["period"] = n.period;
    j["phaseOffset"] = n.phaseOffset;
    neurons.push_back(std::move(j));
  }
  Json brainConnections = Json::array();
  for (const auto& k : robot.brain.connections)
    brainConnections.push_back({{"src", k.src}, {"dest", k.dest}, {"weight", k.weight}});
  // RoboGen's robot id is an int32 (robogen.proto); ids beyond it are written as 0.
  const std::uint64_t id = robot.provenance.id <= 2147483647u ? robot.provenance.id : 0;
  // Nothing but RoboGen's own fields: its JSON reader refuses unknown ones (src/utils/json2pb/json2pb.cpp).
  return Json{{"id", id},
              {"body", {{"part", std::move(parts)}, {"connection", std::move(bodyConnections)}}},
              {"brain", {{"neuron", std::move(neurons)}, {"connection", std::move(brainConnections)}}}};
}

Robot robotFromRobogenJson(const JsonCursor& cursor) {
  cursor.requireObject();
  (void)cursor.has("id");  // RoboGen's robot id: a known field, not used
  Robot robot;
  const JsonCursor bodyC = cursor["body"];
  const JsonCursor partsC = bodyC["part"];
  partsC.requireArray();
  if (partsC.size() == 0) partsC.fail("a robot needs at least the core part");
  std::vector<ImportedPart> parts;
  std::map<std::string, std::size_t> index;
  std::optional<std::size_t> root;
  for (std::size_t i = 0; i < partsC.size(); ++i) {
    const JsonCursor pc = partsC.at(i);
    pc.requireObject();
    ImportedPart ip{BodyNode{}, pc, {}, false};
    BodyNode& n = ip.node;
    n.id = pc["id"].getString();
    if (n.id.empty()) pc["id"].fail("part id must not be empty");
    if (index.count(n.id)) pc["id"].fail("duplicate part id '" + n.id + "'");
    const std::string typeName = pc["type"].getString();
    auto type = body::partTypeFromRobogen(typeName);
    if (!type) pc["type"].fail("unknown or unsupported RoboGen part type '" + typeName + "'");
    n.type = *type;
    // "root" and "orientation" are required fields of RoboGen's BodyPart message (robogen.proto).
    {
      const JsonCursor oc = pc["orientation"];
      const long long o = oc.getInt();
      if (o < 0 || o > 3) oc.fail("orientation " + ValueRange{0, 3}.problem(static_cast<double>(o), true));
      n.orientation = static_cast<int>(o);
    }
    const bool isRoot = pc["root"].getBool();
    if (body::isCore(n.type)) {
      if (root) pc["type"].fail("second core '" + n.id + "': a body has exactly one core");
      if (pc.has("root") && !isRoot) pc["root"].fail("the core must be the root");
      root = i;
    } else if (isRoot) {
      pc["root"].fail("only the CoreComponent can be the root, not " + typeName);
    }
    const int want = body::partSpec(n.type).paramCount;
    if (auto ev = pc.optional("evolvableParam")) {
      ev->requireArray();
      const bool wheel = body::isWheel(n.type);
      const std::size_t expected = n.type == PartType::ParametricJoint ? kRobogenBarParams : wheel ? 1 : 0;
      if (ev->size() != expected)
        ev->fail(typeName + " takes " + std::to_string(expected) + " evolvable parameters, got " +
                 std::to_string(ev->size()) +
                 (n.type == PartType::ParametricJoint ? " (length in m, tilt in degrees, rotation in degrees)"
                  : wheel                             ? " (radius in m)"
                                                      : ""));
      if (wheel) {
        // RoboGen's range (src/PartList.cpp, float32 values there, hence the slack).
        constexpr double kSlack = 1e-6;
        const JsonCursor rc = ev->at(0)["paramValue"];
        const double radius = rc.getDouble();
        const ValueRange radii{body::dims::kWheelMinRadius, body::dims::kWheelMaxRadius};
        if (!(radius >= radii.min - kSlack && radius <= radii.max + kSlack))
          rc.fail(typeName + " radius " + radii.problem(radius, false, "m"));
        n.params = {std::clamp(body::wheelNormalised(radius), 0.0, 1.0)};
      }
      if (n.type == PartType::ParametricJoint) {
        // RoboGen's units and ranges (src/PartList.cpp; values are float32 there, hence the slack).
        constexpr double kSlack = 1e-6;
        const JsonCursor lc = ev->at(0)["paramValue"], tc = ev->at(1)["paramValue"],
                         rc = ev->at(2)["paramValue"];
        const double length = lc.getDouble(), tilt = tc.getDouble(), rotation = rc.getDouble();
        const ValueRange lengths{body::dims::kBarMinLength, body::dims::kBarMaxLength};
        const ValueRange tilts{body::dims::kBarMinTiltDeg, body::dims::kBarMaxTiltDeg};
        if (!(length >= lengths.min - kSlack && length <= lengths.max + kSlack))
          lc.fail("bar length " + lengths.problem(length, false, "m"));
        if (!(tilt >= tilts.min - kSlack && tilt <= tilts.max + kSlack))
          tc.fail("bar tilt " + tilts.problem(tilt, false, "degrees"));
        if (!(std::abs(rotation) <= kSlack))
          rc.fail("bar rotation must be 0 degrees (RoboGen's planar build), got " + std::to_string(rotation));
        const auto norm = body::barNormalised(length, tilt);
        n.params = {std::clamp(norm[0], 0.0, 1.0), std::clamp(norm[1], 0.0, 1.0)};
      }
    } else if (want > 0) {
      pc.fail("missing field 'evolvableParam' (" + typeName +
              (n.type == PartType::ParametricJoint
                   ? " has " + std::to_string(kRobogenBarParams) +
                         " parameters: length in m, tilt and rotation in degrees)"
                   : " has 1 parameter: its radius in m)"));
    }
    index[n.id] = i;
    parts.push_back(std::move(ip));
  }
  if (!root) partsC.fail("no CoreComponent: a body has exactly one core");
  if (auto cs = bodyC.optional("connection")) {
    cs->requireArray();
    for (std::size_t i = 0; i < cs->size(); ++i) {
      const JsonCursor cc = cs->at(i);
      cc.requireObject();
      const std::string src = cc["src"].getString(), dest = cc["dest"].getString();
      auto s = index.find(src);
      if (s == index.end()) cc["src"].fail("no part '" + src + "' (dangling connection)");
      auto d = index.find(dest);
      if (d == index.end()) cc["dest"].fail("no part '" + dest + "' (dangling connection)");
      if (d->second == *root) cc["dest"].fail("the core '" + dest + "' cannot be a child (cycle)");
      if (s->second == d->second) cc.fail("part '" + src + "' connected to itself (cycle)");
      ImportedPart& child = parts[d->second];
      if (child.hasParent)
        cc["dest"].fail("part '" + dest + "' has two parents (cycle or duplicate connection)");
      const long long destSlot = cc["destSlot"].getInt();
      if (destSlot != 0)
        cc["destSlot"].fail("a part hangs from its slot 0, got destSlot " + std::to_string(destSlot));
      const long long srcSlot = cc["srcSlot"].getInt();
      auto mapped = fromRobogenSlot(parts[s->second].node.type, srcSlot);
      if (auto* why = std::get_if<std::string>(&mapped)) cc["srcSlot"].fail(*why);
      const int slot = std::get<int>(mapped);
      for (std::size_t other : parts[s->second].children) {
        if (parts[other].node.parentSlot == slot)
          cc["srcSlot"].fail("slot " + std::to_string(srcSlot) + " of '" + src + "' is already taken by '" +
                             parts[other].node.id + "'");
      }
      child.node.parentSlot = slot;
      child.hasParent = true;
      parts[s->second].children.push_back(d->second);
    }
  }
  // Every part must hang from the core: a part without a parent, or a loop of parts, is not reachable.
  std::vector<bool> reached(parts.size(), false);
  std::vector<std::size_t> stack{*root};
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    reached[i] = true;
    for (std::size_t c : parts[i].children) stack.push_back(c);
  }
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (!reached[i])
      parts[i].cursor.fail("part '" + parts[i].node.id +
                           "' is not connected to the core (missing connection or cycle)");
  }
  robot.body.root = buildTree(parts, *root);
  // RoboGen builds the parts in file order (body.hpp, Body::robogenPartOrder); a file in pre-order needs
  // no order of its own (it is what the body is built and exported in without one).
  for (const ImportedPart& p : parts) robot.body.robogenPartOrder.push_back(p.node.id);
  std::vector<std::string> pre;
  for (const BodyNode* n : body::preorder(robot.body)) pre.push_back(n->id);
  if (pre == robot.body.robogenPartOrder) robot.body.robogenPartOrder.clear();

  // Brain.
  robot.brain.kind = brain::BrainKind::Recurrent;
  std::optional<JsonCursor> extra = cursor.optional("recolab");
  if (extra) {
    extra->requireObject();
    robot.name = extra->getString("name", robot.name);
    const std::string kind = extra->getString("brainKind", "recurrent");
    auto k = brain::brainKindFromName(kind);
    if (!k) (*extra)["brainKind"].fail("unknown brain kind '" + kind + "'");
    robot.brain.kind = *k;
    if (auto p = extra->optional("provenance")) robot.provenance = provenanceFromJson(*p);
  } else {
    robot.provenance.origin = "robogen";
  }
  if (auto idc = cursor.optional("id")) {
    const long long id = idc->getInt();
    if (id < 0) idc->fail("robot id must not be negative");
    robot.provenance.id = static_cast<std::uint64_t>(id);
  }
  const body::IoLayout io = body::ioLayout(robot.body);
  std::vector<brain::Neuron> inputs, hidden, outputs;
  std::set<std::string> ids;
  if (auto brainC = cursor.optional("brain")) {
    brainC->requireObject();
    if (auto ns = brainC->optional("neuron")) {
      ns->requireArray();
      for (std::size_t i = 0; i < ns->size(); ++i) {
        const JsonCursor nc = ns->at(i);
        nc.requireObject();
        brain::Neuron n;
        n.id = nc["id"].getString();
        if (!ids.insert(n.id).second) nc["id"].fail("duplicate neuron id '" + n.id + "'");
        const std::string layer = nc["layer"].getString();
        if (layer == "input")
          n.layer = brain::Layer::Input;
        else if (layer == "hidden")
          n.layer = brain::Layer::Hidden;
        else if (layer == "output")
          n.layer = brain::Layer::Output;
        else
          nc["layer"].fail("unknown layer '" + layer + "'");
        const std::string type = nc.getString("type", n.layer == brain::Layer::Input ? "simple" : "sigmoid");
        if (type == "simple")
          n.type = brain::NeuronType::Linear;
        else if (type == "sigmoid")
          n.type = brain::NeuronType::Sigmoid;
        else if (type == "oscillator")
          n.type = brain::NeuronType::Oscillator;
        else if (type == "ctrnn_sigmoid")
          nc["type"].fail("CTRNN neurons are not supported (only simple, sigmoid, oscillator)");
        else
          nc["type"].fail("unknown neuron type '" + type + "'");
        n.bodyPartId = nc.getString("bodyPartId", "");
        n.ioId = static_cast<int>(nc.getIntIn("ioId", 0, 0, 1000));
        n.bias = nc.getDouble("bias", 0.0);
        n.gain = nc.getDouble("gain", 1.0);
        n.period = nc.getDouble("period", n.period);
        n.phaseOffset = nc.getDouble("phaseOffset", 0.0);
        if (n.layer != brain::Layer::Hidden && !index.count(n.bodyPartId))
          nc["bodyPartId"].fail("neuron '" + n.id + "' refers to no part '" + n.bodyPartId + "'");
        (n.layer == brain::Layer::Input    ? inputs
         : n.layer == brain::Layer::Hidden ? hidden
                                           : outputs)
            .push_back(n);
      }
    }
    // Canonical order: inputs and outputs in the body's I/O order.
    auto order = [](std::vector<brain::Neuron>& v, const std::vector<body::IoChannel>& chans) {
      auto rank = [&](const brain::Neuron& n) {
        for (std::size_t i = 0; i < chans.size(); ++i)
          if (chans[i].partId == n.bodyPartId && chans[i].ioId == n.ioId) return i;
        return chans.size();
      };
      std::stable_sort(v.begin(), v.end(), [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
    };
    order(inputs, io.inputs);
    order(outputs, io.outputs);
    for (auto* v : {&inputs, &hidden, &outputs})
      robot.brain.neurons.insert(robot.brain.neurons.end(), v->begin(), v->end());
    if (auto cs = brainC->optional("connection")) {
      cs->requireArray();
      for (std::size_t i = 0; i < cs->size(); ++i) {
        const JsonCursor cc = cs->at(i);
        cc.requireObject();
        brain::Connection k{cc["src"].getString(), cc["dest"].getString(), cc.getDouble("weight", 0.0)};
        if (!ids.count(k.src)) cc["src"].fail("no neuron '" + k.src + "' (dangling connection)");
        if (!ids.count(k.dest)) cc["dest"].fail("no neuron '" + k.dest + "' (dangling connection)");
        robot.brain.connections.push_back(std::move(k));
      }
    }
  }
  if (!cursor.optional("brain")) {
    // A body-only file gets a brain with all-zero weights (valid, and recognisably untrained).
    Rng rng(1);
    robot.brain = brain::randomBrain(robot.brain.kind, robot.body, rng, {});
    for (auto& k : robot.brain.connections) k.weight = 0.0;
  } else if (auto r = brain::checkBrain(robot.brain)) {
    cursor["brain"].fail(*r);
  }
  return robot;
}

}  // namespace recolab::robot
