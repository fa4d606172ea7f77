// SPDX-License-Identifier: GPL-3.0-or-later
// Arduino Leonardo sketch generation: the checks, the pin assignment, the generated recolab_robot.h (the
// robot's network, servos and sensors as C tables), the sketch's files, and measuring the built firmware.
// The firmware and the network step are fixed texts (arduino_sketch_texts.cpp).

#include "recolab/export/arduino.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "export/arduino_sketch_texts.hpp"
#include "recolab/body/body.hpp"
#include "recolab/brain/brain.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/json.hpp"
#include "recolab/export/process.hpp"

namespace recolab::exporter {

namespace {

using body::PartType;
using detail::kMakefile;
using detail::kNetHeader;
using detail::kSketch;

// Servo timing: 1–2 ms pulses in a 20 ms frame; 1 ms of pulse per 90° of travel (hobby servo).
constexpr double kServoCenterUs = 1500.0;
constexpr double kServoUsPerDeg = 1000.0 / 90.0;
constexpr int kServoMinUs = 1000, kServoMaxUs = 2000;
constexpr int kFrameUs = 20000;
constexpr int kMpu6050Address = 0x68;
// Neuron codes shared with recolab_net.h.
constexpr int kLinearCode = 0, kSigmoidCode = 1, kOscillatorCode = 2;
constexpr int kLightCode = 1, kIrCode = 2;
constexpr std::size_t kMaxNeurons = 255;  // uint8_t indices in the connection tables

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t pos = text.find(from); pos != std::string::npos; pos = text.find(from, pos + to.size())) {
    text.replace(pos, from.size(), to);
  }
  return text;
}

std::string robotLabel(const robot::Robot& robot) {
  return "robot '" + robot.name + "'";
}

// A C float literal that reads back to the same float.
std::string floatLiteral(double v, const std::string& what) {
  if (!std::isfinite(v)) throw Error(what + " is not finite");
  std::ostringstream s;
  s << std::setprecision(9) << static_cast<float>(v);
  std::string text = s.str();
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text + "f";
}

// Comment-safe text (no "*/" inside a C comment).
std::string commentSafe(std::string text) {
  return replaceAll(std::move(text), "*/", "* /");
}

void checkPinMap(const robot::Robot& robot, const PinMap& pins) {
  std::set<int> seen;
  for (int p : pins.servoPins) {
    if (p < 0 || p >= kLeonardoDigitalPins) {
      throw Error(robotLabel(robot) + ": servo pin " + std::to_string(p) +
                  " does not exist on the Leonardo (D0..D" + std::to_string(kLeonardoDigitalPins - 1) + ")");
    }
    if (p == kSerialRxPin || p == kSerialTxPin || p == kI2cSdaPin || p == kI2cSclPin) {
      throw Error(robotLabel(robot) + ": servo pin " + std::to_string(p) +
                  " is reserved (D0/D1 serial, D2/D3 I2C for the IMU)");
    }
    if (!seen.insert(p).second)
      throw Error(robotLabel(robot) + ": servo pin " + std::to_string(p) + " is listed twice");
  }
  std::set<int> channels;
  for (int c : pins.sensorChannels) {
    if (c < 0 || c >= kLeonardoAnalogChannels) {
      throw Error(robotLabel(robot) + ": sensor channel A" + std::to_string(c) +
                  " does not exist on the Leonardo (A0..A" + std::to_string(kLeonardoAnalogChannels - 1) +
                  ")");
    }
    if (!channels.insert(c).second) {
      throw Error(robotLabel(robot) + ": sensor channel A" + std::to_string(c) + " is listed twice");
    }
  }
}

std::string pinList(const std::vector<int>& pins, const char* prefix) {
  std::string s;
  for (std::size_t i = 0; i < pins.size(); ++i)
    s += (i ? ", " : "") + std::string(prefix) + std::to_string(pins[i]);
  return s.empty() ? "none" : s;
}

struct Table {
  std::string decl;
  std::vector<std::string> values;
  std::vector<std::string> comments;
};

void emitTable(std::ostringstream& out, const Table& t) {
  out << t.decl << " PROGMEM = {";
  if (t.values.empty()) {
    out << "0};  /* unused */\n";
    return;
  }
  out << "\n";
  for (std::size_t i = 0; i < t.values.size(); ++i) {
    out << "  " << t.values[i] << (i + 1 < t.values.size() ? "," : " ");
    if (i < t.comments.size() && !t.comments[i].empty())
      out << "  /* " << commentSafe(t.comments[i]) << " */";
    out << "\n";
  }
  out << "};\n";
}

