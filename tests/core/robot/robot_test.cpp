// SPDX-License-Identifier: GPL-3.0-or-later
// Robot files: ReCoLab JSON round trips, RoboGen import/export (both directions lossless), format detection
// and malformed files with the expected messages.

#include "recolab/robot/robot.hpp"

#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "recolab/body/robogen_build.hpp"
#include "support/fixtures.hpp"

namespace recolab::robot {
namespace {

// A small RoboGen robot written in RoboGen's format (neurons deliberately not in ReCoLab's order). The bar's
// parameters are in RoboGen's units: 4 cm long (normalised 0.25), untilted (0.5), rotation 0.
constexpr const char* kRobogen = R"({
 "id": 7,
 "body": {
  "part": [
   {"id": "Core", "type": "CoreComponent", "root": true, "orientation": 0},
   {"id": "Hip1", "type": "ActiveHinge", "root": false, "orientation": 1},
   {"id": "Leg1", "type": "FixedBrick", "root": false, "orientation": 0},
   {"id": "Hip2", "type": "ActiveHinge", "root": false, "orientation": 3},
   {"id": "Bar", "type": "ParametricJoint", "root": false, "orientation": 0,
    "evolvableParam": [{"paramValue": 0.04}, {"paramValue": 0.0}, {"paramValue": 0.0}]},
   {"id": "Eye", "type": "IrSensor", "root": false, "orientation": 0}
  ],
  "connection": [
   {"src": "Core", "dest": "Hip1", "srcSlot": 0, "destSlot": 0},
   {"src": "Hip1", "dest": "Leg1", "srcSlot": 1, "destSlot": 0},
   {"src": "Core", "dest": "Hip2", "srcSlot": 1, "destSlot": 0},
   {"src": "Core", "dest": "Bar", "srcSlot": 2, "destSlot": 0},
   {"src": "Bar", "dest": "Eye", "srcSlot": 1, "destSlot": 0}
  ]
 },
 "brain": {
  "neuron": [
   {"id": "Hip2-0", "layer": "output", "type": "oscillator", "bodyPartId": "Hip2", "ioId": 0,
    "phaseOffset": 0.35, "period": 1.0, "gain": 0.99},
   {"id": "Core-0", "layer": "input", "type": "simple", "bodyPartId": "Core", "ioId": 0, "gain": 1.0},
   {"id": "Core-1", "layer": "input", "type": "simple", "bodyPartId": "Core", "ioId": 1, "gain": 1.0},
   {"id": "Core-2", "layer": "input", "type": "simple", "bodyPartId": "Core", "ioId": 2, "gain": 1.0},
   {"id": "Core-3", "layer": "input", "type": "simple", "bodyPartId": "Core", "ioId": 3, "gain": 1.0},
   {"id": "Core-4", "layer": "input", "type": "simple", "bodyPartId": "Core", "ioId": 4, "gain": 1.0},
   {"id": "Core-5", "layer": "input", "type": "simple", "bodyPartId": "Core", "ioId": 5, "gain": 1.0},
   {"id": "Eye-0", "layer": "input", "type": "simple", "bodyPartId": "Eye", "ioId": 0, "gain": 1.0},
   {"id": "hid", "layer": "hidden", "type": "sigmoid", "bodyPartId": "Core", "ioId": 3, "bias": 0.1, "gain": 1.0},
   {"id": "Hip1-0", "layer": "output", "type": "sigmoid", "bodyPartId": "Hip1", "ioId": 0, "bias": -0.4, "gain": 1.0}
  ],
  "connection": [
   {"src": "Core-0", "dest": "Hip1-0", "weight": 0.5},
   {"src": "Eye-0", "dest": "hid", "weight": -1.25},
   {"src": "hid", "dest": "Hip1-0", "weight": 2.0},
   {"src": "Hip1-0", "dest": "Hip1-0", "weight": -0.75}
  ]
 }
})";

Robot fromRobogen(const std::string& text, const char* source = "rg.json") {
  const Json j = parseJson(text, source);
  return robotFromRobogenJson(JsonCursor(j, source));
}

