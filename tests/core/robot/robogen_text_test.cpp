// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's text robot format: conversion to RoboGen's JSON message (checked against facts read off
// RoboGen's example files in tests/data/robogen-text), loading through loadRobot, and malformed files with
// the line number in the message.

#include "recolab/robot/robogen_text.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "support/fixtures.hpp"

namespace recolab::robot {
namespace {

std::filesystem::path dataFile(const char* name) {
  return std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / "robogen-text" / name;
}

Json convert(const char* name) {
  return robogenTextToJson(readTextFile(dataFile(name)), name).message;
}

// What the RoboGen JSON importer makes of the converted message (the .txt path must give the same robot).
Robot viaJson(const char* name) {
  Robot r = robotFromRobogenJson(JsonCursor(convert(name), name));
  r.name = std::filesystem::path(name).stem().string();
  return r;
}

const Json& partById(const Json& m, const std::string& id) {
  for (const auto& p : m["body"]["part"])
    if (p["id"] == id) return p;
  ADD_FAILURE() << "no part " << id;
  static const Json none;
  return none;
}

// The connection hanging `dest` below its parent.
const Json& linkTo(const Json& m, const std::string& dest) {
  for (const auto& c : m["body"]["connection"])
    if (c["dest"] == dest) return c;
  ADD_FAILURE() << "no connection to " << dest;
  static const Json none;
  return none;
}

const Json* weight(const Json& m, const std::string& src, const std::string& dest) {
  if (!m["brain"].contains("connection")) return nullptr;
  for (const auto& c : m["brain"]["connection"])
    if (c["src"] == src && c["dest"] == dest) return &c["weight"];
  return nullptr;
}

std::vector<std::string> ids(const Json& arr) {
  std::vector<std::string> out;
  for (const auto& x : arr) out.push_back(x["id"].get<std::string>());
  return out;
}

const body::BodyNode* findNode(const body::BodyNode& n, const std::string& id) {
  if (n.id == id) return &n;
  for (const auto& c : n.children)
    if (const auto* f = findNode(c, id)) return f;
  return nullptr;
}

const brain::Neuron* findNeuron(const brain::BrainGenome& b, const std::string& id) {
  for (const auto& n : b.neurons)
    if (n.id == id) return &n;
  return nullptr;
}

::testing::AssertionResult startsWith(const std::string& s, const std::string& prefix) {
  if (s.rfind(prefix, 0) == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << s << "' does not start with '" << prefix << "'";
}

std::string textError(const std::string& text) {
  try {
    robotFromRobogenText(text, "bad.txt");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(RobogenText, StarfishOscillatorsBodyAndBrain) {
  const Json m = convert("starfishOscillators.txt");
  EXPECT_EQ(m["id"], 1);
  const Json& parts = m["body"]["part"];
  ASSERT_EQ(parts.size(), 17u);
  // Depth first by slot, as RoboGen serialises the tree.
  EXPECT_EQ(ids(parts),
            (std::vector<std::string>{"Core", "Hip1", "UpperLeg1", "Knee1", "LowerLeg1", "Hip2", "UpperLeg2",
                                      "Knee2", "LowerLeg2", "Hip3", "UpperLeg3", "Knee3", "LowerLeg3", "Hip4",
                                      "UpperLeg4", "Knee4", "LowerLeg4"}));
  EXPECT_EQ(parts[0]["type"], "CoreComponent");
  EXPECT_EQ(parts[0]["root"], true);
  EXPECT_EQ(parts[1]["root"], false);
  EXPECT_EQ(partById(m, "Hip1")["type"], "ActiveHinge");
  EXPECT_EQ(partById(m, "UpperLeg3")["type"], "FixedBrick");
  EXPECT_FALSE(partById(m, "Hip1").contains("evolvableParam"));
  // Orientations as written: Hip1 1, UpperLeg1 1, Hip2 3, Hip3 0, Knee2 0.
  EXPECT_EQ(partById(m, "Hip1")["orientation"], 1);
  EXPECT_EQ(partById(m, "UpperLeg1")["orientation"], 1);
  EXPECT_EQ(partById(m, "Hip2")["orientation"], 3);
  EXPECT_EQ(partById(m, "Hip3")["orientation"], 0);
  EXPECT_EQ(partById(m, "Knee2")["orientation"], 0);
  // Parents and slots: the core's slots are its faces 0..3; other parts' slot i is face i+1.
  ASSERT_EQ(m["body"]["connection"].size(), 16u);
  for (int leg = 1; leg <= 4; ++leg) {
    const std::string n = std::to_string(leg);
    EXPECT_EQ(linkTo(m, "Hip" + n),
              (Json{{"src", "Core"}, {"srcSlot", leg - 1}, {"dest", "Hip" + n}, {"destSlot", 0}}));
    EXPECT_EQ(linkTo(m, "UpperLeg" + n)["src"], "Hip" + n);
    EXPECT_EQ(linkTo(m, "UpperLeg" + n)["srcSlot"], 1);
    EXPECT_EQ(linkTo(m, "Knee" + n)["src"], "UpperLeg" + n);
    EXPECT_EQ(linkTo(m, "Knee" + n)["srcSlot"], 1);
    EXPECT_EQ(linkTo(m, "LowerLeg" + n)["src"], "Knee" + n);
  }
  // Neurons: the core's 6 IMU inputs and one output per active hinge, sorted by part id then io id.
  const Json& neurons = m["brain"]["neuron"];
  EXPECT_EQ(ids(neurons), (std::vector<std::string>{"Core-0", "Core-1", "Core-2", "Core-3", "Core-4",
                                                    "Core-5", "Hip1-0", "Hip2-0", "Hip3-0", "Hip4-0",
                                                    "Knee1-0", "Knee2-0", "Knee3-0", "Knee4-0"}));
  EXPECT_EQ(neurons[3], (Json{{"id", "Core-3"},
                              {"layer", "input"},
                              {"type", "simple"},
                              {"bodyPartId", "Core"},
                              {"ioId", 3},
                              {"gain", 1.0}}));
  // "Knee3 0 Oscillator 2 0 1": period 2, phase offset 0, gain 1.
  EXPECT_EQ(neurons[12], (Json{{"id", "Knee3-0"},
                               {"layer", "output"},
                               {"type", "oscillator"},
                               {"bodyPartId", "Knee3"},
                               {"ioId", 0},
                               {"period", 2.0},
                               {"phaseOffset", 0.0},
                               {"gain", 1.0}}));
  // Every output is an oscillator, and oscillators take no connections: nothing is left.
  EXPECT_FALSE(m["brain"].contains("connection"));
}

TEST(RobogenText, StarfishOscillatorsLoads) {
  const Robot r = loadRobot(dataFile("starfishOscillators.txt"));
  EXPECT_EQ(r.name, "starfishOscillators");
  EXPECT_EQ(r.provenance.origin, "robogen");
  EXPECT_EQ(r.body.root.type, body::PartType::Core);
  EXPECT_EQ(r, viaJson("starfishOscillators.txt"));
  ASSERT_EQ(r.body.root.children.size(), 4u);
  // The four hips on the core's four faces (how faces map to ReCoLab slots is the JSON importer's business).
  std::set<int> slots;
  for (const auto& c : r.body.root.children) {
    EXPECT_EQ(c.type, body::PartType::ActiveHinge);
    slots.insert(c.parentSlot);
  }
  EXPECT_EQ(slots.size(), 4u);
  const body::BodyNode* hip1 = findNode(r.body.root, "Hip1");
  ASSERT_NE(hip1, nullptr);
  EXPECT_EQ(hip1->orientation, 1);
  EXPECT_EQ(findNode(r.body.root, "Hip2")->orientation, 3);
  ASSERT_EQ(hip1->children.size(), 1u);
  EXPECT_EQ(hip1->children[0].id, "UpperLeg1");
  EXPECT_EQ(hip1->children[0].type, body::PartType::FixedBrick);
  EXPECT_EQ(hip1->children[0].children[0].children[0].id, "LowerLeg1");
  EXPECT_EQ(r.brain.neurons.size(), 14u);
  const brain::Neuron* knee1 = findNeuron(r.brain, "Knee1-0");
  ASSERT_NE(knee1, nullptr);
  EXPECT_EQ(knee1->type, brain::NeuronType::Oscillator);
  EXPECT_EQ(knee1->period, 2.0);
  EXPECT_EQ(knee1->phaseOffset, 0.0);
  EXPECT_EQ(knee1->gain, 1.0);
  EXPECT_TRUE(r.brain.connections.empty());
  EXPECT_FALSE(checkRobot(r, {}).has_value()) << checkRobot(r, {}).value_or("");
}

TEST(RobogenText, ParametricJointParameters) {
  // "0 ParametricJoint Hip1 2 0.05 -60 0": length 0.05 m in [0.02, 0.1], tilt -60 in [-90, 90], rotation 0.
  const Json m = convert("myRobot1.txt");
  ASSERT_EQ(m["body"]["part"].size(), 2u);
  const Json& joint = partById(m, "Hip1");
  EXPECT_EQ(joint["type"], "ParametricJoint");
  EXPECT_EQ(joint["orientation"], 2);
  // In RoboGen units, as RoboGen's message carries them.
  const Json& ev = joint["evolvableParam"];
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_NEAR(ev[0]["paramValue"].get<double>(), 0.05, test::kTight);
  EXPECT_NEAR(ev[1]["paramValue"].get<double>(), -60.0, test::kTight);
  EXPECT_EQ(ev[2]["paramValue"].get<double>(), 0.0);
  EXPECT_EQ(linkTo(m, "Hip1"), (Json{{"src", "Core"}, {"srcSlot", 0}, {"dest", "Hip1"}, {"destSlot", 0}}));
  // Only the core's IMU inputs, and no non-input neuron to connect to.
  EXPECT_EQ(m["brain"]["neuron"].size(), 6u);
  EXPECT_FALSE(m["brain"].contains("connection"));

  const Robot r = loadRobot(dataFile("myRobot1.txt"));
  EXPECT_EQ(r, viaJson("myRobot1.txt"));
  ASSERT_EQ(r.body.root.children.size(), 1u);
  EXPECT_EQ(r.body.root.children[0].type, body::PartType::ParametricJoint);
  EXPECT_EQ(r.body.root.children[0].orientation, 2);
  EXPECT_EQ(r.body.root.children[0].params.size(), 2u);
}

TEST(RobogenText, CartWheelsSensorsAndBiases) {
  const Json m = convert("cart.txt");
  const Json& parts = m["body"]["part"];
  ASSERT_EQ(parts.size(), 17u);
  EXPECT_EQ(parts[0]["type"], "CoreComponentNoIMU");
  EXPECT_EQ(partById(m, "RightWheel")["type"], "ActiveWheel");
  EXPECT_EQ(partById(m, "PassiveWheelLeft")["type"], "PassiveWheel");
  EXPECT_EQ(partById(m, "DistanceRear")["type"], "IrSensor");
  EXPECT_EQ(partById(m, "DistanceRear")["orientation"], 1);
  // Radius 0.04 m in [0.03, 0.08].
  EXPECT_NEAR(partById(m, "LeftWheel")["evolvableParam"][0]["paramValue"].get<double>(), 0.04, test::kTight);
  EXPECT_NEAR(partById(m, "SensorJointRight")["evolvableParam"][1]["paramValue"].get<double>(), 45.0,
              test::kTight);
  // Tail2's children are written slot 1, 2, 0 but serialised by slot.
  std::vector<std::string> tail2;
  for (const auto& c : m["body"]["connection"])
    if (c["src"] == "Tail2") tail2.push_back(c["dest"].get<std::string>() + "@" + c["srcSlot"].dump());
  EXPECT_EQ(tail2, (std::vector<std::string>{"DistanceRear@1", "PassiveWheelLeft@2", "PassiveWheelRight@3"}));
  EXPECT_EQ(linkTo(m, "Tail1")["src"], "Core");
  EXPECT_EQ(linkTo(m, "Tail1")["srcSlot"], 1);
  EXPECT_EQ(linkTo(m, "SensorJointLeft")["src"], "HeadLeft");
  // No IMU: one input per IR sensor, one output per active wheel.
  EXPECT_EQ(ids(m["brain"]["neuron"]),
            (std::vector<std::string>{"DistanceLeft-0", "DistanceMiddle-0", "DistanceRear-0",
                                      "DistanceRight-0", "LeftWheel-0", "RightWheel-0"}));
  // "LeftWheel 0 100": a bare number is a sigmoid bias.
  EXPECT_EQ(m["brain"]["neuron"][4]["type"], "sigmoid");
  EXPECT_EQ(m["brain"]["neuron"][4]["bias"], 100.0);
  EXPECT_EQ(m["brain"]["neuron"][5]["bias"], -100.0);
  // RoboGen's full zero-weight network: every neuron into each of the 2 outputs.
  EXPECT_EQ(m["brain"]["connection"].size(), 12u);
  ASSERT_NE(weight(m, "LeftWheel-0", "LeftWheel-0"), nullptr);
  EXPECT_EQ(*weight(m, "DistanceRear-0", "RightWheel-0"), 0.0);
  EXPECT_EQ(weight(m, "LeftWheel-0", "DistanceRear-0"), nullptr);

  // It loads: an IMU-less core, two active wheels of radius 0.04 m and two passive ones, four IR sensors.
  const robot::Robot cart = loadRobot(dataFile("cart.txt"));
  EXPECT_EQ(cart.body.root.type, body::PartType::CoreNoImu);
  const body::IoLayout io = body::ioLayout(cart.body);
  EXPECT_EQ(io.inputs.size(), 4u);
  ASSERT_EQ(io.outputs.size(), 2u);
  EXPECT_EQ(io.outputs[0].partType, body::PartType::ActiveWheel);
}

// Hidden neurons, weights and every kind of parameter line, with one-letter part codes and CRLF endings.
constexpr const char* kBrainy =
    "0 E Core 0\r\n"
    "\t0 I Hip1 1\r\n"
    "\t\t0 F Leg 0\r\n"
    "\t\t\t1 L Eye 0\r\n"
    "\t1 ActiveHinge Hip2 3\r\n"
    "\r\n"
    "Core sigmoid\r\n"
    "\r\n"
    "Core 2 Hip1 0 0.5\r\n"
    "Hip1 0 Hip1 0 0.25\r\n"
    "Eye 0 Core 6 2\r\n"
    "Core 6 Hip2 0 -1.5\r\n"
    "\r\n"
    "Hip1 0 0.3\r\n"
    "Core 6 Sigmoid -0.2\r\n"
    "Hip2 0 oscillator 1.5 0.25 0.8\r\n";

TEST(RobogenText, HiddenNeuronsWeightsAndParams) {
  const RobogenTextRobot t = robogenTextToJson(kBrainy, "brainy.txt");
  const Json& m = t.message;
  EXPECT_EQ(partById(m, "Eye")["type"], "LightSensor");
  EXPECT_EQ(linkTo(m, "Eye")["srcSlot"], 2);
  // 6 IMU + 1 light sensor inputs, the hidden neuron (the core's next io id, 6), 2 hinge outputs.
  EXPECT_EQ(ids(m["brain"]["neuron"]),
            (std::vector<std::string>{"Core-0", "Core-1", "Core-2", "Core-3", "Core-4", "Core-5", "Core-6",
                                      "Eye-0", "Hip1-0", "Hip2-0"}));
  const Json& hidden = m["brain"]["neuron"][6];
  EXPECT_EQ(hidden["layer"], "hidden");
  EXPECT_EQ(hidden["bodyPartId"], "Core");
  EXPECT_EQ(hidden["ioId"], 6);
  EXPECT_EQ(hidden["bias"], -0.2);
  EXPECT_EQ(t.lineOf.at("/brain/neuron/6"), 15);
  EXPECT_EQ(m["brain"]["neuron"][8]["bias"], 0.3);
  // The oscillator lost its incoming connections, including the weight set for it.
  EXPECT_EQ(m["brain"]["neuron"][9]["period"], 1.5);
  EXPECT_EQ(m["brain"]["neuron"][9]["phaseOffset"], 0.25);
  EXPECT_EQ(m["brain"]["neuron"][9]["gain"], 0.8);
  EXPECT_EQ(weight(m, "Core-6", "Hip2-0"), nullptr);
  // 10 neurons into each of the 2 non-oscillator, non-input neurons.
  EXPECT_EQ(m["brain"]["connection"].size(), 20u);
  EXPECT_EQ(*weight(m, "Core-2", "Hip1-0"), 0.5);
  EXPECT_EQ(*weight(m, "Hip1-0", "Hip1-0"), 0.25);
  EXPECT_EQ(*weight(m, "Eye-0", "Core-6"), 2.0);
  EXPECT_EQ(*weight(m, "Hip2-0", "Core-6"), 0.0);

  const Robot r = robotFromRobogenText(kBrainy, "brainy.txt", "brainy");
  EXPECT_EQ(r.name, "brainy");
  EXPECT_EQ(r.body.root.children.size(), 2u);
  ASSERT_NE(findNode(r.body.root, "Leg"), nullptr);
  EXPECT_EQ(findNode(r.body.root, "Leg")->children.at(0).id, "Eye");
  const brain::Neuron* osc = findNeuron(r.brain, "Hip2-0");
  ASSERT_NE(osc, nullptr);
  EXPECT_EQ(osc->type, brain::NeuronType::Oscillator);
  EXPECT_EQ(osc->period, 1.5);
  EXPECT_EQ(osc->gain, 0.8);
  EXPECT_EQ(findNeuron(r.brain, "Core-6")->layer, brain::Layer::Hidden);
  EXPECT_EQ(r.brain.connections.size(), 20u);
  EXPECT_FALSE(checkRobot(r, {}).has_value()) << checkRobot(r, {}).value_or("");
}

TEST(RobogenText, BodyOnlyGetsRobogensZeroNetwork) {
  const Json m =
      robogenTextToJson("0 CoreComponent Core 0\n\t0 ActiveHinge A 0\n\t1 ActiveHinge B 0", "x.txt").message;
  EXPECT_EQ(ids(m["brain"]["neuron"]), (std::vector<std::string>{"A-0", "B-0", "Core-0", "Core-1", "Core-2",
                                                                 "Core-3", "Core-4", "Core-5"}));
  EXPECT_EQ(m["brain"]["connection"].size(), 16u);  // 8 neurons into each of 2 sigmoid outputs
  EXPECT_EQ(m["brain"]["neuron"][0]["layer"], "output");
  EXPECT_EQ(m["brain"]["neuron"][0]["type"], "sigmoid");
  EXPECT_EQ(m["brain"]["neuron"][0]["bias"], 0.0);
  EXPECT_EQ(*weight(m, "Core-4", "B-0"), 0.0);
}

TEST(RobogenText, LoneCore) {
  const Json m = robogenTextToJson("0 CoreComponent Core 0\n", "x.txt").message;
  EXPECT_EQ(
      m["body"],
      (Json{{"part", {{{"id", "Core"}, {"type", "CoreComponent"}, {"root", true}, {"orientation", 0}}}}}));
  EXPECT_EQ(m["brain"]["neuron"].size(), 6u);
  const Robot r = robotFromRobogenText("0 CoreComponent Core 0\n", "x.txt");
  EXPECT_TRUE(r.body.root.children.empty());
  EXPECT_EQ(r.brain.neurons.size(), 6u);
}

TEST(RobogenText, LoadRobotDispatchesOnTxt) {
  const auto dir = test::scratchDir("robogen-text");
  const auto file = dir / "tiny.txt";
  std::ofstream(file) << "0 CoreComponent Core 0\n\t2 PassiveHinge P 0\n";
  const Robot r = loadRobot(file);
  EXPECT_EQ(r.name, "tiny");
  ASSERT_EQ(r.body.root.children.size(), 1u);
  EXPECT_EQ(r.body.root.children[0].type, body::PartType::PassiveHinge);
  EXPECT_EQ(r.body.root.children[0].id, "P");
}

TEST(RobogenText, ErrorsNameFileLineAndReason) {
  const std::string body = "0 CoreComponent Core 0\n\t0 ActiveHinge Hip 0\n";
  EXPECT_TRUE(startsWith(textError("0 CoreComponent Core 0\n\t0 Spring S 0\n"),
                         "bad.txt:2: unknown part type 'Spring'; kno"));
  EXPECT_TRUE(
      startsWith(textError("0 CoreComponent Core 0\n\t0 X S 0\n"), "bad.txt:2: unknown part type 'X'; kno"));
  EXPECT_EQ(textError("0 CoreComponent Core 0\n\t\t0 FixedBrick B 0\n"),
            "bad.txt:2: bad indentation: 2 tabs, but the part above is at depth 0 (at most 1 tabs)");
  EXPECT_EQ(textError("0 CoreComponent Core 0\n  0 FixedBrick B 0\n"),
            "bad.txt:2: bad indentation: indent parts with tabs only, one per level (found a space)");
  EXPECT_EQ(textError("\t0 CoreComponent Core 0\n"),
            "bad.txt:1: bad indentation: the root part (first line) must not be indented");
  EXPECT_TRUE(
      startsWith(textError(body + "0 FixedBrick B 0\n"), "bad.txt:3: bad indentation: a second root par"));
  EXPECT_EQ(textError("0 CoreComponent Core 0\n\t4 FixedBrick B 0\n"),
            "bad.txt:2: slot 4 out of range: CoreComponent 'Core' has slots 0-3");
  EXPECT_EQ(textError(body + "\t\t1 FixedBrick B 0\n"),
            "bad.txt:3: slot 1 out of range: ActiveHinge 'Hip' has slots 0-0");
  EXPECT_EQ(textError(body + "\t0 FixedBrick B 0\n"),
            "bad.txt:3: slot 0 of 'Core' is already taken by 'Hip' (line 2)");
  EXPECT_EQ(textError(body + "\t1 FixedBrick Hip 0\n"),
            "bad.txt:3: duplicate part id 'Hip' (already used on line 2)");
  EXPECT_EQ(textError("0 CoreComponent Core 0\n\t0 IrSensor S 0\n\t\t0 FixedBrick B 0\n"),
            "bad.txt:3: 'S' (IrSensor, line 2) takes no children");
  EXPECT_EQ(textError(body + "\t1 ParametricJoint J 0 0.05 10\n"),
            "bad.txt:3: wrong parameter count: ParametricJoint takes 3 parameters, got 2");
  EXPECT_EQ(textError(body + "\t1 FixedBrick B 0 0.5\n"),
            "bad.txt:3: wrong parameter count: FixedBrick takes 0 parameters, got 1");
  EXPECT_EQ(textError(body + "\t1 ParametricJoint J 0 0.5 10 0\n"),
            "bad.txt:3: ParametricJoint parameter 1 must be in [0.02, 0.1], got 0.5");
  EXPECT_EQ(textError(body + "\t1 FixedBrick B 4\n"),
            "bad.txt:3: orientation must be 0-3 (quarter turns), got '4'");
  EXPECT_TRUE(startsWith(textError(body + "\t1 FixedBrick B\n"), "bad.txt:3: expected a body part line '<t"));
  EXPECT_EQ(textError(""),
            "bad.txt:1: expected the root part on the first line, '<slot> <part type> <part id> "
            "<orientation>'");
  // Brain sections: hidden neurons (line 4), weights (5), parameters (6).
  EXPECT_EQ(textError(body + "\nCore spiking\n"),
            "bad.txt:4: unknown neuron type 'spiking' (simple, sigmoid, ctrnn_sigmoid or oscillator)");
  EXPECT_EQ(textError(body + "\n\nCore 0 Hop 0 1.5\n"),
            "bad.txt:5: unknown neuron reference 'Hop 0': no neuron belongs to 'Hop' (no such part)");
  EXPECT_EQ(textError(body + "\n\nCore 9 Hip 0 1.5\n"),
            "bad.txt:5: unknown neuron reference 'Core 9': 'Core' has neurons 0-5");
  EXPECT_EQ(textError(body + "\n\nHip 0 Core 0 1.5\n"),
            "bad.txt:5: weight into input neuron 'Core-0' (inputs take no connections)");
  EXPECT_EQ(textError(body + "\n\nCore 0 Hip 0 heavy\n"), "bad.txt:5: weight must be a number, got 'heavy'");
  EXPECT_EQ(textError(body + "\n\n\nHip 0 Oscillator 2 0\n"),
            "bad.txt:6: wrong parameter count: an oscillator neuron takes 3 parameters (period, phase "
            "offset, gain), "
            "got 2");
  EXPECT_EQ(textError(body + "\n\n\nHip 1 0.5\n"),
            "bad.txt:6: unknown neuron reference 'Hip 1': 'Hip' has neuron 0");
  EXPECT_EQ(textError(body + "\n\n\nCore 0 0.5\n"),
            "bad.txt:6: cannot set parameters of input neuron 'Core-0'");
  // A weight line where the hidden-neuron section is expected (one blank line too few).
  EXPECT_TRUE(startsWith(textError(body + "\nCore 0 Hip 0 1.5\n"),
                         "bad.txt:4: expected a hidden neuron line '<part id> <neuron type>'"));
  EXPECT_TRUE(startsWith(textError(body + "\n\n\nHip 0 0.5\n\nHip 0 0.5\n"),
                         "bad.txt:8: unexpected line after the neuron parameter section (the f"));
  // The JSON importer's complaints come back with the line: ReCoLab's oscillators need a positive period
  // and a gain in [0, 1]; a hidden oscillator keeps RoboGen's default period 0.
  EXPECT_EQ(textError(body + "\n\n\nHip 0 Oscillator 2 0 3\n"),
            "bad.txt:6: oscillator 'Hip-0': gain (amplitude) must be in [0, 1], got 3");
  EXPECT_EQ(textError(body + "\nCore oscillator\n"),
            "bad.txt:4: oscillator 'Core-6': period must be greater than 0 s, got 0");
  EXPECT_EQ(textError(body + "\n\n\nHip 0 ctrnn_sigmoid 0.1 0.5\n"),
            "bad.txt:6: CTRNN neurons are not supported (only simple, sigmoid, oscillator)");
  EXPECT_EQ(textError("0 CoreComponent Core 0\n\t0 ActiveWheg W 0 0.5\n"),
            "bad.txt:2: ActiveWheg parameter 1 must be in [0.03, 0.08], got 0.5");
}

}  // namespace
}  // namespace recolab::robot