std::string robotHeader(const robot::Robot& robot, const std::string& name, const ArduinoOptions& options,
                        const PinAssignment& pins) {
  const auto& g = robot.brain;
  const int nIn = g.count(brain::Layer::Input), nHidden = g.count(brain::Layer::Hidden),
            nOut = g.count(brain::Layer::Output);
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < g.neurons.size(); ++i) index[g.neurons[i].id] = static_cast<int>(i);

  const double period = 1.0 / options.actuationHz;
  std::ostringstream out;
  out << "/* recolab_robot.h - network and pin map of the ReCoLab robot '" << commentSafe(name)
      << "', written by ReCoLab.\n"
      << " * Neuron order: inputs (IMU ax, ay, az, wx, wy, wz, then one per sensor), hidden, outputs (one "
         "per\n"
      << " * active hinge), as in the simulator. Tables are in flash on the AVR (PROGMEM). */\n"
      << "#ifndef RECOLAB_ROBOT_H\n#define RECOLAB_ROBOT_H\n\n#include <stdint.h>\n"
      << "#ifdef __AVR__\n#include <avr/pgmspace.h>\n#else\n#define PROGMEM\n#endif\n\n"
      << "#define RN_KIND " << (g.kind == brain::BrainKind::Recurrent ? 0 : 1)
      << "  /* 0: recurrent (RoboGen), 1: feed-forward (ReCoAl) */\n"
      << "#define RN_N_IN " << nIn << "\n#define RN_N_HIDDEN " << nHidden << "\n#define RN_N_OUT " << nOut
      << "\n"
      << "#define RN_N (RN_N_IN + RN_N_HIDDEN + RN_N_OUT)\n"
      << "#define RN_N_CONN " << g.connections.size() << "\n"
      << "#define RN_DT " << floatLiteral(period, "control period") << "  /* control period, s ("
      << options.actuationHz << " Hz) */\n"
      << "#define RN_CONTROL_PERIOD_US " << static_cast<unsigned long>(std::lround(period * 1e6)) << "UL\n\n";

  Table type{"static const uint8_t rn_type[RN_N]", {}, {}};
  Table bias{"static const float rn_bias[RN_N]", {}, {}};
  Table gain{"static const float rn_gain[RN_N]", {}, {}};
  Table per{"static const float rn_period[RN_N]", {}, {}};
  Table phase{"static const float rn_phase[RN_N]", {}, {}};
  for (const auto& n : g.neurons) {
    const int code = n.type == brain::NeuronType::Linear    ? kLinearCode
                     : n.type == brain::NeuronType::Sigmoid ? kSigmoidCode
                                                            : kOscillatorCode;
    const std::string what = robotLabel(robot) + ": neuron '" + n.id + "'";
    type.values.push_back(std::to_string(code));
    type.comments.push_back(n.id + (n.bodyPartId.empty() ? "" : " (" + n.bodyPartId + ")"));
    bias.values.push_back(floatLiteral(n.bias, what + " bias"));
    gain.values.push_back(floatLiteral(n.gain, what + " gain"));
    per.values.push_back(floatLiteral(n.period, what + " period"));
    phase.values.push_back(floatLiteral(n.phaseOffset, what + " phase"));
  }
  out << "/* neuron types: 0 linear (input), 1 sigmoid, 2 oscillator */\n";
  emitTable(out, type);
  emitTable(out, bias);
  emitTable(out, gain);
  emitTable(out, per);
  emitTable(out, phase);

  Table src{"static const uint8_t rn_conn_src[RN_N_CONN > 0 ? RN_N_CONN : 1]", {}, {}};
  Table dest{"static const uint8_t rn_conn_dest[RN_N_CONN > 0 ? RN_N_CONN : 1]", {}, {}};
  Table weight{"static const float rn_conn_weight[RN_N_CONN > 0 ? RN_N_CONN : 1]", {}, {}};
  for (const auto& c : g.connections) {
    const auto s = index.find(c.src), d = index.find(c.dest);
    if (s == index.end() || d == index.end()) {
      throw Error(robotLabel(robot) + ": connection " + c.src + " -> " + c.dest + " names an unknown neuron");
    }
    src.values.push_back(std::to_string(s->second));
    dest.values.push_back(std::to_string(d->second));
    weight.values.push_back(
        floatLiteral(c.weight, robotLabel(robot) + ": weight " + c.src + " -> " + c.dest));
    weight.comments.push_back(c.src + " -> " + c.dest);
  }
  out << "\n/* connections: weight of src -> dest (neuron indices) */\n";
  emitTable(out, src);
  emitTable(out, dest);
  emitTable(out, weight);

  const body::IoLayout io = body::ioLayout(robot.body);
  int imuInputs = 0;
  for (const auto& in : io.inputs) imuInputs += body::isCore(in.partType) ? 1 : 0;
  out << "\n/* pin map */\n#define RN_IMU_INPUTS " << imuInputs << "\n#define RN_IMU_ADDRESS 0x" << std::hex
      << kMpu6050Address << std::dec << "  /* MPU-6050 on I2C (SDA D2, SCL D3) */\n"
      << "#define RN_N_SERVOS " << pins.servos.size() << "\n#define RN_N_SENSORS " << pins.sensors.size()
      << "\n";
  Table servo{"static const uint8_t rn_servo_pin[RN_N_SERVOS > 0 ? RN_N_SERVOS : 1]", {}, {}};
  Table turns{"static const uint8_t rn_servo_turns[RN_N_SERVOS > 0 ? RN_N_SERVOS : 1]", {}, {}};
  Table trim{"static const float rn_servo_trim_us[RN_N_SERVOS > 0 ? RN_N_SERVOS : 1]", {}, {}};
  for (std::size_t i = 0; i < pins.servos.size(); ++i) {
    const auto& s = pins.servos[i];
    const PartType type = i < io.outputs.size() ? io.outputs[i].partType : PartType::ActiveHinge;
    servo.values.push_back(std::to_string(s.pin));
    std::string kind(body::partSpec(type).name);  // "active_hinge" -> "active hinge"
    std::replace(kind.begin(), kind.end(), '_', ' ');
    servo.comments.push_back("D" + std::to_string(s.pin) + ": " + kind + " '" + s.partId + "'");
    turns.values.push_back(body::isRotationMotor(type) ? "1" : "0");
    trim.values.push_back(floatLiteral(servoTrimUs(options, i), robotLabel(robot) + ": servo trim"));
  }
  Table channel{"static const uint8_t rn_sensor_channel[RN_N_SENSORS > 0 ? RN_N_SENSORS : 1]", {}, {}};
  Table stype{"static const uint8_t rn_sensor_type[RN_N_SENSORS > 0 ? RN_N_SENSORS : 1]", {}, {}};
  for (const auto& s : pins.sensors) {
    const bool light = s.type == PartType::LightSensor;
    channel.values.push_back(std::to_string(s.channel));
    channel.comments.push_back("A" + std::to_string(s.channel) + ": " + std::string(light ? "light" : "IR") +
                               " sensor '" + s.partId + "'");
    stype.values.push_back(std::to_string(light ? kLightCode : kIrCode));
  }
  emitTable(out, servo);
  out << "/* 1: continuous-rotation servo (its speed follows the output), 0: position servo */\n";
  emitTable(out, turns);
  out << "/* per-servo trim, microseconds added to every pulse */\n";
  emitTable(out, trim);
  out << "/* sensor types: 1 light, 2 IR distance */\n";
  emitTable(out, channel);
  emitTable(out, stype);
  out << "\n/* servo: output y in [0,1] -> (2y - 1) * range degrees -> pulse width */\n"
      << "#define RN_SERVO_RANGE_DEG " << floatLiteral(options.servoRangeDeg, "servo range") << "\n"
      << "#define RN_SERVO_NEUTRAL_OUTPUT " << floatLiteral(servoNeutralOutput(options), "servo neutral")
      << "  /* the output whose angle is the joint's zero */\n"
      << "#define RN_SERVO_CENTER_US " << floatLiteral(kServoCenterUs, "servo centre") << "\n"
      << "#define RN_SERVO_US_PER_DEG " << floatLiteral(kServoUsPerDeg, "servo scale") << "\n"
      << "#define RN_SERVO_MIN_US " << floatLiteral(kServoMinUs, "servo min") << "\n"
      << "#define RN_SERVO_MAX_US " << floatLiteral(kServoMaxUs, "servo max") << "\n"
      << "#define RN_FRAME_US " << kFrameUs << "UL\n\n#endif /* RECOLAB_ROBOT_H */\n";
  return out.str();
}

}  // namespace

