// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Brain genotype (neurons + weighted connections, RoboGen-style) and its evolution operators.
/// Two kinds: RoboGen's fully recurrent network, and ReCoAl's feed-forward network (SPEC §2).

#include <string>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/common/json.hpp"
#include "recolab/common/rng.hpp"

namespace recolab::brain {

enum class BrainKind { Recurrent, FeedForward };
enum class Layer { Input, Hidden, Output };
enum class NeuronType {
  Linear,      ///< input neurons: y = input value (RoboGen "simple")
  Sigmoid,     ///< y = 1 / (1 + exp(-gain (x - bias)))
  Oscillator,  ///< y = 0.5 + gain/2 * sin(2π/period (t − period·phase)); ignores its inputs
};

struct Neuron {
  std::string id;  ///< unique ("Core-0", "H3", "P2-0")
  Layer layer = Layer::Hidden;
  NeuronType type = NeuronType::Sigmoid;
  std::string bodyPartId;    ///< input/output neurons: the part they belong to
  int ioId = 0;              ///< index within that part
  double bias = 0.0;         ///< sigmoid bias
  double gain = 1.0;         ///< sigmoid gain, or oscillator amplitude in [0,1]
  double period = 1.0;       ///< oscillator period, s
  double phaseOffset = 0.0;  ///< oscillator phase, in periods (-1..1)
  bool operator==(const Neuron&) const = default;
};

struct Connection {
  std::string src, dest;
  double weight = 0.0;
  bool operator==(const Connection&) const = default;
};

/// Order of `neurons`: all inputs (in IoLayout order), then hidden, then outputs (in IoLayout order).
struct BrainGenome {
  BrainKind kind = BrainKind::Recurrent;
  std::vector<Neuron> neurons;
  std::vector<Connection> connections;
  bool operator==(const BrainGenome&) const = default;

  int count(Layer layer) const;
};

/// Mutation settings (SPEC §2, §4 defaults).
struct BrainMutationConfig {
  double probability = 0.3;   ///< per weight / parameter
  double sigma = 0.7;         ///< Gaussian sigma on weights and biases
  double bound = 3.0;         ///< weights and biases clamped to [-bound, bound]
  double addHidden = 0.0;     ///< probability of adding a hidden neuron (recurrent brains)
  double removeHidden = 0.0;  ///< probability of removing a hidden neuron (recurrent brains)
  int maxHidden = 10;
  double oscillatorProbability = 0.5;  ///< recurrent: chance a new output/hidden neuron is an oscillator
  bool operator==(const BrainMutationConfig&) const = default;
};
Json toJson(const BrainMutationConfig& c);
BrainMutationConfig brainMutationConfigFromJson(const JsonCursor& c);

/// Oscillator parameter ranges (SPEC §9).
inline constexpr double kMaxPeriod = 2.0, kMinPhase = -1.0, kMaxPhase = 1.0;
/// ReCoAl's feed-forward hidden layer: 5 sigmoid + 1 oscillator (SPEC §2).
inline constexpr int kFfnSigmoidHidden = 5;

/// A random brain matching `body` (one input per IoLayout input, one output per IoLayout output).
BrainGenome randomBrain(BrainKind kind, const body::Body& body, Rng& rng, const BrainMutationConfig& config);

/// Adds/removes input and output neurons (and their connections) so the brain matches `body` after a body
/// mutation; new neurons and connections get random parameters, existing ones are kept.
void adaptToBody(BrainGenome& brain, const body::Body& body, Rng& rng, const BrainMutationConfig& config);

/// Gaussian mutation of weights, biases, gains and oscillator parameters; hidden add/remove.
/// Returns true if anything changed.
bool mutateBrain(BrainGenome& brain, Rng& rng, const BrainMutationConfig& config);

/// Structural check: unique ids, connections point to existing neurons and are allowed by the kind
/// (no connection into an input or an oscillator of an FFN; FFN is layered), neurons in canonical order.
std::optional<std::string> checkBrain(const BrainGenome& brain);
/// checkBrain plus: inputs/outputs match the body's IoLayout.
std::optional<std::string> checkBrainMatchesBody(const BrainGenome& brain, const body::Body& body);

/// True if every connection weight is zero (ReCoAl skips learning for such brains).
bool allWeightsZero(const BrainGenome& brain);

Json toJson(const BrainGenome& brain);
BrainGenome brainFromJson(const JsonCursor& cursor);
const char* kindName(BrainKind kind);  ///< "recurrent" / "ffn"
std::optional<BrainKind> brainKindFromName(std::string_view name);

}  // namespace recolab::brain
