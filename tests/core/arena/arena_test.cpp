// SPDX-License-Identifier: GPL-3.0-or-later
// Arena files: the SPEC §7 schema, round-trips, field errors, goal parsing, obstacle containment, and the
// table of the file's numbers (ranges, defaults) against the reader and docs/formats.md.

#include "recolab/arena/arena.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "recolab/common/text.hpp"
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
  EXPECT_NEAR(a.start().yaw, std::numbers::pi / 2, test::kExact);
  ASSERT_EQ(a.goals.size(), 1u);
  EXPECT_DOUBLE_EQ(a.goals[0].radius, 0.2);
  ASSERT_EQ(a.obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(a.obstacles[0].sizeX, 1.2);
  EXPECT_NEAR(a.obstacles[0].yaw, std::numbers::pi / 6, test::kExact);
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
  EXPECT_EQ(errorOf(R"({"size": [4, -1]})"), "test.json: /size/1: must be in (0, 1000] m, got -1");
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
  // Every shipped arena loads, named as its file.
  int shipped = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::sourceDir() / "arenas")) {
    if (entry.path().extension() != ".json") continue;
    EXPECT_EQ(loadArena(entry.path()).name, entry.path().stem().string());
    ++shipped;
  }
  EXPECT_GE(shipped, 5);
  for (const char* file : {"thesis-obstacles.json", "thesis-obstacles-straight-b.json"}) {
    SCOPED_TRACE(file);
    const Arena t = loadArena(test::sourceDir() / "arenas" / file);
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
}

// ---- The table of the arena's numbers ------------------------------------------------------------------

// An arena file with `v` at `pointer` (every list entry the table's "*" stands for has the fields it needs),
// and how to read the number back.
struct NumberCase {
  std::string json;
  double (*read)(const Arena&);
};

// Per number of the table: the file around it and how to read it back.
struct NumberFile {
  std::string_view pointer, before, after;
  double (*read)(const Arena&);
};
constexpr NumberFile kNumberFiles[] = {
    {"/size", R"({"size": [1, )", "]}", [](const Arena& a) { return a.sizeY; }},
    {"/wall/height", R"({"wall": {"height": )", "}}", [](const Arena& a) { return a.wallHeight; }},
    {"/wall/thickness", R"({"wall": {"thickness": )", "}}", [](const Arena& a) { return a.wallThickness; }},
    {"/floor/friction", R"({"floor": {"friction": )", "}}", [](const Arena& a) { return a.friction; }},
    {"/goals/*/radius", R"({"goals": [{"x": 0, "y": 0, "radius": )", "}]}",
     [](const Arena& a) { return a.goals.at(0).radius; }},
    {"/obstacles/*/size", R"({"obstacles": [{"x": 1, "y": 1, "size": [0.1, 0.1, )", "]}]}",
     [](const Arena& a) { return a.obstacles.at(0).sizeZ; }},
    {"/lights/*/z", R"({"lights": [{"x": 0, "y": 0, "z": )", "}]}",
     [](const Arena& a) { return a.lights.at(0).z; }},
    {"/lights/*/intensity", R"({"lights": [{"x": 0, "y": 0, "intensity": )", "}]}",
     [](const Arena& a) { return a.lights.at(0).intensity; }},
};

NumberCase numberCase(std::string_view pointer, double v) {
  for (const NumberFile& f : kNumberFiles)
    if (f.pointer == pointer) return {std::string(f.before) + formatNumber(v) + std::string(f.after), f.read};
  ADD_FAILURE() << "no test case for " << pointer;
  return {"{}", [](const Arena&) { return 0.0; }};
}

// The same file without the number (nullopt when the table says it is required).
std::optional<NumberCase> withoutNumber(std::string_view pointer) {
  if (pointer == "/goals/*/radius")
    return NumberCase{R"({"goals": [{"x": 0, "y": 0}]})",
                      [](const Arena& a) { return a.goals.at(0).radius; }};
  if (pointer == "/lights/*/z")
    return NumberCase{R"({"lights": [{"x": 0, "y": 0}]})", [](const Arena& a) { return a.lights.at(0).z; }};
  if (pointer == "/lights/*/intensity")
    return NumberCase{R"({"lights": [{"x": 0, "y": 0}]})",
                      [](const Arena& a) { return a.lights.at(0).intensity; }};
  if (pointer == "/obstacles/*/size") return std::nullopt;
  return NumberCase{"{}", numberCase(pointer, 0).read};
}

