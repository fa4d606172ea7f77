// SPDX-License-Identifier: GPL-3.0-or-later
// body::robogenBuildPoses (RoboGen's float build, emulated) against RoboGen's own t = 0 geometry at full
// precision: tests/data/robogen/<robot>/geom-precise.txt, recorded by tools/robogen-record-geometry.sh with
// tools/robogen/geom-precise.patch. Every geom's centre and attitude, every ODE body's centre and every hinge
// anchor (as stored relative to each of its bodies) of the 95 recorded robots.

#include "recolab/body/robogen_build.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "recolab/common/json.hpp"
#include "recolab/robot/robot.hpp"
#include "sim/robot_model.hpp"
#include "support/robogen_reference.hpp"

namespace recolab {
namespace {

using test::dataDir;  // the recorded RoboGen robots (support/robogen_reference.hpp)

struct RecordedGeom {
  std::array<double, 3> pos, bodyPos;
  std::array<double, 4> att;
};
struct RecordedHinge {
  std::string body1, body2;  // "part index" of the first geom on each ODE body
  std::array<double, 3> anchor1, anchor2, axis;
};
struct Recorded {
  std::map<std::string, RecordedGeom> geoms;  // "part index"
  std::vector<std::string> order;             // geom keys in file order
  std::vector<RecordedHinge> hinges;
};

Recorded readPrecise(const std::filesystem::path& file) {
  Recorded r;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "B") {
      std::string part;
      int index;
      RecordedGeom g;
      s >> part >> index;
      for (double& v : g.pos) s >> v;
      for (double& v : g.att) s >> v;
      for (double& v : g.bodyPos) s >> v;
      const std::string key = part + " " + std::to_string(index);
      r.geoms[key] = g;
      r.order.push_back(key);
    } else if (tag == "H") {
      std::string part, p1, p2;
      int i1, i2;
      RecordedHinge h;
      s >> part >> p1 >> i1 >> p2 >> i2;
      h.body1 = p1 + " " + std::to_string(i1);
      h.body2 = p2 + " " + std::to_string(i2);
      for (double& v : h.anchor1) s >> v;
      for (double& v : h.anchor2) s >> v;
      for (double& v : h.axis) s >> v;
      r.hinges.push_back(h);
    }
  }
  return r;
}

double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}
// rotation angle between two unit quaternions (x, y, z, w), sign-insensitive
// (2 |q_a - q_b| after aligning signs: twice the chord, ~ the angle for small ones, without acos's
// ill-conditioning near 1)
double angleBetween(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const double s = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0 ? -1.0 : 1.0;
  double d2 = 0;
  for (std::size_t i = 0; i < 4; ++i) d2 += (a[i] - s * b[i]) * (a[i] - s * b[i]);
  return 2 * std::sqrt(d2);
}

struct Stats {
  std::vector<double> v;
  double max() const { return v.empty() ? 0 : *std::max_element(v.begin(), v.end()); }
  double p99() const {
    if (v.empty()) return 0;
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    return s[std::min(s.size() - 1,
                      static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(s.size()))) - 1)];
  }
};

