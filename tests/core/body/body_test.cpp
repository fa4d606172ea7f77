// SPDX-License-Identifier: GPL-3.0-or-later
// The body tree: catalogue, counts, canonical order, I/O layout, constraint reasons and JSON (round trip
// and malformed input with the expected messages).

#include "recolab/body/body.hpp"

#include <gtest/gtest.h>

#include "recolab/body/mutation.hpp"
#include "support/fixtures.hpp"

namespace recolab::body {
namespace {

Body parse(const char* text, const char* source = "robot.json") {
  const Json j = parseJson(text, source);
  return bodyFromJson(JsonCursor(j, source, "/body"));
}

// The FieldError message for `text`, or "" if it parses.
std::string parseError(const char* text) {
  try {
    parse(text);
  } catch (const FieldError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kSample = R"({"id":"Core","type":"core","children":[
  {"id":"H1","type":"active_hinge","slot":2,"orientation":1,"children":[
    {"id":"IR","type":"ir_sensor","slot":0}]},
  {"id":"B","type":"fixed_brick","slot":0,"children":[
    {"id":"L","type":"light_sensor","slot":1},
    {"id":"J","type":"parametric_joint","slot":0,"params":[0.25,0.75]}]}]})";

TEST(Body, CatalogueMatchesTheSpecTable) {
  EXPECT_EQ(partSpec(PartType::Core).childSlots, 4);
  EXPECT_EQ(partSpec(PartType::FixedBrick).childSlots, 3);
  EXPECT_EQ(partSpec(PartType::ActiveHinge).outputs, 1);
  EXPECT_EQ(partSpec(PartType::IrSensor).inputs, 1);
  EXPECT_EQ(partSpec(PartType::LightSensor).childSlots, 0);
  EXPECT_NEAR(partSpec(PartType::Core).mass, 0.0445, test::kTight);
  EXPECT_NEAR(partSpec(PartType::FixedBrick).mass, 0.0102, test::kTight);
  ASSERT_EQ(partCatalogue().size(), static_cast<std::size_t>(kPartTypeCount));
  for (int i = 0; i < kPartTypeCount; ++i) {
    const PartSpec& s = partCatalogue()[static_cast<std::size_t>(i)];
    EXPECT_EQ(static_cast<int>(s.type), i);
    EXPECT_EQ(partTypeFromName(s.name), s.type);
    EXPECT_EQ(partTypeFromRobogen(s.robogenType), s.type);
  }
  EXPECT_FALSE(partTypeFromName("wheel").has_value());
}

TEST(Body, StatsPreorderAndIoLayout) {
  Body b = parse(kSample);
  BodyStats s = stats(b);
  EXPECT_EQ(s.parts, 6);
  EXPECT_EQ(s.motors, 1);
  EXPECT_EQ(s.sensors, 2);
  EXPECT_EQ(s.cores, 1);
  // Pre-order with children in slot order: B (slot 0) before H1 (slot 2); J (slot 0) before L (slot 1).
  std::vector<std::string> order;
  for (const BodyNode* n : preorder(b)) order.push_back(n->id);
  EXPECT_EQ(order, (std::vector<std::string>{"Core", "B", "J", "L", "H1", "IR"}));
  IoLayout io = ioLayout(b);
  ASSERT_EQ(io.inputs.size(), 8u);
  for (int i = 0; i < kImuInputs; ++i) {
    EXPECT_EQ(io.inputs[static_cast<std::size_t>(i)].partId, "Core");
    EXPECT_EQ(io.inputs[static_cast<std::size_t>(i)].ioId, i);
  }
  EXPECT_EQ(io.inputs[6].partId, "L");
  EXPECT_EQ(io.inputs[7].partId, "IR");
  EXPECT_EQ(io.inputs[7].partType, PartType::IrSensor);
  ASSERT_EQ(io.outputs.size(), 1u);
  EXPECT_EQ(io.outputs[0].partId, "H1");
}

TEST(Body, JsonRoundTrip) {
  Body b = parse(kSample);
  EXPECT_EQ(bodyFromJson(JsonCursor(toJson(b), "x")), b);
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    Rng rng(seed);
    Body r = randomBody(rng, 2, 15, {});
    const Json j = toJson(r);
    EXPECT_EQ(bodyFromJson(JsonCursor(parseJson(j.dump()), "x")), r) << seed;
  }
}

