// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The score ∇π/π that OLPOMDP accumulates in its eligibility trace (thesis Algorithm 4 line 12),
/// computed by backpropagation through the network (Eqs. 5.1–5.22). docs/learning.md derives it.
///
/// Feed-forward brains (exact): after a forward step with outputs y_k and targets t_k (Eq. 5.22: 0 if
/// y_k > 0.5, else 1), the score is the gradient with respect to the trained weights of
///
///     ℓ(θ) = E(θ) = ½ Σ_k (t_k − y_k(θ))²      with t held fixed at its value for the current θ,
///
/// i.e. exactly the derivatives of Eqs. 5.12 (hidden → output) and 5.21 (input → hidden), with their sign.
/// We read ℓ as the log-policy of the side each output chose (a_k = [y_k > 0.5], t_k = 1 − a_k): it grows as
/// y_k moves away from the side it did not choose, and its gradient has, output by output, the sign of the
/// Bernoulli score ∇log P(a_k). A central finite difference of ℓ checks this code.
///
/// Recurrent brains (simplified, NOT a gradient): the thesis's §5.2 per-neuron error, "an absolute error at
/// the output injected into the other neurons" with target 1 at the outputs. Output k: e_k = |1 − y_k|;
/// every trained hidden neuron j: e_j = Σ_k e_k. Score of weight W(i, s) = −e_i · g_i y_i (1 − y_i) · ŷ_s,
/// where ŷ are the states the step read (previous step's states, this step's inputs). At an output the sign
/// matches ∂E/∂W for target 1; the hidden terms are the thesis's heuristic.
///
/// Trained weights (θ ∈ R^K): connections present in the genome whose destination is a sigmoid neuron and
/// that the forward pass uses (FFN: input → hidden, hidden → output). Never trained: connections into
/// oscillators (an FFN has none; a recurrent brain may), gains, biases, oscillator parameters.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "recolab/brain/network.hpp"

namespace recolab::learning {

/// Which error model the score uses (follows the brain kind).
enum class ScoreModel {
  Backprop,         ///< feed-forward: exact ∇ℓ, Eqs. 5.12 and 5.21
  SimplifiedError,  ///< recurrent: thesis §5.2 per-neuron injected error (a heuristic)
};

/// θ's layout for one network and the score computation. Build once per robot; compute() allocates nothing.
class PolicyGradient {
 public:
  explicit PolicyGradient(const brain::Network& net);

  ScoreModel model() const { return model_; }
  /// K, the number of trained weights.
  int size() const { return static_cast<int>(dest_.size()); }
  /// Weight k is W(dest(k), src(k)) of the network (row = destination neuron, column = source).
  int dest(int k) const { return dest_[static_cast<std::size_t>(k)]; }
  int src(int k) const { return src_[static_cast<std::size_t>(k)]; }

  /// θ from the network's weights, and back (size K).
  void readTheta(const brain::Network& net, Eigen::VectorXd& theta) const;
  void writeTheta(const Eigen::VectorXd& theta, brain::Network& net) const;

  /// Call just before net.step(inputs, ...): remembers the states the step will read (needed for recurrent
  /// brains, whose step reads the previous states).
  void beforeStep(const brain::Network& net, std::span<const double> inputs);
  /// Call just after net.step: writes the score for that step into `score` (size K) and the targets used
  /// into targets(). No allocation.
  void compute(const brain::Network& net, Eigen::VectorXd& score);

  /// Feed-forward (Backprop) only — the same backpropagation for given targets: after net.step, writes
  ///     ∇θ [ factor · ½ Σ_k (t_k − y_k(θ))² ]      (t = `targets`, size outputCount(), held fixed)
  /// into `score`, and `targets` into targets(). compute() is this with the Eq. 5.22 targets and factor 1;
  /// the stochastic method's ∇θ log π(a|s) of a Gaussian policy N(y, σ²) is this with t = a and
  /// factor = −1/σ². No allocation. Throws Error for a recurrent network (no exact gradient).
  void computeFor(const brain::Network& net, const Eigen::VectorXd& targets, double factor,
                  Eigen::VectorXd& score);

  /// Targets t_k of the last compute(), one per output (Eq. 5.22; all 1 for SimplifiedError).
  const Eigen::VectorXd& targets() const { return targets_; }

  /// Eq. 5.22: 0 if the output is above one half, else 1.
  static double target(double y) { return y > kTargetThreshold ? 0.0 : 1.0; }
  static constexpr double kTargetThreshold = 0.5;

 private:
  // Backprop of factor · ½ Σ (targets_ − y)² into score (targets_ already set).
  void backprop(const brain::Network& net, double factor, Eigen::VectorXd& score);

  ScoreModel model_;
  int nIn_, nHidden_, nOut_;
  std::vector<int> dest_, src_;
  std::vector<unsigned char> trainedDest_;  // per neuron: a sigmoid neuron with at least one trained weight
  Eigen::VectorXd sources_;                 // ŷ: the state vector the step's net inputs were computed from
  Eigen::VectorXd delta_;  // per neuron: ∂ℓ/∂x (Backprop) or the signed injected error term
  Eigen::VectorXd targets_;
};

/// ½ Σ_k (t_k − y_k)² for the network's current outputs and the given targets (Eq. 5.1).
double outputError(const brain::Network& net, const Eigen::VectorXd& targets);

}  // namespace recolab::learning
