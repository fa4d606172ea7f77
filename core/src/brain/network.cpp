// SPDX-License-Identifier: GPL-3.0-or-later
// The runnable network: dense matrices built once per genome; step() only does fixed-size arithmetic.

#include "recolab/brain/network.hpp"

#include <cmath>
#include <map>
#include <numbers>

#include "recolab/common/error.hpp"

namespace recolab::brain {

namespace {

double sigmoid(double x, double gain, double bias) {
  return 1.0 / (1.0 + std::exp(-gain * (x - bias)));
}

double oscillator(double t, double period, double phase, double gain) {
  return 0.5 + 0.5 * gain * std::sin(2.0 * std::numbers::pi / period * (t - period * phase));
}

}  // namespace

Network::Network(const BrainGenome& genome) : kind_(genome.kind) {
  if (auto r = checkBrain(genome)) throw Error("cannot build a network: " + *r);
  nIn_ = genome.count(Layer::Input);
  nHidden_ = genome.count(Layer::Hidden);
  nOut_ = genome.count(Layer::Output);
  const int n = size();
  w_ = Eigen::MatrixXd::Zero(n, n);
  mask_ = Eigen::MatrixXd::Zero(n, n);
  y_ = yPrev_ = x_ = Eigen::VectorXd::Zero(n);
  bias_ = gain_ = period_ = phase_ = Eigen::VectorXd::Zero(n);
  oscillator_.assign(static_cast<std::size_t>(n), 0);
  std::map<std::string, int> index;
  for (int i = 0; i < n; ++i) {
    const Neuron& ne = genome.neurons[static_cast<std::size_t>(i)];
    index[ne.id] = i;
    bias_[i] = ne.bias;
    gain_[i] = ne.gain;
    period_[i] = ne.period;
    phase_[i] = ne.phaseOffset;
    oscillator_[static_cast<std::size_t>(i)] = ne.type == NeuronType::Oscillator ? 1 : 0;
  }
  for (const auto& k : genome.connections) {
    const int src = index.at(k.src), dest = index.at(k.dest);
    w_(dest, src) = k.weight;
    mask_(dest, src) = 1.0;
    connIndex_.push_back(dest * n + src);
  }
}

void Network::reset() {
  y_.setZero();
  yPrev_.setZero();
  x_.setZero();
}

void Network::step(std::span<const double> inputs, double t, std::span<double> outputs) {
  const int n = size();
  for (int i = 0; i < nIn_; ++i) {
    const double v = i < static_cast<int>(inputs.size()) ? inputs[static_cast<std::size_t>(i)] : 0.0;
    y_[i] = v;
    x_[i] = v;
  }
  auto activate = [&](int i) {
    y_[i] = oscillator_[static_cast<std::size_t>(i)] ? oscillator(t, period_[i], phase_[i], gain_[i])
                                                     : sigmoid(x_[i], gain_[i], bias_[i]);
  };
  if (kind_ == BrainKind::Recurrent) {
    // Synchronous update: every non-input sees the previous states, with this step's inputs.
    yPrev_ = y_;
    x_.tail(n - nIn_).noalias() = w_.bottomRows(n - nIn_) * yPrev_;
    for (int i = nIn_; i < n; ++i) activate(i);
  } else {
    // Layered: hidden from inputs, then outputs from hidden, in the same step.
    x_.segment(nIn_, nHidden_).noalias() = w_.block(nIn_, 0, nHidden_, nIn_) * y_.head(nIn_);
    for (int i = nIn_; i < nIn_ + nHidden_; ++i) activate(i);
    x_.tail(nOut_).noalias() = w_.block(nIn_ + nHidden_, nIn_, nOut_, nHidden_) * y_.segment(nIn_, nHidden_);
    for (int i = nIn_ + nHidden_; i < n; ++i) activate(i);
  }
  const std::size_t m = std::min(outputs.size(), static_cast<std::size_t>(nOut_));
  for (std::size_t k = 0; k < m; ++k) outputs[k] = y_[nIn_ + nHidden_ + static_cast<int>(k)];
}

void Network::writeWeightsTo(BrainGenome& genome) const {
  const int n = size();
  for (std::size_t k = 0; k < connIndex_.size() && k < genome.connections.size(); ++k) {
    genome.connections[k].weight = w_(connIndex_[k] / n, connIndex_[k] % n);
  }
}

}  // namespace recolab::brain
