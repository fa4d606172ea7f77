// SPDX-License-Identifier: GPL-3.0-or-later
// The reward registry, the steering-reward thresholds shared by Eqs. 5.24/5.25, and IR sensor directions.

#include "recolab/learning/reward.hpp"

#include <cmath>
#include <numbers>

#include "builtin_rewards.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/common/error.hpp"

namespace recolab::learning {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Built-in rewards are listed here rather than self-registered: the core is a static library, and the
// linker would drop a reward file that nothing references (recolab/common/registry.hpp). In the order of
// the thesis's equations, which is the order users are offered them.
Registry<RewardInfo>& registry() {
  static Registry<RewardInfo> r(
      "reward",
      {
          {"euclid", "r = -(distance from the core to the goal), m (Eq. 5.23)", detail::makeEuclidReward},
          {"steer",
           "0 / -1 / -10 when the turn needed to face the goal is < 10 / <= 45 / > 45 degrees (Eq. 5.24)",
           [](const RewardContext& c) { return detail::makeSteerReward(c); }},
          {"sensor",
           "as steer, for the angle between the direction of motion and the closest IR sensor (Eq. 5.25; "
           "steer without IR sensors)",
           detail::makeSensorReward},
      });
  return r;
}

}  // namespace

double wrapAngle(double a) {
  const double twoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a, twoPi);
  if (a > std::numbers::pi) a -= twoPi;
  if (a <= -std::numbers::pi) a += twoPi;
  return a;
}

double steeringReward(double angleRad) {
  const double deg = std::abs(wrapAngle(angleRad)) * kRadToDeg;
  if (deg < kSteerAlignedDeg) return 0.0;
  if (deg <= kSteerCloseDeg) return kSteerCloseReward;
  return kSteerFarReward;
}

std::vector<IrSensorDirection> irSensorDirections(const body::Body& body) {
  std::vector<IrSensorDirection> out;
  const body::Assembly assembly = body::assemble(body);
  for (const auto& part : assembly.parts) {
    if (part.node->type != body::PartType::IrSensor) continue;
    // The sensor looks along +x of its sensor frame; the core's frame is the robot frame.
    const Eigen::Vector3d look = (part.pose * part.geometry.sensorFrame).linear().col(0);
    out.push_back({part.node->id, std::atan2(look.y(), look.x()),
                   std::atan2(look.z(), std::hypot(look.x(), look.y()))});
  }
  return out;
}

const Registry<RewardInfo>& rewardRegistry() {
  return registry();
}

bool registerReward(RewardInfo info) {
  return registry().add(std::move(info));
}

std::optional<RewardInfo> findReward(const std::string& name) {
  return registry().find(name);
}

std::vector<std::string> rewardNames() {
  return registry().names();
}

std::unique_ptr<Reward> makeReward(const std::string& name, const RewardContext& context) {
  return registry().get(name).make(context);
}

}  // namespace recolab::learning
