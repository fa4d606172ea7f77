// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The controller for the physical robot: an Arduino Leonardo sketch directory generated from a
/// robot (SPEC §8). The sketch is `<name>.ino` (fixed firmware: servo pulse generator on Timer1, MPU-6050
/// over I2C, analog sensors, a fixed-rate control loop), `recolab_robot.h` (generated: network tables in
/// PROGMEM and the pin map), `recolab_net.h` (the network step in plain C, the same mathematics as
/// brain::Network::step, in float) and a `Makefile` for Debian's arduino-mk.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "recolab/body/parts.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::exporter {

/// Which Leonardo pins the robot's servos and sensors use. The defaults are RoboGen's own order
/// (src/arduino/ArduinoNNConfiguration.h: D9, D10, D5, D6, D11, D13, then its ROLL = D16 and PITCH = D14;
/// analog A0..A3), which avoids D0/D1 (serial) and D2/D3 (I2C SDA/SCL, taken by the IMU).
struct PinMap {
  std::vector<int> servoPins{9, 10, 5, 6, 11, 13, 16, 14};  ///< digital pins, one per motor (pre-order)
  std::vector<int> sensorChannels{0, 1, 2, 3};  ///< analog inputs A0.., one per sensor (pre-order)
  bool operator==(const PinMap&) const = default;
};

/// Leonardo pins the firmware itself uses; a PinMap that names them is rejected.
inline constexpr int kSerialRxPin = 0, kSerialTxPin = 1, kI2cSdaPin = 2, kI2cSclPin = 3;
inline constexpr int kLeonardoDigitalPins = 24;     ///< D0..D23 (A0..A5 are D18..D23)
inline constexpr int kLeonardoAnalogChannels = 12;  ///< A0..A11
/// What the Leonardo (ATmega32U4) leaves a sketch: 32 KB flash minus the 4 KB bootloader, 2.5 KB RAM.
inline constexpr long kLeonardoFlashBytes = 28'672;
inline constexpr long kLeonardoRamBytes = 2'560;

inline constexpr double kMaxServoTrimUs = 200.0;

struct ArduinoOptions {
  double actuationHz = 25.0;    ///< control (brain + servo target) rate, Hz: pass the SimConfig's
  double servoRangeDeg = 45.0;  ///< network output [0,1] maps to [−range, +range] degrees (SimConfig servo)
  PinMap pins;
  /// Per-servo calibration, µs added to every pulse of the servo (in pin-map order, the motors in
  /// pre-order; missing entries are 0): the pulse that really centres a servo, as RoboGen's per-servo
  /// offsets do. At most ±kMaxServoTrimUs.
  std::vector<double> servoTrimUs;
  bool operator==(const ArduinoOptions&) const = default;
};

/// The pins given to each motor and sensor part, in IoLayout order.
struct PinAssignment {
  struct Servo {
    std::string partId;
    int pin = 0;
  };
  struct Sensor {
    std::string partId;
    body::PartType type = body::PartType::LightSensor;
    int channel = 0;  ///< analog channel (A<channel>)
  };
  std::vector<Servo> servos;
  std::vector<Sensor> sensors;
};

/// Assigns pins in IoLayout order. Throws Error naming the robot and the first part that gets no pin (more
/// servos or sensors than the map has pins), or the bad pin of an invalid map (duplicate, out of range,
/// or one the firmware needs).
PinAssignment assignPins(const robot::Robot& robot, const PinMap& pins);

/// One generated file of the sketch directory.
struct SketchFile {
  std::string name;  ///< file name inside the sketch directory
  std::string text;
};

/// The sketch files for `robot`, named after `name` (a file-name-safe robot name). Throws Error if the
/// brain does not match the body, a parameter is not finite, or pins cannot be assigned.
std::vector<SketchFile> generateSketch(const robot::Robot& robot, const std::string& name,
                                       const ArduinoOptions& options);

/// Writes generateSketch() into `dir` (created). Returns the files written.
std::vector<std::filesystem::path> writeSketch(const std::filesystem::path& dir, const robot::Robot& robot,
                                               const std::string& name, const ArduinoOptions& options);

/// The servo law of the sketch, as the firmware applies it (the same constants it is generated with):
/// network output y ∈ [0, 1] -> target angle (2y − 1) · servoRangeDeg, the simulator's target for the joint.
double servoAngleDeg(double output, const ArduinoOptions& options);
/// Target angle (degrees, 0 = the joint's zero) -> pulse width in µs with the servo's trim added, clamped to
/// the servo's 1–2 ms.
double servoPulseUs(double angleDeg, double trimUs = 0.0);
/// The trim of servo `index` (pin-map order): options.servoTrimUs[index], or 0.
double servoTrimUs(const ArduinoOptions& options, std::size_t index);
/// The network output at which the servo law gives the joint's zero angle (solved from servoAngleDeg), the
/// position to set a servo horn at before mounting it.
double servoNeutralOutput(const ArduinoOptions& options);

/// Flash and RAM of a built sketch against the Leonardo's limits.
struct FirmwareSize {
  bool measured = false;
  std::string why;  ///< when not measured: what is missing (names the Debian packages) or what failed
  long flashBytes = 0, ramBytes = 0;  ///< text + data, data + bss (avr-size)
  long flashLimit = kLeonardoFlashBytes, ramLimit = kLeonardoRamBytes;
  bool fits() const { return measured && flashBytes <= flashLimit && ramBytes <= ramLimit; }
  /// One line: "flash 11,402 of 28,672 bytes (39.8%), RAM 598 of 2,560 bytes (23.4%)", or why not.
  std::string describe() const;
};

/// Builds the sketch in `dir` (written by writeSketch with `name`) with Debian's arduino-mk (`make`) and
/// reads its size with `avr-size`. Without the toolchain, or if the build fails, `measured` is false and
/// `why` says what is missing or the build's last error line.
FirmwareSize measureFirmware(const std::filesystem::path& dir, const std::string& name);

/// Parses avr-size's Berkeley output ("text data bss dec hex filename" and one row): flash = text + data,
/// RAM = data + bss. Throws Error naming what is missing if the text is not that.
std::pair<long, long> parseAvrSize(const std::string& text);

/// The fixed plain-C network step (`recolab_net.h`), also compiled by the host tests.
const char* networkStepHeader();

}  // namespace recolab::exporter
