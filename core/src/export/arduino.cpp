// SPDX-License-Identifier: GPL-3.0-or-later
// Arduino Leonardo sketch generation. The firmware and the network step are fixed texts kept here as raw
// strings (so an installed recolab-cli needs no template files); only recolab_robot.h is generated.

#include "recolab/export/arduino.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "recolab/body/body.hpp"
#include "recolab/brain/brain.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/json.hpp"
#include "recolab/export/process.hpp"

namespace recolab::exporter {

namespace {

using body::PartType;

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

const char* const kNetHeader =
    R"C(/* recolab_net.h - the ReCoLab network step in plain C (C99), written by ReCoLab.
 *
 * Same mathematics as recolab::brain::Network::step, in float:
 *  - recurrent (RN_KIND 0, RoboGen): every non-input neuron i computes x_i = sum_j w_ij y_j over the
 *    previous step's states (input neurons already hold this step's inputs), all updated together;
 *  - feed-forward (RN_KIND 1, ReCoAl): hidden neurons from this step's inputs, then outputs from the new
 *    hidden states;
 *  - sigmoid y = 1 / (1 + exp(-gain (x - bias))); oscillator y = 0.5 + gain/2 sin(2 pi/period (t - period phase))
 *    (inputs ignored; a period <= 0, which the genome check forbids, gives 0.5), t = k * RN_DT at step
 *    k = 0, 1, ... (float t: about 0.25 ms resolution after an hour of running).
 * Include recolab_robot.h (the tables) first. On the AVR the tables live in flash (PROGMEM).
 */
#ifndef RECOLAB_NET_H
#define RECOLAB_NET_H

#include <math.h>
#include <stdint.h>

#ifdef __AVR__
#include <avr/pgmspace.h>
#define RN_FLOAT(p) pgm_read_float(p)
#define RN_BYTE(p) pgm_read_byte(p)
#else
#define RN_FLOAT(p) (*(p))
#define RN_BYTE(p) (*(p))
#endif

#ifndef RECOLAB_ROBOT_H
#error "include recolab_robot.h (the network tables) before recolab_net.h"
#endif

#define RN_LINEAR 0
#define RN_SIGMOID 1
#define RN_OSCILLATOR 2
#define RN_TWO_PI 6.28318530717958647692f

static float rn_y[RN_N];
static float rn_prev[RN_N];
static float rn_x[RN_N];
static uint32_t rn_k;

/* Every neuron state to 0 and the clock to t = 0. */
static void rn_reset(void) {
  uint8_t i;
  for (i = 0; i < RN_N; ++i) rn_y[i] = rn_prev[i] = rn_x[i] = 0.0f;
  rn_k = 0;
}

static float rn_activate(uint8_t i, float x, float t) {
  uint8_t type = RN_BYTE(&rn_type[i]);
  float gain = RN_FLOAT(&rn_gain[i]);
  if (type == RN_OSCILLATOR) {
    float period = RN_FLOAT(&rn_period[i]);
    float phase = RN_FLOAT(&rn_phase[i]);
    if (!(period > 0.0f)) return 0.5f;
    return 0.5f + 0.5f * gain * sinf(RN_TWO_PI / period * (t - period * phase));
  }
  return 1.0f / (1.0f + expf(-gain * (x - RN_FLOAT(&rn_bias[i]))));  /* every other non-input neuron */
}

/* Net inputs of neurons [from, to) from the states in `src`. */
static void rn_accumulate(uint8_t from, uint8_t to, const float* src) {
  uint16_t c;
  uint8_t i;
  for (i = from; i < to; ++i) rn_x[i] = 0.0f;
  for (c = 0; c < RN_N_CONN; ++c) {
    uint8_t d = RN_BYTE(&rn_conn_dest[c]);
    if (d >= from && d < to) rn_x[d] += RN_FLOAT(&rn_conn_weight[c]) * src[RN_BYTE(&rn_conn_src[c])];
  }
}

/* One control step: RN_N_IN inputs in, RN_N_OUT outputs in [0, 1] out. */
static void rn_step(const float* inputs, float* outputs) {
  const float t = (float)rn_k * RN_DT;
  uint8_t i;
  for (i = 0; i < RN_N_IN; ++i) rn_y[i] = inputs[i];
  if (RN_KIND == 0) {
    for (i = 0; i < RN_N; ++i) rn_prev[i] = rn_y[i];
    rn_accumulate(RN_N_IN, RN_N, rn_prev);
    for (i = RN_N_IN; i < RN_N; ++i) rn_y[i] = rn_activate(i, rn_x[i], t);
  } else {
    rn_accumulate(RN_N_IN, RN_N_IN + RN_N_HIDDEN, rn_y);
    for (i = RN_N_IN; i < RN_N_IN + RN_N_HIDDEN; ++i) rn_y[i] = rn_activate(i, rn_x[i], t);
    rn_accumulate(RN_N_IN + RN_N_HIDDEN, RN_N, rn_y);
    for (i = RN_N_IN + RN_N_HIDDEN; i < RN_N; ++i) rn_y[i] = rn_activate(i, rn_x[i], t);
  }
  for (i = 0; i < RN_N_OUT; ++i) outputs[i] = rn_y[RN_N_IN + RN_N_HIDDEN + i];
  ++rn_k;
}

#endif /* RECOLAB_NET_H */
)C";