TEST(Body, MalformedJsonNamesTheField) {
  EXPECT_EQ(parseError(R"({"id":"Core","type":"core","children":[{"id":"X","type":"wheel"}]})"),
            "robot.json: /body/children/0/type: unknown part type 'wheel'");
  EXPECT_EQ(parseError(R"({"id":"Core","type":"core","children":[{"id":"C2","type":"core"}]})"),
            "robot.json: /body/children/0/type: second core: a body has exactly one core");
  EXPECT_EQ(
      parseError(R"({"id":"Core","type":"core","children":[{"id":"A","type":"active_hinge","slot":4}]})"),
      "robot.json: /body/children/0/slot: slot 4 out of range: core 'Core' has 4 child slots");
  EXPECT_EQ(parseError(R"({"id":"Core","type":"core","children":[{"id":"A","type":"fixed_brick","slot":0},
                          {"id":"A","type":"fixed_brick","slot":1}]})"),
            "robot.json: /body/children/1/id: duplicate part id 'A'");
  EXPECT_EQ(parseError(R"({"id":"Core","type":"core","children":[{"id":"A","type":"fixed_brick","slot":0},
                          {"id":"B","type":"fixed_brick","slot":0}]})"),
            "robot.json: /body/children/1: slot 0 of 'Core' is already taken");
  EXPECT_EQ(parseError(R"({"id":"Core","type":"core","orientation":"up"})"),
            "robot.json: /body/orientation: expected an integer, got string");
  EXPECT_EQ(
      parseError(
          R"({"id":"Core","type":"core","children":[{"id":"A","type":"fixed_brick","orientation":4}]})"),
      "robot.json: /body/children/0/orientation: must be in [0, 3], got 4");
  EXPECT_EQ(
      parseError(
          R"({"id":"Core","type":"core","children":[{"id":"J","type":"parametric_joint","params":[0.5]}]})"),
      "robot.json: /body/children/0/params: parametric_joint takes 2 parameters, got 1");
  EXPECT_EQ(
      parseError(
          R"({"id":"Core","type":"core","children":[{"id":"J","type":"parametric_joint","params":[0.5,2]}]})"),
      "robot.json: /body/children/0/params/1: parameter must be in [0, 1], got 2");
  EXPECT_EQ(parseError(R"({"id":"B","type":"fixed_brick"})"),
            "robot.json: /body/type: the root part must be a core, got 'fixed_brick'");
  EXPECT_EQ(parseError(R"({"type":"core"})"), "robot.json: /body: missing field 'id'");
  EXPECT_EQ(
      parseError(R"({"id":"Core","type":"core","children":[{"id":"L","type":"light_sensor","children":[
                          {"id":"X","type":"fixed_brick"}]}]})"),
      "robot.json: /body/children/0/children/0: slot 0 out of range: light_sensor 'L' has 0 child slots");
}

TEST(Body, TruncatedJsonGivesLineAndColumn) {
  try {
    parseJson("{\"id\": \"Core\",\n  \"type\": \"core\",\n  \"children\": [", "robot.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("robot.json:3:", 0), 0u) << e.what();
  }
}

TEST(Body, CheckBodyReasons) {
  BodyConstraints lim;
  Body b = parse(kSample);
  EXPECT_FALSE(checkBody(b, lim).has_value()) << *checkBody(b, lim);
  lim.maxSensors = 1;
  EXPECT_EQ(checkBody(b, lim), "too many sensors: 2 > 1");
  lim = {};
  lim.maxMotors = 0;
  EXPECT_EQ(checkBody(b, lim), "too many motors: 1 > 0");
  lim = {};
  lim.maxParts = 5;
  EXPECT_EQ(checkBody(b, lim), "too many parts: 6 > 5");
  // Programmatic trees that the parser would reject are caught too.
  Body dup = b;
  dup.root.children[1].children[0].id = "H1";
  EXPECT_EQ(checkBody(dup, {}), "duplicate part id 'H1'");
  Body slot = b;
  slot.root.children[0].parentSlot = 0;
  EXPECT_EQ(checkBody(slot, {}), "part 'Core': two children in slot 0");
  Body far = b;
  far.root.children[0].parentSlot = 7;
  EXPECT_EQ(checkBody(far, {}), "part 'H1': slot 7 out of range for core 'Core' (4 child slots)");
  Body twoCores = b;
  twoCores.root.children[1].type = PartType::Core;
  EXPECT_EQ(checkBody(twoCores, {}), "second core 'B': a body has exactly one core");
  Body param = b;
  param.root.children[1].children[1].params[0] = 1.5;
  EXPECT_NE(checkBody(param, {}).value_or("").find("not in [0, 1]"), std::string::npos);
  Body orient = b;
  orient.root.children[0].orientation = 5;
  EXPECT_EQ(checkBody(orient, {}), "part 'H1': orientation must be 0..3, got 5");
}

TEST(Body, FreshPartIdIsUnused) {
  Body b = parse(kSample);
  EXPECT_EQ(freshPartId(b), "P1");
  b.root.children[0].id = "P41";
  EXPECT_EQ(freshPartId(b), "P42");
}

}  // namespace
}  // namespace recolab::body