std::vector<std::string> robots() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dataDir()))
    if (std::filesystem::exists(e.path() / "geom-precise.txt")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// RoboGen's part order: the order of robot.json's part list.
std::vector<std::string> partOrder(const std::filesystem::path& robotJson) {
  const Json j = readJsonFile(robotJson);
  std::vector<std::string> ids;
  for (const auto& p : j.at("body").at("part")) ids.push_back(p.at("id").get<std::string>());
  return ids;
}

// Every geom, ODE body and hinge of the recorded robot in `dir` against robogenBuildPoses, into the stats;
// returns the robot's largest geom-centre deviation.
struct Deviations {
  Stats geomPos, bodyPos, geomAtt, anchor, violation;
};
void compareWithRecording(const std::filesystem::path& dir, Deviations& d, double& robotMax) {
  const std::string name = dir.filename().string();
  const robot::Robot robot = robot::loadRobot(dir / "robot.json");
  const auto order = partOrder(dir / "robot.json");
  const body::RobogenBuild build = body::robogenBuildPoses(robot.body, order);
  const Recorded rec = readPrecise(dir / "geom-precise.txt");
  ASSERT_EQ(build.geoms.size(), rec.geoms.size()) << name;
  Stats robotPos;
  // the first geom on each ODE body names it, as in the recording
  std::map<int, std::string> bodyName;
  for (const auto& g : build.geoms) {
    const std::string key = g.partId + " " + std::to_string(g.index);
    bodyName.emplace(g.odeBody, key);
    const auto it = rec.geoms.find(key);
    ASSERT_NE(it, rec.geoms.end()) << name << ": no recorded " << key;
    const double dd = dist(g.pose.position, it->second.pos);
    d.geomPos.v.push_back(dd);
    robotPos.v.push_back(dd);
    d.geomAtt.v.push_back(angleBetween(g.pose.attitude, it->second.att));
    if (const char* v = std::getenv("RECOLAB_ROBOGEN_BUILD_DUMP"); v && name == v)
      std::cout << key << ": centre off by " << dd << " m, attitude by "
                << angleBetween(g.pose.attitude, it->second.att) << " rad\n";
    d.bodyPos.v.push_back(
        dist(build.odeBodies[static_cast<std::size_t>(g.odeBody)].position, it->second.bodyPos));
  }
  ASSERT_EQ(build.hinges.size(), rec.hinges.size()) << name;
  for (const auto& h : build.hinges) {
    const std::string n1 = bodyName.at(h.body1), n2 = bodyName.at(h.body2);
    const auto it = std::find_if(rec.hinges.begin(), rec.hinges.end(),
                                 [&](const RecordedHinge& r) { return r.body1 == n1 && r.body2 == n2; });
    ASSERT_NE(it, rec.hinges.end()) << name << ": no recorded hinge between " << n1 << " and " << n2;
    d.anchor.v.push_back(std::max(dist(h.anchor1, it->anchor1), dist(h.anchor2, it->anchor2)));
    d.violation.v.push_back(dist(h.anchor1, h.anchor2));
  }
  robotMax = robotPos.max();
}

TEST(RobogenBuild, ReproducesRobogensFloatBuildOfEveryRecordedRobot) {
  const auto names = robots();
  ASSERT_EQ(names.size(), 95u) << "geom-precise.txt missing: run tools/robogen-record-geometry.sh";
  Deviations dev;
  Stats& geomPos = dev.geomPos;
  Stats& bodyPos = dev.bodyPos;
  Stats& geomAtt = dev.geomAtt;
  Stats& anchor = dev.anchor;
  Stats& violation = dev.violation;
  std::ostringstream table;
  table << std::setprecision(3);
  for (const auto& name : names) {
    double robotMax = 0;
    compareWithRecording(dataDir() / name, dev, robotMax);
    if (HasFatalFailure()) return;
    table << std::left << std::setw(22) << name << " max " << robotMax * 1e6 << " um\n";
  }
  std::cout << table.str();
  std::cout << "geom centre: max " << geomPos.max() * 1e6 << " um, p99 " << geomPos.p99() * 1e6 << " um over "
            << geomPos.v.size() << " geoms\n"
            << "ODE body centre: max " << bodyPos.max() * 1e6 << " um, p99 " << bodyPos.p99() * 1e6 << " um\n"
            << "geom attitude: max " << geomAtt.max() << " rad, p99 " << geomAtt.p99() << " rad\n"
            << "hinge anchors: max " << anchor.max() * 1e6 << " um over " << anchor.v.size()
            << " hinges; own anchor1-anchor2 gap max " << violation.max() * 1e6 << " um\n";
  // Measured (GCC 12, -O3, 95 robots, 2619 geoms, 402 hinges): every geom centre, every ODE body centre and
  // every hinge anchor bit-identical to RoboGen's (max deviation 0); attitudes within 1.5e-13 rad (p99
  // 1.6e-15: ODE's matrix-quaternion round trips); every hinge starts unviolated (anchor1-anchor2 gap
  // <= 2.8e-17 m), as in RoboGen. The tolerances leave room for a libm that rounds cos/sin/sqrt differently,
  // far below the 1 um of geom.txt and the up to 243 um RoboGen's poses are from ReCoLab's double build.
  // (With GCC 12's SLP vectorizer on for robogen_build.cpp the centres were off by up to 2.3e-8 m.)
  EXPECT_LT(geomPos.max(), 1e-12);
  EXPECT_LT(bodyPos.max(), 1e-12);
  EXPECT_LT(geomAtt.max(), 1e-11);
  EXPECT_LT(anchor.max(), 1e-12);
  EXPECT_LT(violation.max(), 1e-15);
}

// Three random robots of 28 and 29 parts (recolab-cli random --seed 96|229|247 --parts 2:30, written with
// convert --to robogen; tests/data/robogen-large), recorded from RoboGen. RoboGen's float build puts the
// ends of their long hinge chains 1.3-3.2 mm from the exact layout (part i is built at (200 i, 200 i, 200)
// m, where a float's ulp is 0.49 mm); the emulation is bit for bit RoboGen's there too, and from physics
// revision 10 the simulated robot is built on it (sim.partPlacement "robogen"), where revision 9 fell back
// to the exact layout beyond 1 mm ("robogen-1mm").
TEST(RobogenBuild, LargeRobotsAreBuiltAsRobogenBuildsThemBeyondAMillimetre) {
  const auto dir = std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / "robogen-large";
  int robots = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (!std::filesystem::exists(e.path() / "geom-precise.txt")) continue;
    ++robots;
    SCOPED_TRACE(e.path().filename().string());
    Deviations dev;
    double robotMax = 0;
    compareWithRecording(e.path(), dev, robotMax);
    if (HasFatalFailure()) return;
    EXPECT_LT(dev.geomPos.max(), 1e-12);
    EXPECT_LT(dev.bodyPos.max(), 1e-12);
    EXPECT_LT(dev.geomAtt.max(), 1e-11);
    EXPECT_LT(dev.anchor.max(), 1e-12);
    // Built on RoboGen's poses at revision 10, on the exact layout with revision 9's cap, and the two
    // differ by more than the cap somewhere.
    const robot::Robot robot = robot::loadRobot(e.path() / "robot.json");
    const sim::detail::RobotModel full =
        sim::detail::buildRobotModel(robot.body, sim::detail::PoseSource::RobogenFloat);
    const sim::detail::RobotModel capped =
        sim::detail::buildRobotModel(robot.body, sim::detail::PoseSource::RobogenFloatCapped);
    const sim::detail::RobotModel exact =
        sim::detail::buildRobotModel(robot.body, sim::detail::PoseSource::Assembly);
    EXPECT_TRUE(full.robogenFloat);
    EXPECT_FALSE(capped.robogenFloat);
    ASSERT_EQ(full.bodies.size(), exact.bodies.size());
    double farthest = 0;
    for (std::size_t i = 0; i < full.bodies.size(); ++i)
      farthest =
          std::max(farthest, (full.bodies[i].pose.translation() - exact.bodies[i].pose.translation()).norm());
    EXPECT_GT(farthest, 1e-3);
    EXPECT_LT(farthest, 5e-3);
  }
  EXPECT_EQ(robots, 3);
}

}  // namespace
}  // namespace recolab
