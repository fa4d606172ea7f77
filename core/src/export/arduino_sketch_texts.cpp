// SPDX-License-Identifier: GPL-3.0-or-later
// The sketch's fixed texts: the network step (recolab_net.h), the firmware (@NAME@.ino) and its Makefile,
// kept here as raw strings so an installed recolab-cli needs no template files; only recolab_robot.h is
// generated (arduino.cpp).

#include "export/arduino_sketch_texts.hpp"

namespace recolab::exporter::detail {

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

}  // namespace recolab::exporter::detail
