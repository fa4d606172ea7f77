// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The built-in rewards (one file each); reward.cpp lists them in the registry. Private to the learning area.

#include <memory>
#include <string>

#include "recolab/learning/reward.hpp"

namespace recolab::learning::detail {

std::unique_ptr<Reward> makeEuclidReward(const RewardContext& context);
/// `note` explains why steer is used when another reward was asked for (empty otherwise).
std::unique_ptr<Reward> makeSteerReward(const RewardContext& context, std::string note = {});
std::unique_ptr<Reward> makeSensorReward(const RewardContext& context);

}  // namespace recolab::learning::detail