std::string robogenError(const std::string& text) {
  try {
    fromRobogen(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// kRobogen with `from` replaced by `to` (exactly once).
std::string edited(const std::string& from, const std::string& to) {
  std::string s = kRobogen;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(Robot, JsonRoundTrip) {
  for (auto kind : {brain::BrainKind::Recurrent, brain::BrainKind::FeedForward}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      Rng rng(seed);
      RandomRobotConfig cfg;
      cfg.brain = kind;
      cfg.maxParts = 15;
      Robot r = randomRobot(rng, cfg);
      r.provenance = {seed, {seed + 1, 18446744073709551615ULL}, 3, {"node_insertion", "brain"}, "mutation"};
      EXPECT_FALSE(checkRobot(r, cfg.constraints).has_value());
      EXPECT_EQ(robotFromJson(JsonCursor(parseJson(toJson(r).dump()), "x")), r) << seed;
    }
  }
}

TEST(Robot, RandomRobotIsDeterministic) {
  Rng a(99), b(99), c(100);
  RandomRobotConfig cfg;
  EXPECT_EQ(randomRobot(a, cfg), randomRobot(b, cfg));
  Rng d(99);
  EXPECT_FALSE(randomRobot(c, cfg) == randomRobot(d, cfg));
}

TEST(Robot, RobogenImportMapsSlotsAndOrdersNeurons) {
  Robot r = fromRobogen(kRobogen);
  EXPECT_EQ(r.provenance.id, 7u);
  EXPECT_EQ(r.brain.kind, brain::BrainKind::Recurrent);
  const body::BodyNode& core = r.body.root;
  ASSERT_EQ(core.children.size(), 3u);
  // RoboGen core faces (planar): 0 = LEFT (-x) -> slot 2, 1 = RIGHT (+x) -> slot 0, 2 = FRONT (-y) -> slot 3
  // (3 = BACK (+y) -> slot 1).
  EXPECT_EQ(core.children[0].id, "Hip1");
  EXPECT_EQ(core.children[0].parentSlot, 2);
  EXPECT_EQ(core.children[0].orientation, 1);
  EXPECT_EQ(core.children[1].parentSlot, 0);
  EXPECT_EQ(core.children[2].id, "Bar");
  EXPECT_EQ(core.children[2].parentSlot, 3);
  // 4 cm in [2, 10] cm -> 0.25; 0 degrees in [-90, 90] -> 0.5.
  ASSERT_EQ(core.children[2].params.size(), 2u);
  EXPECT_NEAR(core.children[2].params[0], 0.25, test::kTight);
  EXPECT_NEAR(core.children[2].params[1], 0.5, test::kTight);
  EXPECT_EQ(core.children[0].children[0].id, "Leg1");
  EXPECT_FALSE(checkRobot(r, {}).has_value()) << checkRobot(r, {}).value_or("");
  // Canonical order: inputs (IMU, then the IR sensor), hidden, then outputs in pre-order (Hip2 on slot 0
  // first).
  std::vector<std::string> ids;
  for (const auto& n : r.brain.neurons) ids.push_back(n.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"Core-0", "Core-1", "Core-2", "Core-3", "Core-4", "Core-5",
                                           "Eye-0", "hid", "Hip2-0", "Hip1-0"}));
}

// Order-free summaries of a RoboGen file, to compare what a round trip keeps.
using PartKey = std::tuple<std::string, std::string, int, bool, std::vector<double>>;
using LinkKey = std::tuple<std::string, std::string, int, int>;
using NeuronKey = std::tuple<std::string, std::string, std::string, std::string, int>;
using WeightKey = std::tuple<std::string, std::string, double>;

template <class F>
auto collect(const Json& arr, F f) {
  std::set<decltype(f(arr[0]))> s;
  for (const auto& x : arr) s.insert(f(x));
  return s;
}

// RoboGen builds the parts in file order (body::Body::robogenPartOrder): the import keeps it; it is not part
// of the design (==) nor of ReCoLab's JSON.
TEST(Robot, RobogenImportKeepsTheFilesPartOrder) {
  // Bar before Hip2 in the file: not the pre-order (Core, Hip1, Leg1, Hip2, Bar, Eye)
  std::string text = kRobogen;
  const std::string bar =
      R"(   {"id": "Bar", "type": "ParametricJoint", "root": false, "orientation": 0,
    "evolvableParam": [{"paramValue": 0.04}, {"paramValue": 0.0}, {"paramValue": 0.0}]},
)";
  const auto at = text.find(bar);
  ASSERT_NE(at, std::string::npos);
  text.erase(at, bar.size());
  text.insert(text.find(R"(   {"id": "Hip1")"), bar);
  const Robot r = fromRobogen(text);
  EXPECT_EQ(r.body.robogenPartOrder,
            (std::vector<std::string>{"Core", "Bar", "Hip1", "Leg1", "Hip2", "Eye"}));
  const Robot plain = fromRobogen(kRobogen);
  EXPECT_EQ(plain.body.robogenPartOrder,
            (std::vector<std::string>{"Core", "Hip1", "Leg1", "Hip2", "Bar", "Eye"}));
  // A file whose parts are in pre-order needs no order of its own: it is what is built without one.
  Robot preordered = plain;
  preordered.body.robogenPartOrder.clear();
  const Robot again2 = fromRobogen(robot::toRobogenJson(preordered).dump());
  EXPECT_TRUE(again2.body.robogenPartOrder.empty());
  EXPECT_EQ(body::robogenPartOrder(again2.body), body::robogenPartOrder(preordered.body));
  EXPECT_EQ(r.body, plain.body);  // the same design
  // ReCoLab's JSON keeps the order while it lists the body's parts, and refuses one that does not.
  const Json j = body::toJson(r.body);
  const body::Body again = body::bodyFromJson(JsonCursor(j, "body"));
  EXPECT_EQ(again.robogenPartOrder, r.body.robogenPartOrder);
  EXPECT_EQ(again, r.body);
  EXPECT_FALSE(body::toJson(body::Body{}).contains("robogenPartOrder"));
  for (const Json& bad : {Json::array({"Core", "Bar", "Hip1", "Leg1", "Hip2"}),
                          Json::array({"Core", "Bar", "Hip1", "Leg1", "Hip2", "Hip2"}),
                          Json::array({"Core", "Bar", "Hip1", "Leg1", "Hip2", "Nose"}), Json("Core")}) {
    Json edited = j;
    edited["robogenPartOrder"] = bad;
    try {
      body::bodyFromJson(JsonCursor(edited, "robot.json"));
      ADD_FAILURE() << "accepted robogenPartOrder " << bad.dump();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("robogenPartOrder"), std::string::npos) << e.what();
    }
  }
  // An edited body (a part removed) no longer has RoboGen's order: written and exported in the pre-order.
  body::Body edited = r.body;
  edited.root.children.pop_back();
  EXPECT_FALSE(body::toJson(edited).contains("robogenPartOrder"));
  EXPECT_TRUE(body::Body{}.robogenPartOrder.empty());
}

