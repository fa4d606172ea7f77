// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/arena/arena.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "recolab/common/text.hpp"

namespace recolab::arena {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kMaxArenaSize = 1000.0;  // m: RoboGen's arenas measure a few metres
constexpr double kInf = std::numeric_limits<double>::infinity();

// Top-level fields this format knows; anything else is kept in Arena::extra.
constexpr const char* kKnownFields[] = {"name",  "size",      "wall",   "floor",  "start",  "starts",
                                        "goals", "obstacles", "lights", "format", "version"};

bool known(const std::string& key) {
  for (const char* k : kKnownFields)
    if (key == k) return true;
  return false;
}

// The value at `c`, checked against `field`'s range.
double number(const JsonCursor& c, const ArenaNumber& field) {
  const double v = c.getDouble();
  if (const std::string why = field.range.problem(v, false, field.unit); !why.empty()) c.fail(why);
  return v;
}

// The optional key of object `c`, checked against `field` (the pointer's last part is the key).
double number(const JsonCursor& c, std::string_view field, double fallback) {
  const ArenaNumber& f = arenaNumber(field);
  const auto key = f.pointer.substr(f.pointer.rfind('/') + 1);
  const auto v = c.optional(key);
  return v ? number(*v, f) : fallback;
}

Pose2 poseFromJson(const JsonCursor& c) {
  c.requireObject();
  return Pose2{c["x"].getDouble(), c["y"].getDouble(), c.getDouble("yaw", 0.0) * kDegToRad};
}

Json toJson(const Pose2& p) {
  return {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw * kRadToDeg}};
}

bool insideArena(const Arena& a, double x, double y) {
  return std::abs(x) <= a.sizeX / 2.0 && std::abs(y) <= a.sizeY / 2.0;
}

std::string point(double x, double y) {
  std::ostringstream ss;
  ss << "(" << x << ", " << y << ")";
  return ss.str();
}

}  // namespace

const std::vector<ArenaNumber>& arenaNumbers() {
  static const Arena a;
  static const Goal g;
  static const Light l;
  static const std::vector<ArenaNumber> table{
      {"/size", "m", {0.0, kMaxArenaSize, true}, a.sizeX, "width (x) and depth (y), each"},
      {"/wall/height", "m", {0.0, 10.0}, a.wallHeight, "height of the walls; 0: no walls"},
      {"/wall/thickness", "m", {1e-4, 10.0}, a.wallThickness, "thickness of the walls"},
      {"/floor/friction", "", {0.0, 100.0}, a.friction, "friction coefficient of the floor"},
      {"/goals/*/radius", "m", {0.0, kInf, true}, g.radius, "a goal is reached when the core is this close"},
      {"/obstacles/*/size", "m", {0.0, kInf, true}, std::nullopt, "an obstacle's full extents x, y, z, each"},
      {"/lights/*/z", "m", {}, l.z, "height of a light"},
      {"/lights/*/intensity", "", {0.0, 1e6}, l.intensity, "intensity of a light"},
  };
  return table;
}

const ArenaNumber& arenaNumber(std::string_view pointer) {
  for (const auto& f : arenaNumbers())
    if (f.pointer == pointer) return f;
  throw std::out_of_range("no arena number " + std::string(pointer));
}

const Goal* Arena::findGoal(const std::string& goalName) const {
  for (const auto& g : goals)
    if (g.name == goalName) return &g;
  return nullptr;
}

Arena arenaFromJson(const JsonCursor& c) {
  c.requireObject();
  for (const char* k : {"format", "version", "description"}) (void)c.has(k);  // known, kept in `extra`
  Arena a;
  a.name = c.getString("name", "arena");
  if (auto size = c.optional("size")) {
    size->requireArray();
    if (size->size() != 2) size->fail("expected [width, depth] in metres");
    a.sizeX = number(size->at(0), arenaNumber("/size"));
    a.sizeY = number(size->at(1), arenaNumber("/size"));
  }
  if (auto wall = c.optional("wall")) {
    wall->requireObject();
    a.wallHeight = number(*wall, "/wall/height", a.wallHeight);
    a.wallThickness = number(*wall, "/wall/thickness", a.wallThickness);
  }
  if (auto floor = c.optional("floor")) {
    floor->requireObject();
    a.friction = number(*floor, "/floor/friction", a.friction);
  }
  if (auto starts = c.optional("starts")) {
    starts->requireArray();
    if (starts->size() == 0) starts->fail("needs at least one start pose");
    a.starts.clear();
    for (std::size_t i = 0; i < starts->size(); ++i) a.starts.push_back(poseFromJson(starts->at(i)));
  } else if (auto start = c.optional("start")) {
    a.starts = {poseFromJson(*start)};
  }
  for (std::size_t i = 0; i < a.starts.size(); ++i) {
    if (!insideArena(a, a.starts[i].x, a.starts[i].y)) {
      c.fail("start " + point(a.starts[i].x, a.starts[i].y) + " lies outside the arena");
    }
  }
  if (auto goals = c.optional("goals")) {
    goals->requireArray();
    for (std::size_t i = 0; i < goals->size(); ++i) {
      auto g = goals->at(i);
      g.requireObject();
      Goal goal;
      goal.name = g.getString("name", std::string(1, static_cast<char>('A' + static_cast<int>(i % 26))));
      goal.x = g["x"].getDouble();
      goal.y = g["y"].getDouble();
      goal.radius = number(g, "/goals/*/radius", goal.radius);
      if (!insideArena(a, goal.x, goal.y)) g.fail("goal '" + goal.name + "' lies outside the arena");
      if (a.findGoal(goal.name)) g["name"].fail("duplicate goal name '" + goal.name + "'");
      a.goals.push_back(goal);
    }
  }
  if (auto obstacles = c.optional("obstacles")) {
    obstacles->requireArray();
    for (std::size_t i = 0; i < obstacles->size(); ++i) {
      auto o = obstacles->at(i);
      o.requireObject();
      Obstacle ob;
      ob.x = o["x"].getDouble();
      ob.y = o["y"].getDouble();
      auto size = o["size"];
      size.requireArray();
      if (size.size() != 3) size.fail("expected [x, y, z] full extents in metres");
      ob.sizeX = number(size.at(0), arenaNumber("/obstacles/*/size"));
      ob.sizeY = number(size.at(1), arenaNumber("/obstacles/*/size"));
      ob.sizeZ = number(size.at(2), arenaNumber("/obstacles/*/size"));
      ob.yaw = o.getDouble("yaw", 0.0) * kDegToRad;
      a.obstacles.push_back(ob);
    }
  }
  if (auto lights = c.optional("lights")) {
    lights->requireArray();
    for (std::size_t i = 0; i < lights->size(); ++i) {
      auto l = lights->at(i);
      l.requireObject();
      Light light;
      light.x = l["x"].getDouble();
      light.y = l["y"].getDouble();
      light.z = number(l, "/lights/*/z", light.z);
      light.intensity = number(l, "/lights/*/intensity", light.intensity);
      a.lights.push_back(light);
    }
  }
  for (auto it = c.value().begin(); it != c.value().end(); ++it) {
    if (!known(it.key())) a.extra[it.key()] = it.value();
  }
  return a;
}

