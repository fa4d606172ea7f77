// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's own robot files (tests/data/robogen/*/robot.json, written for and simulated by RoboGen):
// import then export gives the file back, and an export holds nothing RoboGen's reader would refuse.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include "recolab/common/json.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::robot {
namespace {

namespace fs = std::filesystem;

// Both recorded sets: tests/data/robogen and tests/data/robogen-parts (wheels, whegs, rotators, IMU-less
// core).
std::vector<fs::path> robogenFiles() {
  std::vector<fs::path> out;
  for (const char* set : {"robogen", "robogen-parts"}) {
    const fs::path dir = fs::path(RECOLAB_TEST_DATA_DIR) / "data" / set;
    for (const auto& e : fs::directory_iterator(dir)) {
      const fs::path f = e.path() / "robot.json";
      if (e.is_directory() && fs::exists(f)) out.push_back(f);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// RoboGen stores float32; ReCoLab keeps bar parameters normalised, so a tilt comes back within 1e-5°.
constexpr double kFloatSlack = 1e-4;

void expectSameFields(const Json& a, const Json& b, const std::string& where) {
  ASSERT_TRUE(a.is_object() && b.is_object()) << where;
  for (const auto& [k, v] : a.items()) {
    ASSERT_TRUE(b.contains(k)) << where << ": '" << k << "' lost";
    if (v.is_number() && b[k].is_number()) {
      EXPECT_NEAR(v.get<double>(), b[k].get<double>(), kFloatSlack) << where << "/" << k;
    } else if (!v.is_array() && !v.is_object()) {
      EXPECT_EQ(v, b[k]) << where << "/" << k;
    }
  }
}

TEST(RobogenFiles, ThereAreEnoughRecordedRobots) {
  EXPECT_GE(robogenFiles().size(), 30u);
}

TEST(RobogenFiles, ImportThenExportGivesTheFileBack) {
  for (const fs::path& f : robogenFiles()) {
    SCOPED_TRACE(f.string());
    const Json original = readJsonFile(f);
    const Json back = toRobogenJson(loadRobot(f));
    EXPECT_EQ(original.at("id"), back.at("id"));
    // Parts by id: type, root, orientation and every parameter in RoboGen's units.
    std::map<std::string, Json> parts;
    for (const auto& p : back["body"]["part"]) parts[p["id"].get<std::string>()] = p;
    ASSERT_EQ(parts.size(), original["body"]["part"].size());
    for (const auto& p : original["body"]["part"]) {
      const std::string id = p["id"].get<std::string>();
      ASSERT_TRUE(parts.count(id)) << id;
      const Json& q = parts[id];
      EXPECT_EQ(p["type"], q["type"]) << id;
      EXPECT_EQ(p["root"], q["root"]) << id;
      EXPECT_EQ(p["orientation"], q["orientation"]) << id;
      const std::size_t np = p.contains("evolvableParam") ? p["evolvableParam"].size() : 0;
      const std::size_t nq = q.contains("evolvableParam") ? q["evolvableParam"].size() : 0;
      ASSERT_EQ(np, nq) << id;
      for (std::size_t i = 0; i < np; ++i)
        EXPECT_NEAR(p["evolvableParam"][i]["paramValue"].get<double>(),
                    q["evolvableParam"][i]["paramValue"].get<double>(), kFloatSlack)
            << id << " parameter " << i;
    }
    // Connections as a set.
    using Edge = std::tuple<std::string, std::string, int, int>;
    auto edges = [](const Json& r) {
      std::set<Edge> s;
      if (r["body"].contains("connection"))
        for (const auto& c : r["body"]["connection"])
          s.insert({c["src"], c["dest"], c["srcSlot"].get<int>(), c["destSlot"].get<int>()});
      return s;
    };
    EXPECT_EQ(edges(original), edges(back));
    // Neurons by id, with the fields that matter for their type; brain connections as a weighted set.
    std::map<std::string, Json> neurons;
    for (const auto& n : back["brain"]["neuron"]) neurons[n["id"].get<std::string>()] = n;
    ASSERT_EQ(neurons.size(), original["brain"]["neuron"].size());
    for (const auto& n : original["brain"]["neuron"]) {
      const std::string id = n["id"].get<std::string>();
      ASSERT_TRUE(neurons.count(id)) << id;
      expectSameFields(n, neurons[id], "neuron " + id);
    }
    std::map<std::pair<std::string, std::string>, double> wa, wb;
    for (const auto& c : original["brain"].value("connection", Json::array()))
      wa[{c["src"], c["dest"]}] = c["weight"];
    for (const auto& c : back["brain"].value("connection", Json::array()))
      wb[{c["src"], c["dest"]}] = c["weight"];
    ASSERT_EQ(wa.size(), wb.size());
    for (const auto& [k, w] : wa) {
      ASSERT_TRUE(wb.count(k)) << k.first << " -> " << k.second;
      EXPECT_NEAR(w, wb[k], kFloatSlack) << k.first << " -> " << k.second;
    }
  }
}

// RoboGen's JSON reader refuses any field its protobuf message does not have (src/robogen.proto).
TEST(RobogenFiles, ExportWritesOnlyRobogensFields) {
  const std::set<std::string> robotFields{"id", "body", "brain"};
  const std::set<std::string> partFields{"id", "type", "root", "orientation", "evolvableParam"};
  const std::set<std::string> connectionFields{"src", "dest", "srcSlot", "destSlot"};
  const std::set<std::string> neuronFields{"id",   "layer", "type",   "bias", "bodyPartId",
                                           "ioId", "tau",   "period", "gain", "phaseOffset"};
  auto only = [](const Json& o, const std::set<std::string>& allowed, const std::string& what) {
    for (const auto& [k, v] : o.items()) EXPECT_TRUE(allowed.count(k)) << what << " has field '" << k << "'";
  };
  for (const fs::path& f : robogenFiles()) {
    SCOPED_TRACE(f.string());
    const Json out = toRobogenJson(loadRobot(f));
    only(out, robotFields, "robot");
    for (const auto& p : out["body"]["part"]) only(p, partFields, "part");
    for (const auto& c : out["body"]["connection"]) only(c, connectionFields, "connection");
    for (const auto& n : out["brain"]["neuron"]) {
      only(n, neuronFields, "neuron");
      EXPECT_TRUE(n.contains("bodyPartId")) << "RoboGen needs every neuron's body part";
    }
  }
}

}  // namespace
}  // namespace recolab::robot