// The firmware; @NAME@ is replaced by the robot name.
const char* const kSketch =
    R"C(// @NAME@.ino - controller of the ReCoLab robot '@NAME@' for the Arduino Leonardo, written by ReCoLab.
//
// Every RN_CONTROL_PERIOD_US it reads the IMU (MPU-6050 on I2C: acceleration minus the gravity measured at
// start-up, m/s^2, and angular rate, rad/s, in the core's frame) and the analog sensors (scaled to [0, 1]),
// steps the evolved network (recolab_net.h) and sets each servo to (2 y - 1) * RN_SERVO_RANGE_DEG.
// Servos get sequential 1-2 ms pulses in a 20 ms frame from Timer1 (the Servo library is not needed).
// Keep the robot still for the first second after reset: that is when gravity is measured.

#include <Arduino.h>
#include <Wire.h>

#include "recolab_robot.h"
#include "recolab_net.h"

static const float kGravity = 9.81f;
static const float kAccelPerLsb = 9.81f / 16384.0f;            // +-2 g range
static const float kGyroPerLsb = 3.14159265f / 180.0f / 131.0f;  // +-250 deg/s range
static const uint8_t kCalibrationSamples = 32;

static float inputs[RN_N_IN];
static float outputs[RN_N_OUT > 0 ? RN_N_OUT : 1];
static float gravity[3];
static bool imuOk = false;
static unsigned long nextStep = 0;

// ---- servo pulses (Timer1, prescaler 8: 0.5 us per tick) -------------------------------------------
#if RN_N_SERVOS > 0
static const uint16_t kTicksPerUs = 2;
static volatile uint8_t* servoPort[RN_N_SERVOS];
static uint8_t servoMask[RN_N_SERVOS];
static volatile uint16_t servoTicks[RN_N_SERVOS];
static volatile uint8_t servoSlot = RN_N_SERVOS;  // RN_N_SERVOS = the gap that completes the frame
static uint16_t frameUsed = 0;

// End of slot `servoSlot`: lower its pin, start the next pulse (or the rest of the frame).
ISR(TIMER1_COMPA_vect) {
  if (servoSlot < RN_N_SERVOS) *servoPort[servoSlot] &= (uint8_t)~servoMask[servoSlot];
  servoSlot = (uint8_t)((servoSlot + 1) % (RN_N_SERVOS + 1));
  if (servoSlot < RN_N_SERVOS) {
    const uint16_t w = servoTicks[servoSlot];
    *servoPort[servoSlot] |= servoMask[servoSlot];
    OCR1A += w;
    frameUsed += w;
  } else {
    OCR1A += (uint16_t)(RN_FRAME_US * kTicksPerUs - frameUsed);
    frameUsed = 0;
  }
}

// A continuous-rotation servo (rotator, wheel, wheg) takes the whole pulse range as -full..+full speed.
static uint16_t pulseTicks(uint8_t i, float y) {
  const float span = RN_BYTE(&rn_servo_turns[i]) ? (RN_SERVO_MAX_US - RN_SERVO_CENTER_US)
                                                 : RN_SERVO_RANGE_DEG * RN_SERVO_US_PER_DEG;
  float us = RN_SERVO_CENTER_US + RN_FLOAT(&rn_servo_trim_us[i]) + (2.0f * y - 1.0f) * span;
  if (us < RN_SERVO_MIN_US) us = RN_SERVO_MIN_US;
  if (us > RN_SERVO_MAX_US) us = RN_SERVO_MAX_US;
  return (uint16_t)(us * kTicksPerUs);
}

static void setServo(uint8_t i, float y) {
  const uint16_t ticks = pulseTicks(i, y);
  noInterrupts();
  servoTicks[i] = ticks;
  interrupts();
}

static void startServos() {
  for (uint8_t i = 0; i < RN_N_SERVOS; ++i) {
    const uint8_t pin = RN_BYTE(&rn_servo_pin[i]);
    pinMode(pin, OUTPUT);
    digitalWrite(pin, LOW);
    servoPort[i] = portOutputRegister(digitalPinToPort(pin));
    servoMask[i] = digitalPinToBitMask(pin);
    servoTicks[i] = pulseTicks(i, RN_SERVO_NEUTRAL_OUTPUT);
  }
  noInterrupts();
  TCCR1A = 0;
  TCCR1B = _BV(CS11);
  OCR1A = TCNT1 + 100;
  TIFR1 = _BV(OCF1A);
  TIMSK1 |= _BV(OCIE1A);
  interrupts();
}
#endif