Json toJson(const Arena& a) {
  Json j = a.extra.is_object() ? a.extra : Json::object();
  j["name"] = a.name;
  j["size"] = {a.sizeX, a.sizeY};
  j["wall"] = {{"height", a.wallHeight}, {"thickness", a.wallThickness}};
  j["floor"] = {{"friction", a.friction}};
  j["start"] = toJson(a.start());
  if (a.starts.size() > 1) {
    Json s = Json::array();
    for (const auto& p : a.starts) s.push_back(toJson(p));
    j["starts"] = s;
  }
  Json goals = Json::array();
  for (const auto& g : a.goals)
    goals.push_back({{"name", g.name}, {"x", g.x}, {"y", g.y}, {"radius", g.radius}});
  j["goals"] = goals;
  Json obstacles = Json::array();
  for (const auto& o : a.obstacles) {
    obstacles.push_back(
        {{"x", o.x}, {"y", o.y}, {"size", {o.sizeX, o.sizeY, o.sizeZ}}, {"yaw", o.yaw * kRadToDeg}});
  }
  j["obstacles"] = obstacles;
  Json lights = Json::array();
  for (const auto& l : a.lights)
    lights.push_back({{"x", l.x}, {"y", l.y}, {"z", l.z}, {"intensity", l.intensity}});
  j["lights"] = lights;
  return j;
}

Arena loadArena(const std::filesystem::path& file) {
  const Json j = readJsonFile(file);
  requireFileKind(j, file.string(), "arena");
  return decodeDocument(j, file.string(), [](const JsonCursor& c) { return arenaFromJson(c); });
}

void saveArena(const std::filesystem::path& file, const Arena& arena) {
  writeJsonFile(file, toJson(arena));
}

Goal parseGoal(const std::string& text, const Arena& arena) {
  if (const Goal* g = arena.findGoal(text)) return *g;
  const auto comma = text.find(',');
  if (comma != std::string::npos) {
    try {
      std::size_t n1 = 0, n2 = 0;
      const std::string xs = text.substr(0, comma), ys = text.substr(comma + 1);
      Goal g{text, std::stod(xs, &n1), std::stod(ys, &n2), 0.1};
      if (n1 == xs.size() && n2 == ys.size() && std::isfinite(g.x) && std::isfinite(g.y)) return g;
    } catch (const std::exception&) {
    }
  }
  std::string names;
  for (const auto& g : arena.goals) names += (names.empty() ? "" : ", ") + g.name;
  throw Error("goal '" + text + "': not a goal of arena '" + arena.name + "' (" +
              (names.empty() ? std::string("it has none") : "it has " + names) + ") and not X,Y");
}

std::optional<std::string> outsideWalls(const Arena& a, double x, double y) {
  if (!(a.wallHeight > 0.0)) return std::nullopt;
  constexpr double kTolerance = 0.1;  // m beyond the walls' outer faces
  const double hx = a.sizeX / 2.0 + a.wallThickness + kTolerance;
  const double hy = a.sizeY / 2.0 + a.wallThickness + kTolerance;
  if (std::abs(x) <= hx && std::abs(y) <= hy) return std::nullopt;  // NaN falls through: outside
  std::ostringstream ss;
  ss << "the robot left the arena through its walls: its core ended at " << point(x, y) << ", "
     << std::hypot(x, y) << " m from the centre of the " << a.sizeX << " x " << a.sizeY << " m arena '"
     << a.name << "'";
  return ss.str();
}

bool insideObstacle(const Obstacle& o, double x, double y, double margin) {
  // Into the obstacle's frame: rotate by -yaw about its centre.
  const double dx = x - o.x, dy = y - o.y;
  const double c = std::cos(o.yaw), s = std::sin(o.yaw);
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  return std::abs(lx) <= o.sizeX / 2.0 + margin && std::abs(ly) <= o.sizeY / 2.0 + margin;
}

}  // namespace recolab::arena
