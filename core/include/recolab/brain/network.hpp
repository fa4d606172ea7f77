// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The compiled, runnable network: dense Eigen matrices built once from a BrainGenome, stepped
/// without allocation. Neuron order is the genome's (inputs, hidden, outputs).

#include <Eigen/Core>
#include <span>

#include "recolab/brain/brain.hpp"

namespace recolab::brain {

class Network {
 public:
  explicit Network(const BrainGenome& genome);

  BrainKind kind() const { return kind_; }
  int inputCount() const { return nIn_; }
  int hiddenCount() const { return nHidden_; }
  int outputCount() const { return nOut_; }
  int size() const { return nIn_ + nHidden_ + nOut_; }

  /// Sets every neuron state to 0 (start of an episode).
  void reset();

  /// One control step at time `t` (s). Recurrent: every non-input neuron i computes
  /// x_i = Σ_j W(i,j) y_j over the previous step's states (inputs already set to `inputs`), all updated
  /// synchronously. Feed-forward: hidden from inputs, then outputs from hidden, in the same step.
  /// Sigmoid: y = 1/(1+exp(-gain (x − bias))); oscillator: 0.5 + gain/2 · sin(2π/period · (t −
  /// period·phase)). Writes outputCount() values in [0,1]. No allocation.
  void step(std::span<const double> inputs, double t, std::span<double> outputs);

  /// W(dest, src) for every pair; entries without a genome connection are 0 and have mask 0.
  const Eigen::MatrixXd& weights() const { return w_; }
  Eigen::MatrixXd& mutableWeights() { return w_; }
  const Eigen::MatrixXd& mask() const { return mask_; }
  /// Neuron states y after the last step, and net inputs x (before the activation).
  const Eigen::VectorXd& activations() const { return y_; }
  const Eigen::VectorXd& netInputs() const { return x_; }
  const Eigen::VectorXd& bias() const { return bias_; }
  const Eigen::VectorXd& gain() const { return gain_; }
  /// True for oscillator neurons.
  bool isOscillator(int i) const { return oscillator_[static_cast<std::size_t>(i)] != 0; }

  /// Copies the current weights back into the genome's connections (Lamarckian write-back).
  void writeWeightsTo(BrainGenome& genome) const;

 private:
  BrainKind kind_;
  int nIn_ = 0, nHidden_ = 0, nOut_ = 0;
  Eigen::MatrixXd w_, mask_;
  Eigen::VectorXd y_, yPrev_, x_, bias_, gain_, period_, phase_;
  std::vector<unsigned char> oscillator_;
  std::vector<int> connIndex_;  // genome connection k -> flat index dest*size+src
};

}  // namespace recolab::brain
