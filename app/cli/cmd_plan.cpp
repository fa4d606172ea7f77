// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli plan: the A* route the A* fitness compares robots with (SPEC §5.3), for an arena, a goal and a
// robot footprint. Also `recolab-cli bench plan`: grid building and A* searches per second.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "bench.hpp"
#include "cli.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/planning/astar.hpp"

namespace recolab::cli {
namespace {

constexpr const char* kPlanUsage =
    "usage: recolab-cli plan --goal X,Y|NAME [--arena ARENA] [--start X,Y] [--cell M] [--radius M]\n"
    "                        [--json] [--map]\n"
    "\n"
    "Plans the A* route used by the 'astar' fitness: the arena is cut into square cells; cells overlapping\n"
    "an obstacle (rotated boxes included) or reaching into the walls are closed; the closed region is grown\n"
    "by the robot's footprint radius (a cell closes when its centre is nearer than the radius to a closed\n"
    "cell or the arena edge); then 8-connected A* (diagonals cost sqrt2 cells, no cutting past closed\n"
    "corners) runs from the start cell to the goal cell.\n"
    "\n"
    "options:\n"
    "  --arena ARENA   arena file or shipped name (default: open)\n"
    "  --goal G        a goal name of the arena (e.g. A) or X,Y in metres (required)\n"
    "  --start X,Y     start point in metres (default: the arena's start pose)\n"
    "  --cell M        cell size in metres (default: 0.05)\n"
    "  --radius M      robot footprint radius for inflation, metres (default: 0)\n"
    "  --json          print the result as JSON: found, reason, cells, points, length, ...\n"
    "  --map           also draw the grid ('#' closed, '.' open, '*' path), top row = largest y\n"
    "\n"
    "Prints the path's cells (column, row), its metric points (cell centres) and its length in metres.\n"
    "Exit status: 0 path found, 1 no path (the reason is printed) or bad input, 2 misuse.\n";

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

int runPlan(Args& args) {
  const std::string arenaName = args.string("--arena", "open");
  const auto goalText = args.option("--goal");
  const auto startText = args.option("--start");
  const double cell = args.number("--cell", planning::kDefaultCellSize);
  const double radius = args.number("--radius", 0.0);
  const bool json = args.flag("--json");
  const bool map = args.flag("--map");
  args.finish();
  if (!goalText) throw UsageError("--goal is required (a goal name of the arena or X,Y)");
  if (!(cell > 0.0) || !std::isfinite(cell)) throw UsageError("--cell: must be a positive number of metres");
  if (!(radius >= 0.0) || !std::isfinite(radius)) throw UsageError("--radius: must be at least 0 metres");

  const arena::Arena arena = arena::loadArena(resolveData(arenaName, "arenas", ".json"));
  const arena::Goal goal = arena::parseGoal(*goalText, arena);
  planning::Point2 start{arena.start().x, arena.start().y};
  if (startText) {
    const auto [x, y] = parsePair("--start", *startText);
    start = {x, y};
  }
  const planning::PlanOptions options{cell, radius};
  const planning::PlanResult p = planning::planOnArena(arena, start, {goal.x, goal.y}, options);
  const double straight = std::hypot(goal.x - start.x, goal.y - start.y);

  if (json) {
    Json cells = Json::array(), points = Json::array();
    for (const auto& c : p.cells) cells.push_back({c.col, c.row});
    for (const auto& q : p.points) points.push_back({q.x, q.y});
    Json out = {{"arena", arena.name},
                {"start", {start.x, start.y}},
                {"goal", {{"name", goal.name}, {"x", goal.x}, {"y", goal.y}}},
                {"cellSize", cell},
                {"footprintRadius", radius},
                {"found", p.found},
                {"straightLine", straight},
                {"expanded", p.expanded}};
    if (p.found) {
      out["length"] = p.length;
      out["cells"] = cells;
      out["points"] = points;
    } else {
      out["reason"] = p.reason;
    }
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "arena " << arena.name << " (" << fmt(arena.sizeX) << " x " << fmt(arena.sizeY)
              << " m), cells of " << fmt(cell) << " m, footprint radius " << fmt(radius) << " m\n"
              << "start (" << fmt(start.x) << ", " << fmt(start.y) << "), goal " << goal.name << " ("
              << fmt(goal.x) << ", " << fmt(goal.y) << "), straight line " << fmt(straight) << " m\n";
    if (p.found) {
      std::cout << "path: " << p.cells.size() << " cells, length " << fmt(p.length) << " m (" << p.expanded
                << " cells expanded)\ncells:";
      for (const auto& c : p.cells) std::cout << " (" << c.col << "," << c.row << ")";
      std::cout << "\npoints (m):";
      for (const auto& q : p.points) std::cout << " (" << fmt(q.x) << "," << fmt(q.y) << ")";
      std::cout << "\n";
    } else {
      std::cout << "no path: " << p.reason << "\n";
    }
  }
  if (map) {
    const auto grid = planning::OccupancyGrid::fromArena(arena, cell, radius);
    (json ? std::cerr : std::cout) << grid.toAscii(p.cells);
  }
  return p.found ? 0 : 1;
}

const bool kPlanRegistered =
    registerCommand({"plan", "plan the A* route to a goal in an arena", kPlanUsage, runPlan});

// ---- bench plan ------------------------------------------------------------------------------------------

const NumberOption kPlanRadius{.flag = "--radius",
                               .metavar = "R",
                               .meaning = "Robot radius the obstacles are grown by",
                               .unit = "m",
                               .range = ValueRange{0, 1000},
                               .fallback = 0.1};
const NumberOption kPlanRepeats{.flag = "--repeat",
                                .metavar = "N",
                                .meaning = "Grid builds and A* searches timed",
                                .range = ValueRange{1, 1'000'000},
                                .fallback = 200,
                                .integer = true};

int runPlanBench(Args& args) {
  const std::string arenaName = args.string("--arena", "thesis-obstacles");
  const std::string goalText = args.string("--goal", "C");
  const double radius = kPlanRadius.read(args);
  const long long repeats = kPlanRepeats.readInteger(args);
  const bool json = args.flag("--json");
  finishBench(args);
  const arena::Arena arena = arena::loadArena(resolveData(arenaName, "arenas", ".json"));
  const arena::Goal goal = arena::parseGoal(goalText, arena);
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  auto t0 = Clock::now();
  planning::OccupancyGrid grid =
      planning::OccupancyGrid::fromArena(arena, planning::kDefaultCellSize, radius);
  for (long long i = 1; i < repeats; ++i)
    grid = planning::OccupancyGrid::fromArena(arena, planning::kDefaultCellSize, radius);
  const double gridMicros = 1e6 * since(t0) / static_cast<double>(repeats);

  planning::PathPlanner planner(grid);
  const planning::Cell s = grid.cellAt(arena.start().x, arena.start().y), g = grid.cellAt(goal.x, goal.y);
  planning::PlanResult p;
  t0 = Clock::now();
  for (long long i = 0; i < repeats; ++i) p = planner.plan(s, g);
  const double planMicros = 1e6 * since(t0) / static_cast<double>(repeats);

  if (json) {
    std::cout
        << Json{{"arena", arena.name},      {"goal", goal.name},       {"cells", grid.cols() * grid.rows()},
                {"found", p.found},         {"length", p.length},      {"expanded", p.expanded},
                {"gridMicros", gridMicros}, {"planMicros", planMicros}}
               .dump(2)
        << "\n";
  } else {
    std::cout << "arena " << arena.name << ", goal " << goal.name << ", " << grid.cols() << " x "
              << grid.rows() << " cells, footprint " << fmt(radius) << " m\n"
              << "grid build (raster + inflation): " << fmt(gridMicros) << " us\n"
              << "A* search: " << fmt(planMicros) << " us (" << p.expanded << " cells expanded, "
              << (p.found ? "length " + fmt(p.length) + " m" : "no path") << ")\n";
  }
  return 0;
}

const bool kPlanBenchRegistered = registerBenchmark(
    {"plan", "occupancy-grid building and A* searches (planning)",
     benchUsage("usage: recolab-cli bench plan [--arena ARENA] [--goal G] [--radius R] "
                "[--repeat N] [--json]\n"
                "  Times building the arena's occupancy grid and an A* search from the start\n"
                "  to the goal, each the mean of N repeats.\n"
                "  --arena ARENA    a shipped arena or a file (default thesis-obstacles)\n"
                "  --goal G         a goal of the arena or X,Y (default C)\n",
                {&kPlanRadius, &kPlanRepeats},
                "  --json           print one JSON object instead of the report\n"),
     runPlanBench});

}  // namespace
}  // namespace recolab::cli
