// SPDX-License-Identifier: GPL-3.0-or-later
// Brain genomes: structure of random recurrent and feed-forward brains, adaptation to a mutated body,
// mutation bounds, checks and JSON.

#include "recolab/brain/brain.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "recolab/body/mutation.hpp"
#include "support/fixtures.hpp"

namespace recolab::brain {
namespace {

body::Body sampleBody() {
  const Json j = parseJson(R"({"id":"Core","type":"core","children":[
    {"id":"H1","type":"active_hinge","slot":0,"children":[{"id":"IR","type":"ir_sensor","slot":0}]},
    {"id":"H2","type":"active_hinge","slot":1},
    {"id":"L","type":"light_sensor","slot":2}]})");
  return body::bodyFromJson(JsonCursor(j, "t"));
}

std::set<std::pair<std::string, std::string>> pairs(const BrainGenome& b) {
  std::set<std::pair<std::string, std::string>> s;
  for (const auto& k : b.connections) s.insert({k.src, k.dest});
  return s;
}

TEST(Brain, RandomRecurrentIsFullyConnected) {
  Rng rng(1);
  const body::Body body = sampleBody();
  BrainGenome b = randomBrain(BrainKind::Recurrent, body, rng, {});
  EXPECT_EQ(b.count(Layer::Input), 8);  // 6 IMU + IR + light
  EXPECT_EQ(b.count(Layer::Hidden), 0);
  EXPECT_EQ(b.count(Layer::Output), 2);
  // Every non-input neuron receives from every neuron, itself included: 2 x 10.
  EXPECT_EQ(b.connections.size(), 20u);
  EXPECT_EQ(pairs(b).size(), 20u);
  EXPECT_EQ(b.neurons[0].id, "Core-0");
  EXPECT_EQ(b.neurons[6].id, "IR-0");  // pre-order: H1's subtree (slot 0) first
  EXPECT_EQ(b.neurons[7].id, "L-0");
  EXPECT_EQ(b.neurons[8].id, "H1-0");
  EXPECT_EQ(b.neurons[9].id, "H2-0");
  for (const auto& n : b.neurons) {
    if (n.layer == Layer::Input) {
      EXPECT_EQ(n.type, NeuronType::Linear);
    } else {
      EXPECT_NE(n.type, NeuronType::Linear);
    }
  }
  for (const auto& k : b.connections) {
    EXPECT_LE(std::abs(k.weight), 3.0);
  }
  EXPECT_FALSE(checkBrainMatchesBody(b, body).has_value());
}

TEST(Brain, RandomFeedForwardHasReCoAlLayout) {
  Rng rng(2);
  const body::Body body = sampleBody();
  BrainGenome b = randomBrain(BrainKind::FeedForward, body, rng, {});
  ASSERT_EQ(b.count(Layer::Hidden), 6);
  std::map<std::string, const Neuron*> byId;
  for (const auto& n : b.neurons) byId[n.id] = &n;
  int oscillators = 0;
  for (const auto& n : b.neurons) {
    if (n.layer == Layer::Hidden && n.type == NeuronType::Oscillator) ++oscillators;
    if (n.layer == Layer::Output) {
      EXPECT_EQ(n.type, NeuronType::Sigmoid);
    }
  }
  EXPECT_EQ(oscillators, 1);
  // 8 inputs -> 5 sigmoid hidden, 6 hidden -> 2 outputs; nothing into the oscillator.
  EXPECT_EQ(b.connections.size(), 8u * 5u + 6u * 2u);
  for (const auto& k : b.connections) {
    const Neuron& s = *byId.at(k.src);
    const Neuron& d = *byId.at(k.dest);
    EXPECT_NE(d.type, NeuronType::Oscillator);
    if (d.layer == Layer::Hidden) {
      EXPECT_EQ(s.layer, Layer::Input);
    } else {
      EXPECT_EQ(d.layer, Layer::Output);
      EXPECT_EQ(s.layer, Layer::Hidden);
    }
  }
  EXPECT_FALSE(checkBrainMatchesBody(b, body).has_value());
}