TEST(Robot, RobogenToRecolabToRobogenKeepsEverything) {
  const Json original = parseJson(kRobogen);
  const Json back = toRobogenJson(fromRobogen(kRobogen));
  // Only RoboGen's own fields: its JSON reader refuses unknown ones.
  for (const auto& [key, value] : back.items())
    EXPECT_TRUE(key == "id" || key == "body" || key == "brain") << key;
  EXPECT_EQ(back["id"], 7);
  auto parts = [](const Json& p) {
    // Bar parameters in RoboGen's units (m, degrees), which pass through ReCoLab's normalised ones: equal
    // to 1e-9.
    std::vector<double> params;
    if (p.contains("evolvableParam"))
      for (const auto& v : p["evolvableParam"])
        params.push_back(std::round(v["paramValue"].get<double>() * 1e9));
    return PartKey{p["id"], p["type"], p["orientation"].get<int>(), p["root"].get<bool>(), params};
  };
  auto links = [](const Json& c) {
    return LinkKey{c["src"], c["dest"], c["srcSlot"].get<int>(), c["destSlot"].get<int>()};
  };
  auto neurons = [](const Json& n) {
    return NeuronKey{n["id"], n["layer"], n["type"], n.value("bodyPartId", ""), n.value("ioId", 0)};
  };
  auto weights = [](const Json& c) { return WeightKey{c["src"], c["dest"], c["weight"].get<double>()}; };
  EXPECT_EQ(collect(back["body"]["part"], parts), collect(original["body"]["part"], parts));
  EXPECT_EQ(collect(back["body"]["connection"], links), collect(original["body"]["connection"], links));
  EXPECT_EQ(collect(back["brain"]["neuron"], neurons), collect(original["brain"]["neuron"], neurons));
  EXPECT_EQ(collect(back["brain"]["connection"], weights), collect(original["brain"]["connection"], weights));
  // Oscillator parameters survive too.
  for (const auto& n : back["brain"]["neuron"]) {
    if (n["id"] == "Hip2-0") {
      EXPECT_EQ(n["phaseOffset"].get<double>(), 0.35);
      EXPECT_EQ(n["gain"].get<double>(), 0.99);
    }
  }
}

