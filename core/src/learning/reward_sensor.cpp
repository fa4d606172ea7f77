// SPDX-License-Identifier: GPL-3.0-or-later
// Eq. 5.25: as Eq. 5.24, with η the turn needed to make the robot move the way one of its IR sensors looks,
// so that the sensor sees what lies ahead and its reading becomes meaningful to the controller.
//
// The rule (the thesis gives only "the sensor closest to the direction of motion, frontal sensors
// preferred"):
// - direction of motion: the core's displacement over the last control step, if it moved faster than
//   kMovingSpeed; otherwise the core's heading (+x), so a robot standing still is judged by where it faces;
// - usable sensors: IR sensors whose look direction is within kMaxElevationDeg of horizontal (one looking at
//   the floor or the sky has no meaningful direction in the plane);
// - frontal sensors (azimuth within ±90° of the core's +x) are preferred: if any is usable, only those are
//   candidates; otherwise all usable sensors are;
// - among the candidates, the one whose look direction is closest to the direction of motion is chosen, and
//   η is the angle from the direction of motion to it.
// A robot without a usable IR sensor (or whose body is unknown) gets Eq. 5.24 instead, with a note.

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "builtin_rewards.hpp"

namespace recolab::learning::detail {

namespace {

constexpr double kMovingSpeed = 0.01;      // m/s: slower than this counts as standing still
constexpr double kMaxElevationDeg = 60.0;  // a sensor looking steeper than this has no planar direction
constexpr double kFrontalDeg = 90.0;       // |azimuth| up to this: a frontal sensor
constexpr double kDegToRad = std::numbers::pi / 180.0;

class SensorReward final : public Reward {
 public:
  explicit SensorReward(std::vector<double> azimuths) : azimuths_(std::move(azimuths)) {}

  void begin(const sim::Simulation& sim) override {
    const sim::CorePose p = sim.corePose();
    px_ = p.x;
    py_ = p.y;
    const sim::SimConfig& c = sim.config();
    // Multiplied in this order (not kMovingSpeed * controlPeriod()), which keeps stored runs' rounding.
    minStep_ = kMovingSpeed * c.stepsPerControl() * c.timeStep;
  }

  double reward(const sim::Simulation& sim, std::span<const double>) override {
    const sim::CorePose p = sim.corePose();
    const double dx = p.x - px_, dy = p.y - py_;
    px_ = p.x;
    py_ = p.y;
    // Direction of motion in the core's frame (0 = straight ahead).
    const double motion = std::hypot(dx, dy) > minStep_ ? wrapAngle(std::atan2(dy, dx) - p.yaw) : 0.0;
    double eta = std::numeric_limits<double>::infinity();
    for (double a : azimuths_) {
      const double d = wrapAngle(a - motion);
      if (std::abs(d) < std::abs(eta)) eta = d;
    }
    return steeringReward(eta);
  }

  std::string name() const override { return "sensor"; }

 private:
  std::vector<double> azimuths_;  // candidate sensors' azimuths in the core frame, rad
  double px_ = 0.0, py_ = 0.0, minStep_ = 0.0;
};

}  // namespace

std::unique_ptr<Reward> makeSensorReward(const RewardContext& context) {
  if (!context.bodyKnown)
    return makeSteerReward(
        context, "sensor reward needs the robot's body to find its IR sensors; used steer (Eq. 5.24)");
  std::vector<double> frontal, all;
  for (const auto& s : context.irSensors) {
    if (std::abs(s.elevation) > kMaxElevationDeg * kDegToRad) continue;
    all.push_back(s.azimuth);
    if (std::abs(s.azimuth) <= kFrontalDeg * kDegToRad) frontal.push_back(s.azimuth);
  }
  if (all.empty()) {
    const char* why = context.irSensors.empty()
                          ? "the robot has no IR sensor"
                          : "no IR sensor of the robot looks within 60 degrees of horizontal";
    return makeSteerReward(context, std::string(why) + "; sensor reward fell back to steer (Eq. 5.24)");
  }
  return std::make_unique<SensorReward>(frontal.empty() ? all : frontal);
}

}  // namespace recolab::learning::detail
