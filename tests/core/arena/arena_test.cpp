// SPDX-License-Identifier: GPL-3.0-or-later
// Arena files: the SPEC §7 schema, round-trips, field errors, goal parsing, obstacle containment.

#include "recolab/arena/arena.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/fixtures.hpp"

namespace recolab::arena {
namespace {

Arena parse(const char* text) {
  const Json j = parseJson(text, "test.json");
  return arenaFromJson(JsonCursor(j, "test.json"));
}

std::string errorOf(const char* text) {
  try {
    parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Arena, ReadsTheSpecExample) {
  const Arena a = parse(R"({
    "name": "thesis-obstacles", "size": [4.0, 3.0],
    "wall": {"height": 0.15, "thickness": 0.05}, "floor": {"friction": 0.8},
    "start": {"x": 0.5, "y": -0.5, "yaw": 90.0},
    "goals": [{"name": "A", "x": -1.5, "y": 1.4, "radius": 0.2}],
    "obstacles": [{"x": 0.0, "y": -0.7, "size": [1.2, 0.1, 0.2], "yaw": 30.0}],
    "lights": [{"x": 1.0, "y": 1.0, "z": 0.3, "intensity": 2.0}]})");
  EXPECT_EQ(a.name, "thesis-obstacles");
  EXPECT_DOUBLE_EQ(a.sizeX, 4.0);
  EXPECT_DOUBLE_EQ(a.sizeY, 3.0);
  EXPECT_DOUBLE_EQ(a.friction, 0.8);
  EXPECT_DOUBLE_EQ(a.start().x, 0.5);
  EXPECT_NEAR(a.start().yaw, std::numbers::pi / 2, 1e-12);
  ASSERT_EQ(a.goals.size(), 1u);
  EXPECT_DOUBLE_EQ(a.goals[0].radius, 0.2);
  ASSERT_EQ(a.obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(a.obstacles[0].sizeX, 1.2);
  EXPECT_NEAR(a.obstacles[0].yaw, std::numbers::pi / 6, 1e-12);
  ASSERT_EQ(a.lights.size(), 1u);
  EXPECT_DOUBLE_EQ(a.lights[0].intensity, 2.0);
}

TEST(Arena, RoundTripKeepsEverythingIncludingUnknownFields) {
  const Arena a = parse(R"({"name": "x", "size": [3, 3], "designer": "me", "starts": [{"x": 0, "y": 0},
    {"x": 1, "y": 1, "yaw": 45}], "goals": [{"name": "G", "x": 1, "y": -1}],
    "obstacles": [{"x": 0.5, "y": 0.5, "size": [0.2, 0.3, 0.1], "yaw": 10}]})");
  const Arena b = arenaFromJson(JsonCursor(toJson(a), "again"));
  EXPECT_EQ(a, b);
  EXPECT_EQ(b.extra.at("designer"), "me");
  EXPECT_EQ(b.starts.size(), 2u);
}

TEST(Arena, DefaultsAreTheThesisArena) {
  const Arena a = parse("{}");
  EXPECT_DOUBLE_EQ(a.sizeX, 4.0);
  EXPECT_DOUBLE_EQ(a.sizeY, 4.0);
  EXPECT_DOUBLE_EQ(a.start().x, 0.0);
  EXPECT_TRUE(a.goals.empty());
}

TEST(Arena, ErrorsNameTheField) {
  EXPECT_EQ(errorOf(R"({"size": [4, -1]})"), "test.json: /size/1: must be greater than 0, got -1");
  EXPECT_EQ(errorOf(R"({"obstacles": [{"x": 0, "y": 0}]})"), "test.json: /obstacles/0: missing field 'size'");
  EXPECT_EQ(errorOf(R"({"goals": [{"name": "A", "x": "far", "y": 0}]})"),
            "test.json: /goals/0/x: expected a number, got string");
  EXPECT_EQ(errorOf(R"({"goals": [{"name": "A", "x": 5, "y": 0}]})"),
            "test.json: /goals/0: goal 'A' lies outside the arena");
  EXPECT_EQ(errorOf(R"({"goals": [{"name": "A", "x": 1, "y": 0}, {"name": "A", "x": 0, "y": 1}]})"),
            "test.json: /goals/1/name: duplicate goal name 'A'");
  EXPECT_EQ(errorOf(R"({"floor": {"friction": -1}})"),
            "test.json: /floor/friction: must be in [0, 100], got -1");
}

TEST(Arena, SyntaxErrorsGiveLineAndColumn) {
  try {
    parseJson("{\n  \"size\": [4, 4\n}", "broken.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("broken.json:3:1:", 0), 0u) << e.what();
  }
}

TEST(Arena, GoalByNameOrCoordinates) {
  const Arena a = parse(R"({"goals": [{"name": "B", "x": 1.4, "y": -1.4}]})");
  EXPECT_DOUBLE_EQ(parseGoal("B", a).x, 1.4);
  const Goal g = parseGoal("-0.5,0.25", a);
  EXPECT_DOUBLE_EQ(g.x, -0.5);
  EXPECT_DOUBLE_EQ(g.y, 0.25);
  EXPECT_THROW(parseGoal("Z", a), Error);
  EXPECT_THROW(parseGoal("1,x", a), Error);
  EXPECT_THROW(parseGoal("nan,0", a), Error);  // not a place
  EXPECT_THROW(parseGoal("0,inf", a), Error);
}

TEST(Arena, InsideRotatedObstacle) {
  // A 1 m x 0.1 m bar rotated by 90 degrees covers x in [-0.05, 0.05], y in [-0.5, 0.5].
  Obstacle o{0.0, 0.0, 1.0, 0.1, 0.2, std::numbers::pi / 2};
  EXPECT_TRUE(insideObstacle(o, 0.0, 0.45));
  EXPECT_FALSE(insideObstacle(o, 0.45, 0.0));
  EXPECT_FALSE(insideObstacle(o, 0.07, 0.0));
  EXPECT_TRUE(insideObstacle(o, 0.07, 0.0, 0.03));
}

TEST(Arena, ShippedArenasLoad) {
  for (const char* name : {"open", "thesis-obstacles", "maze"}) {
    const Arena a = loadArena(test::sourceDir() / "arenas" / (std::string(name) + ".json"));
    EXPECT_EQ(a.name, name);
  }
  const Arena t = loadArena(test::sourceDir() / "arenas" / "thesis-obstacles.json");
  for (const char* g : {"A", "B", "C"}) {
    const Goal* goal = t.findGoal(g);
    ASSERT_NE(goal, nullptr) << g;
    for (const auto& o : t.obstacles) EXPECT_FALSE(insideObstacle(o, goal->x, goal->y, goal->radius)) << g;
  }
  // Goal C is directly behind an obstacle on the straight line from the start.
  const Goal* c = t.findGoal("C");
  bool blocked = false;
  for (double s = 0.0; s <= 1.0; s += 0.01)
    for (const auto& o : t.obstacles) blocked = blocked || insideObstacle(o, s * c->x, s * c->y);
  EXPECT_TRUE(blocked);
}

}  // namespace
}  // namespace recolab::arena
