// SPDX-License-Identifier: GPL-3.0-or-later
// The score ∇π/π by backpropagation (feed-forward) or the thesis's injected per-neuron error (recurrent).
// Loops rather than Eigen expressions on purpose: the sizes are tiny (tens of neurons) and explicit loops
// make it obvious nothing is allocated.

#include "recolab/learning/gradient.hpp"

#include <cmath>

#include "recolab/common/error.hpp"

namespace recolab::learning {

namespace {

// dy/dx of y = 1/(1+exp(-g(x-b))), written with the output itself (Eq. 5.9).
double sigmoidSlope(double y, double gain) {
  return gain * y * (1.0 - y);
}

}  // namespace

PolicyGradient::PolicyGradient(const brain::Network& net)
    : model_(net.kind() == brain::BrainKind::FeedForward ? ScoreModel::Backprop
                                                         : ScoreModel::SimplifiedError),
      nIn_(net.inputCount()),
      nHidden_(net.hiddenCount()),
      nOut_(net.outputCount()) {
  const int n = net.size();
  const Eigen::MatrixXd& mask = net.mask();
  trainedDest_.assign(static_cast<std::size_t>(n), 0);
  const int firstOut = nIn_ + nHidden_;
  for (int d = nIn_; d < n; ++d) {
    if (net.isOscillator(d)) continue;  // oscillators ignore their inputs: nothing to train
    const bool hiddenDest = d < firstOut;
    for (int s = 0; s < n; ++s) {
      if (mask(d, s) == 0.0) continue;
      if (model_ == ScoreModel::Backprop) {
        // Only the weights the layered forward pass reads: input → hidden and hidden → output.
        const bool used = hiddenDest ? s < nIn_ : (s >= nIn_ && s < firstOut);
        if (!used) continue;
      }
      dest_.push_back(d);
      src_.push_back(s);
      trainedDest_[static_cast<std::size_t>(d)] = 1;
    }
  }
  sources_ = Eigen::VectorXd::Zero(n);
  delta_ = Eigen::VectorXd::Zero(n);
  targets_ = Eigen::VectorXd::Zero(nOut_);
}

void PolicyGradient::readTheta(const brain::Network& net, Eigen::VectorXd& theta) const {
  theta.resize(size());
  const Eigen::MatrixXd& w = net.weights();
  for (int k = 0; k < size(); ++k) theta[k] = w(dest(k), src(k));
}

void PolicyGradient::writeTheta(const Eigen::VectorXd& theta, brain::Network& net) const {
  Eigen::MatrixXd& w = net.mutableWeights();
  for (int k = 0; k < size(); ++k) w(dest(k), src(k)) = theta[k];
}

void PolicyGradient::beforeStep(const brain::Network& net, std::span<const double> inputs) {
  if (model_ != ScoreModel::SimplifiedError) return;
  // A recurrent step reads the previous states, with this step's inputs in the input slots.
  const Eigen::VectorXd& y = net.activations();
  for (int i = 0; i < net.size(); ++i) sources_[i] = y[i];
  for (int i = 0; i < nIn_; ++i)
    sources_[i] = i < static_cast<int>(inputs.size()) ? inputs[static_cast<std::size_t>(i)] : 0.0;
}

void PolicyGradient::compute(const brain::Network& net, Eigen::VectorXd& score) {
  const Eigen::VectorXd& y = net.activations();
  const Eigen::VectorXd& gain = net.gain();
  const int firstOut = nIn_ + nHidden_;

  if (model_ == ScoreModel::Backprop) {
    // Eq. 5.22 targets, then the exact gradient of ½ Σ (t − y)².
    for (int k = 0; k < nOut_; ++k) targets_[k] = target(y[firstOut + k]);
    backprop(net, 1.0, score);
    return;
  }
  // Thesis §5.2 simplification (a heuristic, not a gradient): target 1 at every output; each output's
  // absolute error |1 − y_k| drives its own weights, and their sum is injected into every hidden neuron.
  delta_.setZero();
  double injected = 0.0;
  for (int k = 0; k < nOut_; ++k) {
    const int i = firstOut + k;
    targets_[k] = 1.0;
    const double e = std::abs(1.0 - y[i]);
    injected += e;
    if (trainedDest_[static_cast<std::size_t>(i)]) delta_[i] = -e * sigmoidSlope(y[i], gain[i]);
  }
  for (int j = nIn_; j < firstOut; ++j) {
    if (trainedDest_[static_cast<std::size_t>(j)]) delta_[j] = -injected * sigmoidSlope(y[j], gain[j]);
  }
  // ∂/∂W(d, s) = δ_d · ŷ_s   (Eqs. 5.5, 5.15), ŷ from beforeStep().
  for (int k = 0; k < size(); ++k) score[k] = delta_[dest(k)] * sources_[src(k)];
}

void PolicyGradient::computeFor(const brain::Network& net, const Eigen::VectorXd& targets, double factor,
                                Eigen::VectorXd& score) {
  if (model_ != ScoreModel::Backprop)
    throw Error("an exact gradient needs a feed-forward brain (recurrent brains use the simplified error)");
  for (int k = 0; k < nOut_; ++k) targets_[k] = targets[k];
  backprop(net, factor, score);
}

void PolicyGradient::backprop(const brain::Network& net, double factor, Eigen::VectorXd& score) {
  const Eigen::VectorXd& y = net.activations();
  const Eigen::VectorXd& gain = net.gain();
  const int firstOut = nIn_ + nHidden_;
  const int n = net.size();
  delta_.setZero();
  // The layered step read this step's own states: inputs for the hidden layer, hidden for the outputs.
  for (int i = 0; i < n; ++i) sources_[i] = y[i];
  // Output layer: δ_k = ∂(factor·E)/∂x_k = factor (y_k − t_k) · g_k y_k (1 − y_k)   (Eqs. 5.9, 5.11).
  // (factor 1 multiplies exactly: the thesis's score is bit-identical to the code before computeFor.)
  for (int k = 0; k < nOut_; ++k) {
    const int i = firstOut + k;
    delta_[i] = factor * (y[i] - targets_[k]) * sigmoidSlope(y[i], gain[i]);
  }
  // Hidden layer: δ_j = g_j y_j (1 − y_j) · Σ_k w_jk δ_k   (Eqs. 5.17–5.20); oscillators have no δ.
  const Eigen::MatrixXd& w = net.weights();
  for (int j = nIn_; j < firstOut; ++j) {
    if (!trainedDest_[static_cast<std::size_t>(j)]) continue;
    double back = 0.0;
    for (int i = firstOut; i < n; ++i) back += w(i, j) * delta_[i];
    delta_[j] = back * sigmoidSlope(y[j], gain[j]);
  }
  // ∂/∂W(d, s) = δ_d · ŷ_s   (Eqs. 5.5, 5.15).
  for (int k = 0; k < size(); ++k) score[k] = delta_[dest(k)] * sources_[src(k)];
}

double outputError(const brain::Network& net, const Eigen::VectorXd& targets) {
  const Eigen::VectorXd& y = net.activations();
  const int firstOut = net.inputCount() + net.hiddenCount();
  double e = 0.0;
  for (int k = 0; k < net.outputCount(); ++k) {
    const double d = targets[k] - y[firstOut + k];
    e += 0.5 * d * d;
  }
  return e;
}

}  // namespace recolab::learning
