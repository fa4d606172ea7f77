// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Per-step rewards for lifetime learning (thesis Eqs. 5.23–5.25): a small interface and a registry
/// (recolab/common/registry.hpp), so a new reward is one file in core/src/learning plus one entry in the
/// built-in list (reward.cpp), or a registerReward() call (tests, plugins).
///
/// Thread safety: makeReward() and rewardNames() may be called from any thread; registerReward() takes a
/// lock too, but register before starting parallel evaluations so every thread sees the same set. Each
/// Reward object belongs to one learning run (one thread).

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/body/body.hpp"
#include "recolab/common/registry.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::learning {

/// Where one IR distance sensor looks, in the core's frame (robot frame, all joints at zero).
struct IrSensorDirection {
  std::string partId;
  double azimuth = 0.0;    ///< rad, angle of the look direction's horizontal projection from the core's +x
  double elevation = 0.0;  ///< rad, angle of the look direction above the horizontal plane
  bool operator==(const IrSensorDirection&) const = default;
};
/// Every IR sensor of `body` in pre-order (IoLayout order), from body::assemble and the sensor frames.
std::vector<IrSensorDirection> irSensorDirections(const body::Body& body);

/// What a reward may know about the learning run, fixed for all episodes.
struct RewardContext {
  arena::Goal goal;
  /// The robot's IR sensors; empty if it has none *or* the body is unknown (then `bodyKnown` is false).
  std::vector<IrSensorDirection> irSensors;
  bool bodyKnown = false;
  int motors = 0;
};

/// One reward function for one learning run. begin() is called after every episode reset; reward() after
/// each control step, with the motor outputs u_t that were applied during it. reward() must not allocate.
/// (One virtual call per control step, not per body: off the physics hot path.)
class Reward {
 public:
  virtual ~Reward() = default;
  virtual void begin(const sim::Simulation& sim) { (void)sim; }
  /// r(i_{t+1}): the reward for the state reached after the step.
  virtual double reward(const sim::Simulation& sim, std::span<const double> outputs) = 0;
  /// The reward actually computed (e.g. "steer" when "sensor" had to fall back), and why it differs.
  virtual std::string name() const = 0;
  virtual std::string note() const { return {}; }
};

using RewardFactory = std::function<std::unique_ptr<Reward>(const RewardContext&)>;

struct RewardInfo {
  std::string name;
  std::string summary;  ///< one line for --help
  RewardFactory make;
};

/// Every reward: the built-in ones in the order of their equations (euclid, steer, sensor), then those
/// registered later.
const Registry<RewardInfo>& rewardRegistry();
/// Adds a reward (replacing one of the same name, in its place). Returns true.
bool registerReward(RewardInfo info);
/// The reward named `name`, or nullopt.
std::optional<RewardInfo> findReward(const std::string& name);
/// Creates the reward `name` for one learning run; throws Error naming the known rewards if unknown.
std::unique_ptr<Reward> makeReward(const std::string& name, const RewardContext& context);

/// Steering thresholds shared by Eqs. 5.24 and 5.25.
inline constexpr double kSteerAlignedDeg = 10.0;  ///< |angle| below this: reward 0
inline constexpr double kSteerCloseDeg = 45.0;    ///< |angle| up to this: reward −1
inline constexpr double kSteerCloseReward = -1.0;
inline constexpr double kSteerFarReward = -10.0;  ///< beyond kSteerCloseDeg
/// Eqs. 5.24/5.25 for an angle in radians (any value; wrapped to (−π, π] first).
double steeringReward(double angleRad);
/// `a` wrapped to (−π, π].
double wrapAngle(double a);

}  // namespace recolab::learning
