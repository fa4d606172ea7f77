// SPDX-License-Identifier: GPL-3.0-or-later
// The runnable network against hand-computed values, and a check that step() does not allocate (global
// operator new is replaced in this test binary to count allocations: support/allocation_counter.hpp).

#include "recolab/brain/network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/fixtures.hpp"

namespace recolab::brain {
namespace {

using test::kTight;

Neuron neuron(std::string id, Layer layer, NeuronType type, double bias = 0.0, double gain = 1.0) {
  Neuron n;
  n.id = std::move(id);
  n.layer = layer;
  n.type = type;
  n.bodyPartId = layer == Layer::Hidden ? "" : "P";
  n.bias = bias;
  n.gain = gain;
  return n;
}

double sig(double x, double g, double b) {
  return 1.0 / (1.0 + std::exp(-g * (x - b)));
}

TEST(Network, SigmoidWithGainAndBias) {
  BrainGenome g;
  g.neurons = {neuron("i", Layer::Input, NeuronType::Linear),
               neuron("o", Layer::Output, NeuronType::Sigmoid, 0.5, 2.0)};
  g.connections = {{"i", "o", 2.0}, {"o", "o", 0.0}};
  Network net(g);
  double in = 1.0, out = 0.0;
  net.step({&in, 1}, 0.0, {&out, 1});
  // x = 2 * 1 = 2; y = 1 / (1 + exp(-2 (2 - 0.5))) = 1 / (1 + e^-3).
  EXPECT_NEAR(out, 0.9525741268224334, kTight);
  EXPECT_NEAR(net.netInputs()[1], 2.0, kTight);
}

TEST(Network, OscillatorFormula) {
  BrainGenome g;
  Neuron o = neuron("o", Layer::Output, NeuronType::Oscillator, 0.0, 0.8);
  o.period = 2.0;
  o.phaseOffset = 0.25;
  g.neurons = {neuron("i", Layer::Input, NeuronType::Linear), o};
  g.connections = {{"i", "o", 3.0}};  // ignored by the oscillator
  Network net(g);
  double in = 5.0, out = 0.0;
  // t = 1: 0.5 + 0.4 sin(2π/2 (1 − 0.5)) = 0.5 + 0.4 sin(π/2) = 0.9.
  net.step({&in, 1}, 1.0, {&out, 1});
  EXPECT_NEAR(out, 0.9, kTight);
  // t = 0: 0.5 + 0.4 sin(π (−0.5)) = 0.1.
  net.step({&in, 1}, 0.0, {&out, 1});
  EXPECT_NEAR(out, 0.1, kTight);
  // t = 0.5: sin(0) -> 0.5.
  net.step({&in, 1}, 0.5, {&out, 1});
  EXPECT_NEAR(out, 0.5, kTight);
}

TEST(Network, TwoNeuronRecurrentStepsByHand) {
  // Input i, outputs a and b, all-to-all weights (a and b see each other's previous state).
  BrainGenome g;
  g.neurons = {neuron("i", Layer::Input, NeuronType::Linear),
               neuron("a", Layer::Output, NeuronType::Sigmoid, 0.1, 1.0),
               neuron("b", Layer::Output, NeuronType::Sigmoid, -0.2, 1.5)};
  g.connections = {{"i", "a", 0.5},  {"a", "a", -1.0}, {"b", "a", 2.0},
                   {"i", "b", -0.7}, {"a", "b", 1.2},  {"b", "b", 0.3}};
  Network net(g);
  double out[2];
  const double in1 = 1.0, in2 = -0.5;
  net.step({&in1, 1}, 0.0, out);
  // Step 1 from zero states: x_a = 0.5, x_b = -0.7.
  const double a1 = sig(0.5, 1.0, 0.1), b1 = sig(-0.7, 1.5, -0.2);
  EXPECT_NEAR(out[0], a1, kTight);
  EXPECT_NEAR(out[1], b1, kTight);
  EXPECT_NEAR(a1, 0.598687660112452, test::kExact);
  net.step({&in2, 1}, 0.0, out);
  // Step 2 uses step 1's states and the new input (synchronous update).
  const double xa = 0.5 * in2 - 1.0 * a1 + 2.0 * b1, xb = -0.7 * in2 + 1.2 * a1 + 0.3 * b1;
  EXPECT_NEAR(out[0], sig(xa, 1.0, 0.1), kTight);
  EXPECT_NEAR(out[1], sig(xb, 1.5, -0.2), kTight);
  net.reset();
  EXPECT_EQ(net.activations().norm(), 0.0);
  net.step({&in1, 1}, 0.0, out);
  EXPECT_NEAR(out[0], a1, kTight);
}

TEST(Network, FeedForwardPassByHand) {
  // 2 inputs -> 2 sigmoid hidden + 1 oscillator hidden -> 1 sigmoid output.
  BrainGenome g;
  g.kind = BrainKind::FeedForward;
  Neuron osc = neuron("H3", Layer::Hidden, NeuronType::Oscillator, 0.0, 1.0);
  osc.period = 1.0;
  osc.phaseOffset = 0.0;
  g.neurons = {neuron("i1", Layer::Input, NeuronType::Linear),
               neuron("i2", Layer::Input, NeuronType::Linear),
               neuron("H1", Layer::Hidden, NeuronType::Sigmoid, 0.0, 1.0),
               neuron("H2", Layer::Hidden, NeuronType::Sigmoid, 1.0, 2.0),
               osc,
               neuron("o", Layer::Output, NeuronType::Sigmoid, 0.5, 1.0)};
  g.connections = {{"i1", "H1", 1.0}, {"i2", "H1", -1.0}, {"i1", "H2", 0.5}, {"i2", "H2", 0.5},
                   {"H1", "o", 2.0},  {"H2", "o", -1.0},  {"H3", "o", 1.0}};
  Network net(g);
  const double in[2] = {0.3, 0.1};
  double out = 0.0;
  net.step(in, 0.25, {&out, 1});
  const double h1 = sig(0.3 - 0.1, 1.0, 0.0);
  const double h2 = sig(0.5 * 0.3 + 0.5 * 0.1, 2.0, 1.0);
  const double h3 = 0.5 + 0.5 * std::sin(2 * std::numbers::pi * 0.25);  // = 1
  EXPECT_NEAR(h3, 1.0, kTight);
  EXPECT_NEAR(out, sig(2.0 * h1 - h2 + h3, 1.0, 0.5), kTight);
  // The same inputs give the same output in a feed-forward net (no state).
  double again = 0.0;
  net.step(in, 0.25, {&again, 1});
  EXPECT_EQ(again, out);
}

TEST(Network, WeightsRoundTripThroughTheGenome) {
  Rng rng(3);
  body::Body body;
  body.root.children.push_back({"H", body::PartType::ActiveHinge, 0, 0, {}, {}});
  BrainGenome g = randomBrain(BrainKind::Recurrent, body, rng, {});
  Network net(g);
  EXPECT_EQ(net.inputCount(), 6);
  EXPECT_EQ(net.outputCount(), 1);
  EXPECT_EQ(net.mask().sum(), static_cast<double>(g.connections.size()));
  net.mutableWeights()(6, 2) = 0.125;  // H-0 <- Core-2
  BrainGenome back = g;
  net.writeWeightsTo(back);
  bool found = false;
  for (const auto& k : back.connections) {
    if (k.src == "Core-2" && k.dest == "H-0") {
      EXPECT_EQ(k.weight, 0.125);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  // Unchanged weights come back exactly.
  Network fresh(g);
  BrainGenome same = g;
  fresh.writeWeightsTo(same);
  EXPECT_EQ(same, g);
}

TEST(Network, StepDoesNotAllocate) {
  for (BrainKind kind : {BrainKind::Recurrent, BrainKind::FeedForward}) {
    Rng rng(8);
    body::Body body;
    for (int s = 0; s < 4; ++s)
      body.root.children.push_back({"H" + std::to_string(s), body::PartType::ActiveHinge, s, 0, {}, {}});
    BrainMutationConfig c;
    c.addHidden = 1.0;
    c.maxHidden = 4;
    BrainGenome g = randomBrain(kind, body, rng, c);
    for (int i = 0; i < 4; ++i) mutateBrain(g, rng, c);
    Network net(g);
    std::vector<double> in(static_cast<std::size_t>(net.inputCount()), 0.3),
        out(static_cast<std::size_t>(net.outputCount()));
    net.step(in, 0.0, out);  // warm-up
    const long long before = test::allocationCount();
    for (int i = 0; i < 1000; ++i) net.step(in, i * 0.04, out);
    EXPECT_EQ(test::allocationCount(), before) << kindName(kind);
    // The counter works: a vector allocates.
    std::vector<double> probe(3);
    EXPECT_GT(test::allocationCount(), before);
  }
}

TEST(Network, RejectsBrokenGenomes) {
  BrainGenome g;
  g.neurons = {neuron("i", Layer::Input, NeuronType::Linear)};
  g.connections = {{"i", "x", 1.0}};
  EXPECT_THROW(Network{g}, Error);
}

}  // namespace
}  // namespace recolab::brain