TEST(ArenaNumbers, TheReaderKeepsEveryRangeAndDefaultOfTheTable) {
  ASSERT_FALSE(arenaNumbers().empty());
  for (const ArenaNumber& f : arenaNumbers()) {
    SCOPED_TRACE(std::string(f.pointer));
    // A value inside is read as written.
    const ValueRange& r = f.range;
    const double inside = std::isfinite(r.max) && std::isfinite(r.min) ? (r.min + r.max) / 2
                          : std::isfinite(r.min)                       ? r.min + 0.5
                                                                       : 0.25;
    const NumberCase in = numberCase(f.pointer, inside);
    EXPECT_DOUBLE_EQ(in.read(parse(in.json.c_str())), inside);
    // The bounds: the lower one refused if open, accepted if closed; the upper one accepted, above it
    // refused.
    if (std::isfinite(r.min)) {
      const NumberCase at = numberCase(f.pointer, r.min);
      if (r.minOpen) {
        // "must be greater than 0 m", or the interval it must be in.
        const std::string why = errorOf(at.json.c_str());
        EXPECT_TRUE(why.find("must be greater than") != std::string::npos ||
                    why.find("must be in " + r.text()) != std::string::npos)
            << why;
      } else {
        EXPECT_DOUBLE_EQ(at.read(parse(at.json.c_str())), r.min);
      }
      const NumberCase below = numberCase(f.pointer, r.min - 1);
      EXPECT_NE(errorOf(below.json.c_str()), "");
    }
    if (std::isfinite(r.max)) {
      const NumberCase at = numberCase(f.pointer, r.max);
      EXPECT_DOUBLE_EQ(at.read(parse(at.json.c_str())), r.max);
      const std::string above = errorOf(numberCase(f.pointer, r.max * 2 + 1).json.c_str());
      EXPECT_NE(above, "");
    }
    // Left out, the number is the table's default; a required one is refused.
    const auto without = withoutNumber(f.pointer);
    ASSERT_EQ(without.has_value(), f.defaultValue.has_value());
    if (without) {
      EXPECT_DOUBLE_EQ(without->read(parse(without->json.c_str())), *f.defaultValue);
    } else {
      EXPECT_NE(errorOf(R"({"obstacles": [{"x": 1, "y": 1}]})"), "");
    }
  }
}

TEST(ArenaNumbers, FormatsMdStatesEveryRangeAndDefaultOfTheTable) {
  std::ifstream in(test::sourceDir() / "docs" / "formats.md");
  ASSERT_TRUE(in) << "docs/formats.md";
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  for (const ArenaNumber& f : arenaNumbers()) {
    // "/goals/*/radius" is written `goals[].radius`, "/wall/height" `wall.height`.
    std::string name(f.pointer.substr(1));
    for (std::size_t at; (at = name.find("/*/")) != std::string::npos;) name.replace(at, 3, "[].");
    std::replace(name.begin(), name.end(), '/', '.');
    SCOPED_TRACE(name);
    const std::string head = "| `" + name + "` |";
    const auto row =
        std::find_if(lines.begin(), lines.end(), [&](const std::string& l) { return l.starts_with(head); });
    ASSERT_NE(row, lines.end()) << "no row " << head << " in the arena table of docs/formats.md";
    const std::string last = row->substr(row->rfind('|', row->size() - 2));
    EXPECT_NE(row->find(std::string(f.meaning)), std::string::npos) << *row;
    if (!f.range.text().empty()) {
      EXPECT_NE(row->find(", " + f.range.text()), std::string::npos) << *row;
    }
    if (!f.unit.empty()) {
      EXPECT_NE(row->find(", " + std::string(f.unit)), std::string::npos) << *row;
    }
    EXPECT_NE(last.find(f.defaultValue ? formatNumber(*f.defaultValue) : "required"), std::string::npos)
        << *row;
  }
}

}  // namespace
}  // namespace recolab::arena
