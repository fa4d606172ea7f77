// SPDX-License-Identifier: GPL-3.0-or-later
// Eq. 5.24: σ = the turn the core needs to face the goal (goal bearing minus the core's heading, the yaw of
// its +x axis); r = 0 if |σ| < 10°, −1 if 10° ≤ |σ| ≤ 45°, −10 otherwise.

#include <cmath>

#include "builtin_rewards.hpp"

namespace recolab::learning::detail {

namespace {

class SteerReward final : public Reward {
 public:
  SteerReward(const arena::Goal& goal, std::string note) : gx_(goal.x), gy_(goal.y), note_(std::move(note)) {}
  double reward(const sim::Simulation& sim, std::span<const double>) override {
    const sim::CorePose p = sim.corePose();
    const double bearing = std::atan2(gy_ - p.y, gx_ - p.x);
    return steeringReward(bearing - p.yaw);
  }
  std::string name() const override { return "steer"; }
  std::string note() const override { return note_; }

 private:
  double gx_, gy_;
  std::string note_;
};

}  // namespace

std::unique_ptr<Reward> makeSteerReward(const RewardContext& context, std::string note) {
  return std::make_unique<SteerReward>(context.goal, std::move(note));
}

}  // namespace recolab::learning::detail