// A RoboGen file carries the body and the brain but none of ReCoLab's own data (name, brain kind,
// provenance beyond the id), and RoboGen ties every hidden neuron to a part: a round trip keeps the body (bar
// parameters to rounding, as they pass through metres and degrees) and the brain's neurons and weights, and
// gives a recurrent brain whose free hidden neurons sit on the core.
TEST(Robot, RecolabToRobogenToRecolabKeepsWhatRobogenCarries) {
  for (auto kind : {brain::BrainKind::Recurrent, brain::BrainKind::FeedForward}) {
    for (std::uint64_t seed = 1; seed <= 25; ++seed) {
      Rng rng(seed);
      RandomRobotConfig cfg;
      cfg.brain = kind;
      cfg.maxParts = 15;
      Robot r = randomRobot(rng, cfg);
      r.name = "robot " + std::to_string(seed);
      r.provenance.id = seed;
      const Json rg = toRobogenJson(r);
      ASSERT_TRUE(isRobogenJson(rg));
      EXPECT_FALSE(rg.contains("recolab"));
      Robot back = robotFromRobogenJson(JsonCursor(parseJson(rg.dump()), "x"));

      Robot expected = r;
      expected.name = Robot{}.name;
      expected.provenance = Provenance{};
      expected.provenance.id = seed;
      expected.provenance.origin = "robogen";
      expected.brain.kind = brain::BrainKind::Recurrent;
      for (auto& n : expected.brain.neurons)
        if (n.layer == brain::Layer::Hidden && n.bodyPartId.empty()) n.bodyPartId = r.body.root.id;
      // Bar parameters: equal to rounding; then compare everything else exactly.
      const auto want = body::preorder(expected.body), got = body::preorder(back.body);
      ASSERT_EQ(want.size(), got.size()) << seed;
      for (std::size_t i = 0; i < want.size(); ++i) {
        ASSERT_EQ(want[i]->params.size(), got[i]->params.size()) << seed << " " << want[i]->id;
        for (std::size_t k = 0; k < want[i]->params.size(); ++k)
          EXPECT_NEAR(want[i]->params[k], got[i]->params[k], test::kTight) << seed << " " << want[i]->id;
        const_cast<body::BodyNode*>(want[i])->params = got[i]->params;
      }
      EXPECT_EQ(back, expected) << seed;
    }
  }
}

