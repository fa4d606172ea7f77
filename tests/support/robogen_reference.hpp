// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The reference data recorded from RoboGen itself (tests/data/robogen and tests/data/robogen-parts, see
// their README.md), as the golden fidelity tests read it (tests/core/sim/robogen_*_test.cpp): the index of
// each set, a robot's geometry at t = 0 (geom.txt), its trace (trace.csv) and fitness, the robots RoboGen
// reproduces itself, and the flat arena they were recorded in.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"

namespace recolab::test {

// The recorded sets: "robogen" (hinges, bricks, bars, sensors) and "robogen-parts" (rotational parts).
inline constexpr const char* kMainSet = "robogen";
inline constexpr const char* kPartsSet = "robogen-parts";

inline std::filesystem::path dataDir(const std::string& set = kMainSet) {
  return std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / set;
}

inline std::vector<std::string> lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) ADD_FAILURE() << "cannot read " << file;
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string f; std::getline(in, f, sep);) out.push_back(f);
  return out;
}

struct IndexRow {
  std::string name;
  int parts = 0, motors = 0, sensors = 0;
  double fitness = 0.0, displacement = 0.0;
  bool moves = false;
};

// sensitivity.csv: the robots whose displacement RoboGen reproduces itself within +-25 % under every one of
// the file's perturbations of its start (turns by 0.001-0.1 degrees, shifts by 1 um-0.1 mm; README.md there).
inline std::set<std::string> readRobust() {
  std::set<std::string> out;
  const auto rows = lines(dataDir() / "sensitivity.csv");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto f = split(rows[i], ',');
    if (f.size() < 4) {
      ADD_FAILURE() << "sensitivity.csv: bad row " << rows[i];
      continue;
    }
    const double base = std::stod(f[1]);
    auto close = [&](const std::string& v) { return std::abs(std::stod(v) / base - 1.0) <= 0.25; };
    if (std::all_of(f.begin() + 2, f.end(), close)) out.insert(f[0]);
  }
  return out;
}

inline std::vector<IndexRow> readIndex(const std::string& set = kMainSet) {
  std::vector<IndexRow> out;
  const auto rows = lines(dataDir(set) / "index.csv");
  for (std::size_t i = 1; i < rows.size(); ++i) {  // row 0: header
    const auto f = split(rows[i], ',');
    if (f.size() != 7) {
      ADD_FAILURE() << "index.csv: bad row " << rows[i];
      continue;
    }
    out.push_back({f[0], std::stoi(f[1]), std::stoi(f[2]), std::stoi(f[3]), std::stod(f[4]), std::stod(f[5]),
                   f[6] == "1"});
  }
  return out;
}

// geom.txt: P lines (part roots) and J lines (motor hinges).
struct RobogenGeometry {
  std::map<std::string, Eigen::Vector3d> roots;
  struct Hinge {
    int motor;
    std::string part;
    Eigen::Vector3d anchor, axis;
  };
  std::vector<Hinge> hinges;  // in motor order
};

inline RobogenGeometry readGeometry(const std::string& robot, const std::string& set = kMainSet) {
  RobogenGeometry g;
  for (const auto& line : lines(dataDir(set) / robot / "geom.txt")) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "P") {
      std::string part;
      Eigen::Vector3d p;
      in >> part >> p.x() >> p.y() >> p.z();
      g.roots[part] = p;
    } else if (tag == "J") {
      RobogenGeometry::Hinge h;
      in >> h.motor >> h.part >> h.anchor.x() >> h.anchor.y() >> h.anchor.z() >> h.axis.x() >> h.axis.y() >>
          h.axis.z();
      g.hinges.push_back(h);
    }
  }
  std::sort(g.hinges.begin(), g.hinges.end(), [](const auto& a, const auto& b) { return a.motor < b.motor; });
  return g;
}

// trace.csv as numbers, with the header's column names.
struct Trace {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  }
};

inline Trace readTrace(const std::string& robot, const std::string& set = kMainSet) {
  Trace t;
  const auto text = lines(dataDir(set) / robot / "trace.csv");
  if (text.empty()) return t;
  t.columns = split(text[0], ',');
  for (std::size_t i = 1; i < text.size(); ++i) {
    std::vector<double> row;
    for (const auto& f : split(text[i], ',')) row.push_back(std::stod(f));
    t.rows.push_back(std::move(row));
  }
  return t;
}

inline double readFitness(const std::string& robot) {
  const auto text = lines(dataDir() / robot / "fitness.txt");
  return text.empty() ? std::nan("") : std::stod(text[0]);
}

inline const arena::Arena& flatArena() {
  static const arena::Arena arena = arena::loadArena(dataDir() / "flat-arena.json");
  return arena;
}

inline double degrees(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

}  // namespace recolab::test
