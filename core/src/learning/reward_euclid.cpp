// SPDX-License-Identifier: GPL-3.0-or-later
// Eq. 5.23: r = −‖goal − position‖, the core's distance to the goal in the floor plane (m).

#include <cmath>

#include "builtin_rewards.hpp"

namespace recolab::learning::detail {

namespace {

class EuclidReward final : public Reward {
 public:
  explicit EuclidReward(const arena::Goal& goal) : gx_(goal.x), gy_(goal.y) {}
  double reward(const sim::Simulation& sim, std::span<const double>) override {
    const sim::CorePose p = sim.corePose();
    return -std::hypot(gx_ - p.x, gy_ - p.y);
  }
  std::string name() const override { return "euclid"; }

 private:
  double gx_, gy_;
};

}  // namespace

std::unique_ptr<Reward> makeEuclidReward(const RewardContext& context) {
  return std::make_unique<EuclidReward>(context.goal);
}

}  // namespace recolab::learning::detail