TEST(Brain, AdaptToBodyKeepsSurvivingWeights) {
  for (BrainKind kind : {BrainKind::Recurrent, BrainKind::FeedForward}) {
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
      Rng rng(seed);
      body::Body body = body::randomBody(rng, 3, 12, {});
      BrainGenome b = randomBrain(kind, body, rng, {});
      std::map<std::pair<std::string, std::string>, double> before;
      for (const auto& k : b.connections) before[{k.src, k.dest}] = k.weight;
      body::BodyMutationConfig mc;
      mc.nodeInsertion = mc.subtreeRemoval = mc.subtreeDuplication = mc.subtreeSwap = mc.nodeRemoval = 0.7;
      body::mutateBody(body, rng, mc, {});
      adaptToBody(b, body, rng, {});
      ASSERT_FALSE(checkBrainMatchesBody(b, body).has_value()) << *checkBrainMatchesBody(b, body);
      for (const auto& k : b.connections) {
        auto it = before.find({k.src, k.dest});
        if (it != before.end()) {
          EXPECT_EQ(it->second, k.weight);
        }
      }
      if (kind == BrainKind::Recurrent) {
        const std::size_t n = b.neurons.size(), in = static_cast<std::size_t>(b.count(Layer::Input));
        EXPECT_EQ(b.connections.size(), (n - in) * n);
      } else {
        EXPECT_EQ(b.count(Layer::Hidden), 6);
        EXPECT_EQ(b.connections.size(),
                  static_cast<std::size_t>(b.count(Layer::Input) * 5 + 6 * b.count(Layer::Output)));
      }
    }
  }
}

TEST(Brain, MutationRespectsBoundsAndProbability) {
  Rng rng(9);
  const body::Body body = sampleBody();
  BrainMutationConfig c;
  BrainGenome b = randomBrain(BrainKind::Recurrent, body, rng, c);
  const BrainGenome original = b;
  BrainMutationConfig none = c;
  none.probability = 0.0;
  EXPECT_FALSE(mutateBrain(b, rng, none));
  EXPECT_EQ(b, original);
  int changedWeights = 0;
  for (int i = 0; i < 200; ++i) {
    BrainGenome m = original;
    EXPECT_TRUE(mutateBrain(m, rng, c));
    for (std::size_t k = 0; k < m.connections.size(); ++k) {
      EXPECT_LE(std::abs(m.connections[k].weight), c.bound);
      if (m.connections[k].weight != original.connections[k].weight) ++changedWeights;
    }
    for (const auto& n : m.neurons) {
      if (n.type == NeuronType::Oscillator) {
        EXPECT_GT(n.period, 0.0);
        EXPECT_LE(n.period, kMaxPeriod);
        EXPECT_GE(n.phaseOffset, kMinPhase);
        EXPECT_LE(n.phaseOffset, kMaxPhase);
        EXPECT_GE(n.gain, 0.0);
        EXPECT_LE(n.gain, 1.0);
      } else if (n.layer != Layer::Input) {
        EXPECT_LE(std::abs(n.bias), c.bound);
      }
    }
  }
  // About p = 0.3 of the 20 weights change each time (expected 1200 of 4000).
  EXPECT_GT(changedWeights, 1000);
  EXPECT_LT(changedWeights, 1400);
}

TEST(Brain, HiddenNeuronsCanBeAddedAndRemoved) {
  Rng rng(4);
  const body::Body body = sampleBody();
  BrainMutationConfig c;
  c.probability = 0.0;
  c.addHidden = 1.0;
  c.maxHidden = 3;
  BrainGenome b = randomBrain(BrainKind::Recurrent, body, rng, c);
  for (int i = 0; i < 5; ++i) mutateBrain(b, rng, c);
  EXPECT_EQ(b.count(Layer::Hidden), 3);
  const std::size_t n = b.neurons.size(), in = 8;
  EXPECT_EQ(b.connections.size(), (n - in) * n);
  EXPECT_FALSE(checkBrainMatchesBody(b, body).has_value());
  c.addHidden = 0.0;
  c.removeHidden = 1.0;
  for (int i = 0; i < 5; ++i) mutateBrain(b, rng, c);
  EXPECT_EQ(b.count(Layer::Hidden), 0);
  EXPECT_EQ(b.connections.size(), 20u);
  EXPECT_FALSE(checkBrainMatchesBody(b, body).has_value());
  // Feed-forward brains keep their fixed layout.
  BrainGenome f = randomBrain(BrainKind::FeedForward, body, rng, c);
  c.addHidden = 1.0;
  mutateBrain(f, rng, c);
  EXPECT_EQ(f.count(Layer::Hidden), 6);
}

