// SPDX-License-Identifier: GPL-3.0-or-later
// One evaluation: the control loop that ties a brain to a simulated body.

#include <cmath>

#include "recolab/brain/network.hpp"
#include "recolab/common/error.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::sim {

EvaluationOutcome runEpisode(Simulation& sim, const brain::BrainGenome& brain, const EvaluateOptions& options,
                             StepObserver* observer) {
  brain::Network net(brain);
  if (net.inputCount() != sim.inputCount() || net.outputCount() != sim.motorCount()) {
    throw Error("brain does not match the body: it has " + std::to_string(net.inputCount()) + " inputs and " +
                std::to_string(net.outputCount()) + " outputs, the body " + std::to_string(sim.inputCount()) +
                " sensor values and " + std::to_string(sim.motorCount()) + " motors");
  }
  const SimConfig& config = sim.config();
  const double seconds = options.seconds < 0 ? config.seconds : options.seconds;
  const double period = config.controlPeriod();
  const int controlSteps = static_cast<int>(std::round(seconds / period));

  sim.reset(options.seed);
  net.reset();
  EvaluationOutcome outcome;
  outcome.start = sim.corePose();
  if (options.recordSamples) outcome.recording.samples.reserve(static_cast<std::size_t>(controlSteps));
  if (options.recordFrames) outcome.recording.frames.reserve(static_cast<std::size_t>(controlSteps));
  std::vector<double> outputs(static_cast<std::size_t>(sim.motorCount()), 0.5);
  if (observer) observer->begin(sim);

  for (int k = 0; k < controlSteps; ++k) {
    // Sense, think, act: the brain sees the sensors as they were at the end of the previous period.
    net.step(sim.sensors(), sim.time(), outputs);
    sim.setMotorTargets(outputs);
    std::vector<double> inputs;
    if (options.recordSamples) inputs.assign(sim.sensors().begin(), sim.sensors().end());
    const bool ok = sim.stepControl();
    if (options.recordSamples)
      outcome.recording.samples.push_back(
          {sim.time(), sim.corePose(), std::move(inputs), outputs, sim.jointAngles()});
    if (options.recordFrames) {
      outcome.recording.frames.emplace_back();
      sim.linkPoses(outcome.recording.frames.back());
    }
    if (!ok) break;
    if (observer && !observer->observe(sim)) break;
  }
  outcome.valid = sim.valid();
  outcome.invalidReason = sim.invalidReason();
  outcome.end = sim.corePose();
  outcome.seconds = sim.time();
  return outcome;
}

}  // namespace recolab::sim
