// SPDX-License-Identifier: GPL-3.0-or-later
// Arduino export: pin assignment and its errors, the generated network step against brain::Network on the
// host (gcc), and the sketch compiled for the Leonardo with arduino-mk, sized with avr-size.

#include "recolab/export/arduino.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "core/export/stl_check.hpp"
#include "recolab/brain/network.hpp"
#include "recolab/export/export.hpp"
#include "support/fixtures.hpp"
#include "support/sanitizer.hpp"

namespace recolab::exporter {
namespace {

using body::BodyNode;
using body::PartType;

// Leonardo limits for sketches (TOOLCHAIN.md): flash left by the bootloader, and RAM.
constexpr long kLeonardoFlash = 28672, kLeonardoRam = 2560;
// The AVR and the host sketch use float; the reference uses double. Over kSteps recurrent steps the
// difference stays below this (measured ~1e-6; the margin covers chaotic recurrent nets).
constexpr double kFloatTolerance = 2e-4;
constexpr int kSteps = 250;  // 10 s at 25 Hz

BodyNode part(std::string id, PartType type, int slot) {
  BodyNode n;
  n.id = std::move(id);
  n.type = type;
  n.parentSlot = slot;
  if (type == PartType::ParametricJoint) n.params = {0.5, 0.5};
  return n;
}

// A robot with `motors` active hinges in chains off the core's four faces, then `sensors` sensors at the
// ends of the chains (alternating light / IR). Geometry is irrelevant here: only the I/O counts matter.
robot::Robot ioRobot(int motors, int sensors, std::uint64_t seed,
                     brain::BrainKind kind = brain::BrainKind::Recurrent) {
  robot::Robot r;
  r.name = "io" + std::to_string(motors) + "x" + std::to_string(sensors);
  for (int s = 0; s < 4; ++s) {
    r.body.root.children.push_back(part("C" + std::to_string(s), PartType::FixedBrick, s));
  }
  std::vector<BodyNode*> ends;
  for (auto& c : r.body.root.children) ends.push_back(&c);
  int m = 0, k = 0;
  // Hinges are chained so each end keeps one free slot; pointers stay valid because each node gets at most
  // one child before we descend into it.
  while (m < motors) {
    BodyNode*& end = ends[static_cast<std::size_t>(m % 4)];
    end->children.push_back(part("M" + std::to_string(m), PartType::ActiveHinge, 0));
    end = &end->children.back();
    ++m;
  }
  while (k < sensors) {
    BodyNode*& end = ends[static_cast<std::size_t>(k % 4)];
    end->children.push_back(
        part("S" + std::to_string(k), k % 2 ? PartType::IrSensor : PartType::LightSensor, 0));
    ++k;
  }
  Rng rng(seed);
  brain::BrainMutationConfig cfg;
  r.brain = brain::randomBrain(kind, r.body, rng, cfg);
  return r;
}

robot::Robot randomRobot(std::uint64_t seed, brain::BrainKind kind, int hiddenToAdd = 0) {
  Rng rng(seed);
  robot::RandomRobotConfig cfg;
  cfg.minParts = 4;
  cfg.maxParts = 12;
  cfg.brain = kind;
  robot::Robot r = robot::randomRobot(rng, cfg);
  r.name = "random" + std::to_string(seed);
  brain::BrainMutationConfig grow;
  grow.addHidden = 1.0;
  for (int i = 0; i < hiddenToAdd; ++i) brain::mutateBrain(r.brain, rng, grow);
  return r;
}

TEST(PinAssignment, FollowsIoLayoutOrder) {
  const robot::Robot r = ioRobot(3, 2, 1);
  const PinAssignment a = assignPins(r, PinMap{});
  ASSERT_EQ(a.servos.size(), 3u);
  ASSERT_EQ(a.sensors.size(), 2u);
  const body::IoLayout io = body::ioLayout(r.body);
  for (std::size_t i = 0; i < a.servos.size(); ++i) {
    EXPECT_EQ(a.servos[i].partId, io.outputs[i].partId);
    EXPECT_EQ(a.servos[i].pin, PinMap{}.servoPins[i]);
  }
  EXPECT_EQ(a.sensors[0].partId, io.inputs[body::kImuInputs].partId);
  EXPECT_EQ(a.sensors[1].channel, 1);
}

TEST(PinAssignment, TooManyServosNamesTheHingeWithoutAPin) {
  const robot::Robot r = ioRobot(9, 0, 2);
  const body::IoLayout io = body::ioLayout(r.body);
  try {
    assignPins(r, PinMap{});
    FAIL() << "9 servos on 8 pins accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'" + io.outputs[8].partId + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("needs 9 servos"), std::string::npos) << msg;
  }
}

TEST(PinAssignment, TooManySensorsNamesTheSensorWithoutAnInput) {
  const robot::Robot r = ioRobot(1, 4, 3);
  const body::IoLayout io = body::ioLayout(r.body);
  PinMap three;
  three.sensorChannels = {0, 1, 2};
  try {
    assignPins(r, three);
    FAIL() << "4 sensors on 3 analog inputs accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'" + io.inputs[body::kImuInputs + 3].partId + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("analog input"), std::string::npos) << msg;
  }
}