TEST(Robot, MalformedRobogenFiles) {
  EXPECT_EQ(robogenError(edited(R"("src": "Bar", "dest": "Eye")", R"("src": "Bar", "dest": "Nose")")),
            "rg.json: /body/connection/4/dest: no part 'Nose' (dangling connection)");
  EXPECT_EQ(robogenError(edited(R"("src": "Core", "dest": "Hip1", "srcSlot": 0)",
                                R"("src": "Leg1", "dest": "Hip1", "srcSlot": 1)")),
            "rg.json: /body/part/1: part 'Hip1' is not connected to the core (missing connection or cycle)");
  EXPECT_EQ(robogenError(edited(R"("src": "Bar", "dest": "Eye", "srcSlot": 1)",
                                R"("src": "Bar", "dest": "Core", "srcSlot": 1)")),
            "rg.json: /body/connection/4/dest: the core 'Core' cannot be a child (cycle)");
  EXPECT_EQ(robogenError(edited(R"("src": "Core", "dest": "Bar", "srcSlot": 2)",
                                R"("src": "Hip1", "dest": "Hip2", "srcSlot": 1)")),
            "rg.json: /body/connection/3/dest: part 'Hip2' has two parents (cycle or duplicate connection)");
  EXPECT_EQ(
      robogenError(edited(R"("src": "Core", "dest": "Bar", "srcSlot": 2)",
                          R"("src": "Core", "dest": "Bar", "srcSlot": 4)")),
      "rg.json: /body/connection/3/srcSlot: core slot 4 out of range (RoboGen's planar core has faces 0-3)");
  EXPECT_EQ(
      robogenError(edited(R"("src": "Core", "dest": "Bar", "srcSlot": 2)",
                          R"("src": "Core", "dest": "Bar", "srcSlot": 9)")),
      "rg.json: /body/connection/3/srcSlot: core slot 9 out of range (RoboGen's planar core has faces 0-3)");
  EXPECT_EQ(robogenError(edited(R"("src": "Core", "dest": "Bar", "srcSlot": 2)",
                                R"("src": "Core", "dest": "Bar", "srcSlot": 1)")),
            "rg.json: /body/connection/3/srcSlot: slot 1 of 'Core' is already taken by 'Hip2'");
  EXPECT_EQ(robogenError(edited(R"("src": "Hip1", "dest": "Leg1", "srcSlot": 1)",
                                R"("src": "Hip1", "dest": "Leg1", "srcSlot": 0)")),
            "rg.json: /body/connection/1/srcSlot: ActiveHinge slot 0 out of range (its child slot is 1)");
  EXPECT_EQ(
      robogenError(edited(R"("id": "Leg1", "type": "FixedBrick")", R"("id": "Leg1", "type": "ActiveWheel")")),
      "rg.json: /body/part/2: missing field 'evolvableParam' (ActiveWheel has 1 parameter: its radius in m)");
  EXPECT_EQ(
      robogenError(edited(R"("id": "Leg1", "type": "FixedBrick")", R"("id": "Leg1", "type": "TouchSensor")")),
      "rg.json: /body/part/2/type: unknown or unsupported RoboGen part type 'TouchSensor'");
  EXPECT_EQ(
      robogenError(edited(R"("id": "Leg1", "type": "FixedBrick")", R"("id": "Hip1", "type": "FixedBrick")")),
      "rg.json: /body/part/2/id: duplicate part id 'Hip1'");
  EXPECT_EQ(robogenError(edited(R"("id": "Leg1", "type": "FixedBrick", "root": false)",
                                R"("id": "Leg1", "type": "CoreComponent", "root": false)")),
            "rg.json: /body/part/2/type: second core 'Leg1': a body has exactly one core");
  // Bar parameters are in RoboGen's units: a 25 cm bar (the old normalised 0.25 misread) or a tilt beyond
  // 90 degrees is out of RoboGen's range; the rotation must be 0 (planar); all three are needed.
  EXPECT_EQ(
      robogenError(edited(R"({"paramValue": 0.04})", R"({"paramValue": 0.25})")),
      "rg.json: /body/part/4/evolvableParam/0/paramValue: bar length must be in [0.02, 0.1] m, got 0.25");
  EXPECT_EQ(
      robogenError(edited(R"({"paramValue": 0.04}, {"paramValue": 0.0})",
                          R"({"paramValue": 0.04}, {"paramValue": 95.0})")),
      "rg.json: /body/part/4/evolvableParam/1/paramValue: bar tilt must be in [-90, 90] degrees, got 95");
  EXPECT_EQ(
      robogenError(edited(R"({"paramValue": 0.0}, {"paramValue": 0.0}]})",
                          R"({"paramValue": 0.0}, {"paramValue": 30.0}]})")),
      "rg.json: /body/part/4/evolvableParam/2/paramValue: bar rotation must be 0 degrees (RoboGen's planar "
      "build), got 30.000000");
  EXPECT_EQ(
      robogenError(edited(R"(, {"paramValue": 0.0}, {"paramValue": 0.0}]})", R"(]})")),
      "rg.json: /body/part/4/evolvableParam: ParametricJoint takes 3 evolvable parameters, got 1 (length "
      "in m, tilt in degrees, rotation in degrees)");
  // RoboGen's required fields.
  EXPECT_EQ(robogenError(edited(R"("src": "Core", "dest": "Hip1", "srcSlot": 0, "destSlot": 0)",
                                R"("src": "Core", "dest": "Hip1", "srcSlot": 0)")),
            "rg.json: /body/connection/0: missing field 'destSlot'");
  EXPECT_EQ(robogenError(edited(R"("src": "Core", "dest": "Hip1", "srcSlot": 0, "destSlot": 0)",
                                R"("src": "Core", "dest": "Hip1", "srcSlot": 0, "destSlot": 1)")),
            "rg.json: /body/connection/0/destSlot: a part hangs from its slot 0, got destSlot 1");
  EXPECT_EQ(robogenError(edited(R"("orientation": 3)", R"("orientation": "left")")),
            "rg.json: /body/part/3/orientation: expected an integer, got string");
  EXPECT_EQ(robogenError(edited(R"({"src": "hid", "dest": "Hip1-0", "weight": 2.0})",
                                R"({"src": "ghost", "dest": "Hip1-0", "weight": 2.0})")),
            "rg.json: /brain/connection/2/src: no neuron 'ghost' (dangling connection)");
  EXPECT_EQ(
      robogenError(edited(R"("type": "sigmoid", "bodyPartId": "Hip1")",
                          R"("type": "ctrnn_sigmoid", "bodyPartId": "Hip1")")),
      "rg.json: /brain/neuron/9/type: CTRNN neurons are not supported (only simple, sigmoid, oscillator)");
}