const char* networkStepHeader() {
  return kNetHeader;
}

double servoAngleDeg(double output, const ArduinoOptions& options) {
  return (2.0 * output - 1.0) * options.servoRangeDeg;
}

double servoTrimUs(const ArduinoOptions& options, std::size_t index) {
  return index < options.servoTrimUs.size() ? options.servoTrimUs[index] : 0.0;
}

double servoPulseUs(double angleDeg, double trimUs) {
  return std::clamp(kServoCenterUs + trimUs + angleDeg * kServoUsPerDeg, static_cast<double>(kServoMinUs),
                    static_cast<double>(kServoMaxUs));
}

double servoNeutralOutput(const ArduinoOptions& options) {
  // The law is affine in y: angle(y) = a + b y; its zero is at −a / b.
  const double a = servoAngleDeg(0.0, options), b = servoAngleDeg(1.0, options) - a;
  return -a / b;
}

namespace {

std::string thousands(long v) {
  std::string digits = std::to_string(v), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string percent(long used, long limit) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * static_cast<double>(used) / static_cast<double>(limit)
    << "%";
  return s.str();
}

// The last line of a build log that says "error" (or its last line), for a one-line reason.
std::string lastErrorLine(const std::string& log) {
  std::istringstream in(log);
  std::string line, error, last;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.find("error") != std::string::npos || line.find("Error") != std::string::npos) error = line;
  }
  return error.empty() ? last : error;
}

}  // namespace