TEST(PinAssignment, BadPinMapsAreRejected) {
  const robot::Robot r = ioRobot(2, 1, 4);
  PinMap reserved;
  reserved.servoPins = {4, 2};  // D2 is SDA
  EXPECT_THROW(assignPins(r, reserved), Error);
  PinMap twice;
  twice.servoPins = {5, 5};
  EXPECT_THROW(assignPins(r, twice), Error);
  PinMap analog;
  analog.sensorChannels = {12};
  EXPECT_THROW(assignPins(r, analog), Error);
  PinMap few;
  few.servoPins = {9};
  EXPECT_THROW(generateSketch(r, "x", {25.0, 45.0, few, {}}), Error);  // the sketch refuses too
}

TEST(GenerateSketch, WritesTheFourFilesAndTheRates) {
  const robot::Robot r = ioRobot(2, 1, 5);
  ArduinoOptions o;
  o.actuationHz = 20.0;
  const auto files = generateSketch(r, "walker", o);
  ASSERT_EQ(files.size(), 4u);
  EXPECT_EQ(files[0].name, "walker.ino");
  EXPECT_EQ(files[1].name, "recolab_robot.h");
  EXPECT_EQ(files[2].name, "recolab_net.h");
  EXPECT_EQ(files[3].name, "Makefile");
  EXPECT_NE(files[1].text.find("#define RN_CONTROL_PERIOD_US 50000UL"), std::string::npos);
  EXPECT_NE(files[1].text.find("#define RN_N_SERVOS 2"), std::string::npos);
  EXPECT_NE(files[1].text.find("PROGMEM"), std::string::npos);
  EXPECT_NE(files[3].text.find("BOARD_TAG = leonardo"), std::string::npos);
  EXPECT_EQ(files[2].text, networkStepHeader());
  robot::Robot bad = r;
  bad.brain.neurons.pop_back();  // an output missing: brain no longer matches the body
  EXPECT_THROW(generateSketch(bad, "walker", o), Error);
}

// Runs the generated tables + recolab_net.h on the host and compares with brain::Network.
void expectHostEquivalence(const robot::Robot& r, const std::string& tag) {
  if (!test::haveProgram("cc")) GTEST_SKIP() << "no C compiler (cc) on this machine";
  const auto dir = test::scratchDir("export-host-" + tag);
  ArduinoOptions o;
  writeSketch(dir, r, "robot", o);
  {
    std::ofstream drv(dir / "driver.c");
    drv << "#include <stdio.h>\n#include \"recolab_robot.h\"\n#include \"recolab_net.h\"\n"
           "int main(void) {\n  float in[RN_N_IN], out[RN_N_OUT > 0 ? RN_N_OUT : 1];\n  int steps, s, i;\n"
           "  if (scanf(\"%d\", &steps) != 1) return 1;\n  rn_reset();\n"
           "  for (s = 0; s < steps; ++s) {\n    for (i = 0; i < RN_N_IN; ++i) if (scanf(\"%f\", &in[i]) != "
           "1) return 1;\n"
           "    rn_step(in, out);\n    for (i = 0; i < RN_N_OUT; ++i) printf(\"%.9g \", out[i]);\n    "
           "printf(\"\\n\");\n  }\n"
           "  return 0;\n}\n";
  }
  // Plain C99 with every warning an error: the header must stay portable C.
  const auto [cs, cout] =
      test::runCommand("cc -std=c99 -pedantic -Wall -Wextra -Werror -O2 -o '" + (dir / "driver").string() +
                       "' '" + (dir / "driver.c").string() + "' -lm");
  ASSERT_EQ(cs, 0) << cout;

  brain::Network net(r.brain);
  const int nIn = net.inputCount(), nOut = net.outputCount();
  Rng rng(77);
  std::vector<std::vector<double>> inputs(kSteps, std::vector<double>(static_cast<std::size_t>(nIn)));
  std::ostringstream feed;
  feed << kSteps << "\n";
  for (auto& row : inputs) {
    for (int i = 0; i < nIn; ++i) {
      // IMU-like values for the first six, sensor-like [0,1] for the rest; rounded to float first so both
      // sides see the same inputs.
      const double v = i < body::kImuInputs ? rng.uniform(-5.0, 5.0) : rng.uniform();
      row[static_cast<std::size_t>(i)] = static_cast<float>(v);
      feed << std::setprecision(9) << static_cast<float>(v) << " ";
    }
    feed << "\n";
  }
  writeTextFile(dir / "in.txt", feed.str());
  const auto [rs, rout] =
      test::runCommand("'" + (dir / "driver").string() + "' < '" + (dir / "in.txt").string() + "'");
  ASSERT_EQ(rs, 0) << rout;
  std::istringstream got(rout);
  std::vector<double> out(static_cast<std::size_t>(nOut));
  double worst = 0.0;
  const double dt = 1.0 / o.actuationHz;
  for (int s = 0; s < kSteps; ++s) {
    net.step(inputs[static_cast<std::size_t>(s)], s * dt, out);
    for (int k = 0; k < nOut; ++k) {
      double v = 0.0;
      ASSERT_TRUE(got >> v) << "host sketch printed too few values at step " << s;
      worst = std::max(worst, std::abs(v - out[static_cast<std::size_t>(k)]));
    }
  }
  EXPECT_LT(worst, kFloatTolerance) << tag;
  ::testing::Test::RecordProperty("max_abs_difference", std::to_string(worst));
  std::cout << "[ host equivalence " << tag << " ] " << r.brain.count(brain::Layer::Hidden) << " hidden, "
            << nOut << " outputs x " << kSteps << " steps, max |float - double| = " << worst << "\n";
}