// ---- IMU (MPU-6050) ----------------------------------------------------------------------------------
#if RN_IMU_INPUTS > 0
static bool imuWrite(uint8_t reg, uint8_t value) {
  Wire.beginTransmission(RN_IMU_ADDRESS);
  Wire.write(reg);
  Wire.write(value);
  return Wire.endTransmission() == 0;
}

// Raw accelerations (m/s^2) and rates (rad/s); false if the IMU does not answer.
static bool imuRead(float* acc, float* gyro) {
  Wire.beginTransmission(RN_IMU_ADDRESS);
  Wire.write((uint8_t)0x3B);
  if (Wire.endTransmission(false) != 0) return false;
  if (Wire.requestFrom((uint8_t)RN_IMU_ADDRESS, (uint8_t)14) != 14) return false;
  int16_t raw[7];
  for (uint8_t i = 0; i < 7; ++i) {
    const uint8_t hi = (uint8_t)Wire.read();
    const uint8_t lo = (uint8_t)Wire.read();
    raw[i] = (int16_t)((hi << 8) | lo);
  }
  for (uint8_t i = 0; i < 3; ++i) {
    acc[i] = raw[i] * kAccelPerLsb;
    gyro[i] = raw[4 + i] * kGyroPerLsb;
  }
  return true;
}

static void startImu() {
  Wire.begin();
  imuOk = imuWrite(0x6B, 0x00) && imuWrite(0x1B, 0x00) && imuWrite(0x1C, 0x00);  // wake, +-250 deg/s, +-2 g
  gravity[0] = gravity[1] = 0.0f;
  gravity[2] = kGravity;
  if (!imuOk) return;
  float sum[3] = {0.0f, 0.0f, 0.0f}, acc[3], gyro[3];
  uint8_t n = 0;
  for (uint8_t s = 0; s < kCalibrationSamples; ++s) {
    if (imuRead(acc, gyro)) {
      for (uint8_t i = 0; i < 3; ++i) sum[i] += acc[i];
      ++n;
    }
    delay(20);
  }
  if (n > 0) {
    for (uint8_t i = 0; i < 3; ++i) gravity[i] = sum[i] / n;
  }
}
#endif

// ---- inputs in IoLayout order: ax ay az wx wy wz, then one per sensor -------------------------------
static void readInputs() {
#if RN_IMU_INPUTS > 0
  float acc[3] = {0.0f, 0.0f, 0.0f}, gyro[3] = {0.0f, 0.0f, 0.0f};
  if (imuOk && imuRead(acc, gyro)) {
    for (uint8_t i = 0; i < 3; ++i) acc[i] -= gravity[i];
  } else {
    acc[0] = acc[1] = acc[2] = 0.0f;
  }
  for (uint8_t i = 0; i < 3; ++i) {
    inputs[i] = acc[i];
    inputs[3 + i] = gyro[i];
  }
#endif
#if RN_N_SENSORS > 0
  for (uint8_t s = 0; s < RN_N_SENSORS; ++s) {
    inputs[RN_IMU_INPUTS + s] = analogRead(RN_BYTE(&rn_sensor_channel[s])) / 1023.0f;
  }
#endif
}

void setup() {
  rn_reset();
#if RN_N_SERVOS > 0
  startServos();
#endif
#if RN_IMU_INPUTS > 0
  startImu();
#endif
  nextStep = micros();
}

void loop() {
#ifdef RN_HOLD_NEUTRAL
  return;  // 'make NEUTRAL=1': every servo stays at its neutral position, to mount the horns
#endif
  const unsigned long now = micros();
  if ((long)(now - nextStep) < 0) return;
  nextStep += RN_CONTROL_PERIOD_US;
  readInputs();
  rn_step(inputs, outputs);
#if RN_N_SERVOS > 0
  for (uint8_t i = 0; i < RN_N_SERVOS; ++i) setServo(i, outputs[i]);
#endif
}
)C";

const char* const kMakefile =
    R"MK(# Builds the @NAME@ sketch for the Arduino Leonardo with Debian's arduino-mk (written by ReCoLab).
#   make            -> build-leonardo/@NAME@.hex
#   make upload     -> flash over USB (MONITOR_PORT = /dev/ttyACM0 by default)
#   make NEUTRAL=1 upload -> a sketch that holds every servo at its neutral position (to mount the horns)
BOARD_TAG = leonardo
ARDUINO_DIR ?= /usr/share/arduino
ARDMK_DIR ?= /usr/share/arduino
ARDUINO_LIBS = Wire
TARGET = @NAME@
# Debian 12's avr-gcc 5.4 lacks DECIMAL_DIG, which the Arduino core's WString.cpp needs.
CPPFLAGS += -DDECIMAL_DIG=17
ifdef NEUTRAL
OBJDIR = build-neutral
CPPFLAGS += -DRN_HOLD_NEUTRAL
endif
include $(ARDMK_DIR)/Arduino.mk
)MK";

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