std::string FirmwareSize::describe() const {
  if (!measured) return "size not measured: " + why;
  return "flash " + thousands(flashBytes) + " of " + thousands(flashLimit) + " bytes (" +
         percent(flashBytes, flashLimit) + "), RAM " + thousands(ramBytes) + " of " + thousands(ramLimit) +
         " bytes (" + percent(ramBytes, ramLimit) + ")" + (fits() ? "" : ": does not fit the Leonardo");
}

std::pair<long, long> parseAvrSize(const std::string& text) {
  std::istringstream in(text);
  std::string header;
  std::getline(in, header);
  std::istringstream h(header);
  std::string c0, c1, c2;
  h >> c0 >> c1 >> c2;
  long textBytes = -1, data = -1, bss = -1;
  in >> textBytes >> data >> bss;
  if (c0 != "text" || c1 != "data" || c2 != "bss" || !in || textBytes < 0 || data < 0 || bss < 0) {
    throw Error("avr-size: expected a 'text data bss' header and a row of sizes, got: " +
                text.substr(0, 200));
  }
  return {textBytes + data, data + bss};
}

FirmwareSize measureFirmware(const std::filesystem::path& dir, const std::string& name) {
  FirmwareSize size;
  const auto make = findExecutable("make");
  const auto avrSize = findExecutable("avr-size");
  const bool arduinoMk = std::filesystem::exists("/usr/share/arduino/Arduino.mk");
  if (!make || !avrSize || !findExecutable("avr-gcc") || !arduinoMk) {
    size.why = std::string("the Arduino toolchain is not installed (") + (make ? "" : "make, ") +
               (findExecutable("avr-gcc") ? "" : "avr-gcc, ") + (avrSize ? "" : "avr-size, ") +
               (arduinoMk ? "" : "arduino-mk, ") +
               "missing); install Debian's packages arduino-mk, arduino-core-avr, gcc-avr, avr-libc and "
               "binutils-avr";
    return size;
  }
  const ToolRun build = runTool(*make, {"-j2"}, dir, "build.log");
  const auto elf = dir / "build-leonardo" / (name + ".elf");
  if (!build.ok() || !std::filesystem::exists(elf)) {
    size.why =
        "the sketch did not build (" + (dir / "build.log").string() + "): " + lastErrorLine(build.output);
    return size;
  }
  const ToolRun sized = runTool(*avrSize, {elf.string()}, dir, "avr-size.log");
  if (!sized.ok()) {
    size.why = "avr-size failed on " + elf.string() + ": " + lastErrorLine(sized.output);
    return size;
  }
  std::tie(size.flashBytes, size.ramBytes) = parseAvrSize(sized.output);
  size.measured = true;
  return size;
}