TEST(Brain, JsonRoundTripAndErrors) {
  Rng rng(5);
  for (BrainKind kind : {BrainKind::Recurrent, BrainKind::FeedForward}) {
    BrainGenome b = randomBrain(kind, sampleBody(), rng, {});
    EXPECT_EQ(brainFromJson(JsonCursor(parseJson(toJson(b).dump()), "t")), b);
  }
  auto error = [](const char* text) -> std::string {
    try {
      brainFromJson(JsonCursor(parseJson(text), "b.json", "/brain"));
    } catch (const FieldError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error(R"({"kind":"lstm","neurons":[],"connections":[]})"),
            "b.json: /brain/kind: unknown brain kind 'lstm' (expected recurrent or ffn)");
  EXPECT_EQ(error(R"({"neurons":[{"id":"a","layer":"middle"}],"connections":[]})"),
            "b.json: /brain/neurons/0/layer: unknown layer 'middle' (expected input, hidden or output)");
  EXPECT_EQ(
      error(R"({"neurons":[{"id":"a","layer":"hidden"},{"id":"a","layer":"hidden"}],"connections":[]})"),
      "b.json: /brain/neurons/1/id: duplicate neuron id 'a'");
  EXPECT_EQ(
      error(R"({"neurons":[{"id":"a","layer":"hidden"}],"connections":[{"src":"a","dest":"b","weight":1}]})"),
      "b.json: /brain/connections/0/dest: no neuron 'b'");
  EXPECT_EQ(
      error(
          R"({"neurons":[{"id":"a","layer":"hidden"}],"connections":[{"src":"a","dest":"a","weight":"x"}]})"),
      "b.json: /brain/connections/0/weight: expected a number, got string");
  EXPECT_EQ(error(R"({"neurons":[{"id":"i","layer":"input","bodyPartId":"Core"},{"id":"a","layer":"hidden"}],
                     "connections":[{"src":"a","dest":"i","weight":1}]})"),
            "b.json: /brain: connection a -> i ends at an input neuron");
  EXPECT_EQ(error(R"({"kind":"ffn","neurons":[{"id":"i","layer":"input","bodyPartId":"Core"},
                     {"id":"o","layer":"output","bodyPartId":"H"}],"connections":[{"src":"i","dest":"o","weight":1}]})"),
            "b.json: /brain: connection i -> o is not allowed in a feed-forward brain");
}

TEST(Brain, ChecksCatchMismatchesAndZeroWeights) {
  Rng rng(6);
  const body::Body body = sampleBody();
  BrainGenome b = randomBrain(BrainKind::Recurrent, body, rng, {});
  EXPECT_FALSE(allWeightsZero(b));
  for (auto& k : b.connections) k.weight = 0.0;
  EXPECT_TRUE(allWeightsZero(b));
  BrainGenome fewer = b;
  fewer.neurons.pop_back();
  std::erase_if(fewer.connections, [](const Connection& k) { return k.src == "H2-0" || k.dest == "H2-0"; });
  EXPECT_EQ(checkBrainMatchesBody(fewer, body), "brain has 1 outputs but the body has 2");
  BrainGenome swapped = b;
  std::swap(swapped.neurons[8], swapped.neurons[9]);
  EXPECT_NE(checkBrainMatchesBody(swapped, body).value_or("").find("brain outputs 0 is 'H2-0'"),
            std::string::npos);
  BrainGenome dupConn = b;
  dupConn.connections.push_back(dupConn.connections.front());
  EXPECT_NE(checkBrain(dupConn).value_or("").find("duplicate connection"), std::string::npos);
  BrainGenome badOsc = b;
  badOsc.neurons[8].type = NeuronType::Oscillator;
  badOsc.neurons[8].period = 0.0;
  EXPECT_EQ(checkBrain(badOsc), "oscillator 'H1-0': period must be greater than 0 s, got 0");
}

TEST(Brain, SameSeedSameBrain) {
  Rng a(77), b(77);
  EXPECT_EQ(randomBrain(BrainKind::Recurrent, sampleBody(), a, {}),
            randomBrain(BrainKind::Recurrent, sampleBody(), b, {}));
  BrainMutationConfig c;
  c.probability = 0.5;
  BrainMutationConfig d;
  d.addHidden = 0.25;
  d.maxHidden = 5;
  EXPECT_EQ(brainMutationConfigFromJson(JsonCursor(toJson(d), "t")), d);
  EXPECT_EQ(brainKindFromName(kindName(BrainKind::FeedForward)), BrainKind::FeedForward);
}

}  // namespace
}  // namespace recolab::brain
