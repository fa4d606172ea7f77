// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/arena/arena.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace recolab::arena {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kMaxArenaSize = 1000.0;  // m: RoboGen's arenas measure a few metres

// Top-level fields this format knows; anything else is kept in Arena::extra.
constexpr const char* kKnownFields[] = {"name",  "size",      "wall",   "floor",  "start",  "starts",
                                        "goals", "obstacles", "lights", "format", "version"};

bool known(const std::string& key) {
  for (const char* k : kKnownFields)
    if (key == k) return true;
  return false;
}

double positive(const JsonCursor& c) {
  const double v = c.getDouble();
  if (!(v > 0.0)) c.fail("must be greater than 0, got " + c.value().dump());
  return v;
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
    a.sizeX = positive(size->at(0));
    a.sizeY = positive(size->at(1));
    if (a.sizeX > kMaxArenaSize || a.sizeY > kMaxArenaSize)
      size->fail("an arena is at most " + std::to_string(static_cast<int>(kMaxArenaSize)) +
                 " m on a side, got " + point(a.sizeX, a.sizeY));
  }
  if (auto wall = c.optional("wall")) {
    wall->requireObject();
    a.wallHeight = wall->getDoubleIn("height", a.wallHeight, 0.0, 10.0);
    a.wallThickness = wall->getDoubleIn("thickness", a.wallThickness, 1e-4, 10.0);
  }
  if (auto floor = c.optional("floor")) {
    floor->requireObject();
    a.friction = floor->getDoubleIn("friction", a.friction, 0.0, 100.0);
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
      if (auto r = g.optional("radius")) goal.radius = positive(*r);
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
      ob.sizeX = positive(size.at(0));
      ob.sizeY = positive(size.at(1));
      ob.sizeZ = positive(size.at(2));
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
      light.z = l.getDouble("z", light.z);
      light.intensity = l.getDoubleIn("intensity", light.intensity, 0.0, 1e6);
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