PinAssignment assignPins(const robot::Robot& robot, const PinMap& pins) {
  checkPinMap(robot, pins);
  const body::IoLayout io = body::ioLayout(robot.body);
  PinAssignment a;
  for (const auto& out : io.outputs) {
    if (a.servos.size() >= pins.servoPins.size()) {
      throw Error(robotLabel(robot) + ": " + std::string(body::partSpec(out.partType).name) + " '" +
                  out.partId + "' gets no servo pin: the robot needs " + std::to_string(io.outputs.size()) +
                  " servos but the pin map has " + std::to_string(pins.servoPins.size()) + " (" +
                  pinList(pins.servoPins, "D") + ")");
    }
    a.servos.push_back({out.partId, pins.servoPins[a.servos.size()]});
  }
  for (const auto& in : io.inputs) {
    if (body::isCore(in.partType)) continue;  // IMU channels: I2C, no pin of their own
    if (a.sensors.size() >= pins.sensorChannels.size()) {
      throw Error(robotLabel(robot) + ": " + std::string(body::partSpec(in.partType).name) + " '" +
                  in.partId + "' gets no analog input: the robot has " +
                  std::to_string(body::stats(robot.body).sensors) + " sensors but the pin map has " +
                  std::to_string(pins.sensorChannels.size()) + " (" + pinList(pins.sensorChannels, "A") +
                  ")");
    }
    a.sensors.push_back({in.partId, in.partType, pins.sensorChannels[a.sensors.size()]});
  }
  return a;
}

std::vector<SketchFile> generateSketch(const robot::Robot& robot, const std::string& name,
                                       const ArduinoOptions& options) {
  if (!(options.actuationHz > 0.0) || !std::isfinite(options.actuationHz)) {
    throw Error(robotLabel(robot) + ": actuation rate must be positive, got " +
                std::to_string(options.actuationHz));
  }
  if (!(options.servoRangeDeg > 0.0) || !std::isfinite(options.servoRangeDeg)) {
    throw Error(robotLabel(robot) + ": servo range must be positive, got " +
                std::to_string(options.servoRangeDeg));
  }
  const std::size_t motors = body::ioLayout(robot.body).outputs.size();
  if (options.servoTrimUs.size() > motors) {
    throw Error(robotLabel(robot) + ": " + std::to_string(options.servoTrimUs.size()) +
                " servo trims given but the robot has " + std::to_string(motors) + " servos");
  }
  for (std::size_t i = 0; i < options.servoTrimUs.size(); ++i) {
    const double t = options.servoTrimUs[i];
    if (!std::isfinite(t) || std::abs(t) > kMaxServoTrimUs) {
      throw Error(robotLabel(robot) + ": servo trim " + std::to_string(i + 1) + " is " + std::to_string(t) +
                  " us; it must lie within +-" + std::to_string(static_cast<int>(kMaxServoTrimUs)) + " us");
    }
  }
  if (auto why = brain::checkBrainMatchesBody(robot.brain, robot.body)) {
    throw Error(robotLabel(robot) + ": brain does not match the body: " + *why);
  }
  if (robot.brain.neurons.size() > kMaxNeurons) {
    throw Error(robotLabel(robot) + ": " + std::to_string(robot.brain.neurons.size()) +
                " neurons; the sketch supports at most " + std::to_string(kMaxNeurons));
  }
  const PinAssignment pins = assignPins(robot, options.pins);
  return {{name + ".ino", replaceAll(kSketch, "@NAME@", name)},
          {"recolab_robot.h", robotHeader(robot, name, options, pins)},
          {"recolab_net.h", kNetHeader},
          {"Makefile", replaceAll(kMakefile, "@NAME@", name)}};
}

std::vector<std::filesystem::path> writeSketch(const std::filesystem::path& dir, const robot::Robot& robot,
                                               const std::string& name, const ArduinoOptions& options) {
  std::vector<std::filesystem::path> written;
  for (const auto& f : generateSketch(robot, name, options)) {
    const auto path = dir / f.name;
    writeTextFile(path, f.text);
    written.push_back(path);
  }
  return written;
}

}  // namespace recolab::exporter