TEST(Robot, LoadDetectsTheFormatAndReportsFileErrors) {
  const auto dir = test::scratchDir("robot-load");
  writeTextFile(dir / "rg.json", kRobogen);
  Robot fromRg = loadRobot(dir / "rg.json");
  saveRobot(dir / "ours.json", fromRg);
  EXPECT_EQ(loadRobot(dir / "ours.json"), fromRg);
  // A RoboGen file has no name: the file stem is the name.
  EXPECT_EQ(fromRg.name, "rg");
  saveRobogenRobot(dir / "again.json", fromRg);
  Robot again = loadRobot(dir / "again.json");
  EXPECT_EQ(again.name, "again");
  again.name = fromRg.name;
  EXPECT_EQ(again.body.root.children.size(), fromRg.body.root.children.size());
  EXPECT_EQ(again.brain, fromRg.brain);
  EXPECT_EQ(body::toJson(again.body).dump(), body::toJson(fromRg.body).dump());
  // Truncated file: FILE:LINE:COL.
  std::string text = toJson(fromRg).dump(2);
  writeTextFile(dir / "cut.json", text.substr(0, text.size() / 2));
  try {
    loadRobot(dir / "cut.json");
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind((dir / "cut.json").string() + ":", 0), 0u) << what;
    // "FILE:LINE:COL: syntax error ..." with a line inside the file.
    const std::string rest = what.substr((dir / "cut.json").string().size() + 1);
    EXPECT_GT(std::stoi(rest), 1) << what;
    EXPECT_NE(what.find("syntax error"), std::string::npos) << what;
  }
  // Wrong format tag and wrong types name the field.
  Json j = toJson(fromRg);
  j["format"] = "something-else";
  writeJsonFile(dir / "fmt.json", j);
  EXPECT_THROW(loadRobot(dir / "fmt.json"), FieldError);
  j = toJson(fromRg);
  j["body"]["children"][0]["type"] = 3;
  writeJsonFile(dir / "type.json", j);
  try {
    loadRobot(dir / "type.json");
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.path(), "/body/children/0/type");
    EXPECT_EQ(e.reason(), "expected a string, got number");
  }
  EXPECT_THROW(loadRobot(dir / "missing.json"), Error);
}

TEST(Robot, ShippedExamplesAreValid) {
  const auto dir = test::sourceDir() / "examples";
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    const Robot r = loadRobot(e.path());
    EXPECT_FALSE(checkRobot(r, {}).has_value()) << e.path() << ": " << checkRobot(r, {}).value_or("");
    ++count;
  }
  EXPECT_GE(count, 4);
  // The RoboGen spider is the same robot as the ReCoLab one.
  const Robot spider = loadRobot(dir / "spider.json");
  const Robot rg = loadRobot(dir / "spider.robogen.json");
  EXPECT_EQ(rg.body, spider.body);
  EXPECT_EQ(rg.brain, spider.brain);
  EXPECT_EQ(rg.name, "spider");  // the file stem, since plain RoboGen files have no name
  const Robot walker = loadRobot(dir / "walker17.json");
  EXPECT_EQ(body::stats(walker.body).parts, 17);
  EXPECT_EQ(body::stats(walker.body).motors, 8);
}

TEST(Robot, CheckRobotReportsBrainBodyMismatch) {
  Robot r = fromRobogen(kRobogen);
  r.body.root.children.pop_back();  // drop the bar and its IR sensor: the brain still has Eye-0
  EXPECT_EQ(checkRobot(r, {}), "brain: brain has 7 inputs but the body has 6");
  body::BodyConstraints lim;
  lim.maxMotors = 1;
  EXPECT_EQ(checkRobot(fromRobogen(kRobogen), lim), "body: too many motors: 2 > 1");
}

}  // namespace
}  // namespace recolab::robot