TEST(HostEquivalence, RecurrentRandomRobotsMatchNetwork) {
  int compared = 0;
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const robot::Robot r = randomRobot(seed, brain::BrainKind::Recurrent, 3);
    if (r.brain.count(brain::Layer::Output) == 0) continue;
    ASSERT_GT(r.brain.count(brain::Layer::Hidden), 0) << "the recurrent case should exercise hidden neurons";
    expectHostEquivalence(r, "rec" + std::to_string(seed));
    ++compared;
  }
  EXPECT_GT(compared, 0) << "no seed gave a robot with motors";
}

TEST(HostEquivalence, FeedForwardRandomRobotsMatchNetwork) {
  int compared = 0;
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    const robot::Robot r = randomRobot(seed, brain::BrainKind::FeedForward);
    if (r.brain.count(brain::Layer::Output) == 0) continue;
    expectHostEquivalence(r, "ffn" + std::to_string(seed));
    ++compared;
  }
  EXPECT_GT(compared, 0) << "no seed gave a robot with motors";
}

TEST(HostEquivalence, EightServosThreeSensors) {
  expectHostEquivalence(ioRobot(8, 3, 31), "io8x3");
}

// Flash (text + data) and RAM (data + bss) of an elf, from avr-size's Berkeley output.
[[maybe_unused]] std::pair<long, long> avrSize(const std::filesystem::path& elf) {
  const auto [status, out] = test::runCommand("avr-size '" + elf.string() + "'");
  EXPECT_EQ(status, 0) << out;
  std::istringstream in(out);
  std::string header;
  std::getline(in, header);
  long text = 0, data = 0, bss = 0;
  in >> text >> data >> bss;
  return {text + data, data + bss};
}

TEST(LeonardoBuild, SketchesCompileAndFit) {
#if RECOLAB_TEST_UNDER_ASAN
  GTEST_SKIP()
      << "AVR compile skipped in the sanitizer build (same generated code as the normal build; slow)";
#else
  for (const char* tool : {"make", "avr-gcc", "avr-size"}) {
    if (!test::haveProgram(tool)) GTEST_SKIP() << tool << " not installed";
  }
  if (!std::filesystem::exists("/usr/share/arduino/Arduino.mk")) GTEST_SKIP() << "arduino-mk not installed";
  // Three sketches (the AVR core compile is the slow part): two random robots, one at the I/O limit.
  // The first seeds from 41 / 42 on whose random robots have motors, so the servo code is compiled in.
  auto withMotors = [](std::uint64_t seed, brain::BrainKind kind, int hidden) {
    for (;; ++seed) {
      robot::Robot r = randomRobot(seed, kind, hidden);
      if (r.brain.count(brain::Layer::Output) > 0) return r;
    }
  };
  const std::vector<robot::Robot> robots = {withMotors(41, brain::BrainKind::Recurrent, 2),
                                            withMotors(42, brain::BrainKind::FeedForward, 0),
                                            ioRobot(8, 3, 43)};
  for (const auto& r : robots) {
    const std::string name = safeName(r.name);
    const auto dir = test::scratchDir("export-avr-" + name);
    writeSketch(dir, r, name, ArduinoOptions{});
    const auto [status, out] = test::runCommand("make -C '" + dir.string() + "' -j2");
    ASSERT_EQ(status, 0) << out.substr(out.size() > 6000 ? out.size() - 6000 : 0);
    const auto elf = dir / "build-leonardo" / (name + ".elf");
    ASSERT_TRUE(std::filesystem::exists(elf)) << elf;
    EXPECT_TRUE(std::filesystem::exists(dir / "build-leonardo" / (name + ".hex")));
    const auto [flash, ram] = avrSize(elf);
    std::cout << "[ avr-size " << name << " ] " << body::ioLayout(r.body).outputs.size() << " servos, "
              << r.brain.neurons.size() << " neurons, " << r.brain.connections.size()
              << " connections: flash " << flash << " B, RAM " << ram << " B\n";
    EXPECT_GT(flash, 0);
    EXPECT_LE(flash, kLeonardoFlash) << name;
    EXPECT_LE(ram, kLeonardoRam) << name;
  }
#endif
}

}  // namespace
}  // namespace recolab::exporter
