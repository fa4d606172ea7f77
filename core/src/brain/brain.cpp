// SPDX-License-Identifier: GPL-3.0-or-later
// Brain genomes: random construction, adaptation to a changed body, Gaussian mutation, checks and JSON.

#include "recolab/brain/brain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "recolab/common/range.hpp"

namespace recolab::brain {

namespace {

/// Smallest oscillator period mutation may reach, s: below ~3 control steps at 25 Hz the sine aliases.
constexpr double kMinPeriod = 0.1;
/// Sigmoid gains are kept in [kMinSigmoidGain, bound]: a zero gain would make the neuron constant.
constexpr double kMinSigmoidGain = 0.1;
/// Initial sigmoid gain (the plain logistic function).
constexpr double kInitialGain = 1.0;
/// Oscillator amplitude range.
constexpr double kMinAmplitude = 0.0, kMaxAmplitude = 1.0;

std::string ioNeuronId(const body::IoChannel& ch) {
  return ch.partId + "-" + std::to_string(ch.ioId);
}

Neuron ioNeuron(const body::IoChannel& ch, Layer layer) {
  Neuron n;
  n.id = ioNeuronId(ch);
  n.layer = layer;
  n.type = layer == Layer::Input ? NeuronType::Linear : NeuronType::Sigmoid;
  n.bodyPartId = ch.partId;
  n.ioId = ch.ioId;
  return n;
}

// Random parameters of a non-input neuron of the given type.
void randomizeNeuron(Neuron& n, NeuronType type, Rng& rng, const BrainMutationConfig& c) {
  n.type = type;
  if (type == NeuronType::Oscillator) {
    n.bias = 0.0;
    n.period = rng.uniform(kMinPeriod, kMaxPeriod);
    n.phaseOffset = rng.uniform(kMinPhase, kMaxPhase);
    n.gain = rng.uniform(kMinAmplitude, kMaxAmplitude);
  } else {
    n.bias = rng.uniform(-c.bound, c.bound);
    n.gain = kInitialGain;
  }
}

double randomWeight(Rng& rng, const BrainMutationConfig& c) {
  return rng.uniform(-c.bound, c.bound);
}

// May `src` feed `dest` in a brain of this kind? (Recurrent: anything into a non-input. FFN: input -> sigmoid
// hidden, hidden -> output.)
bool allowed(BrainKind kind, const Neuron& src, const Neuron& dest) {
  if (dest.layer == Layer::Input) return false;
  if (kind == BrainKind::Recurrent) return true;
  if (dest.type == NeuronType::Oscillator) return false;
  if (dest.layer == Layer::Hidden) return src.layer == Layer::Input;
  return src.layer == Layer::Hidden;
}

std::string freshHiddenId(const BrainGenome& b) {
  long long maxN = 0;
  std::set<std::string> ids;
  for (const auto& n : b.neurons) {
    ids.insert(n.id);
    if (n.id.size() >= 2 && n.id.size() < 18 && n.id[0] == 'H' &&
        std::all_of(n.id.begin() + 1, n.id.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
      maxN = std::max(maxN, std::stoll(n.id.substr(1)));
  }
  std::string id = "H" + std::to_string(maxN + 1);
  while (ids.count(id)) id = "H" + std::to_string(++maxN + 1);
  return id;
}

// Adds, in neuron order, every allowed connection that touches a neuron in `fresh` and is missing.
void connectFresh(BrainGenome& b, const std::set<std::string>& fresh, Rng& rng,
                  const BrainMutationConfig& c) {
  std::set<std::pair<std::string, std::string>> have;
  for (const auto& k : b.connections) have.insert({k.src, k.dest});
  for (const auto& dest : b.neurons) {
    for (const auto& src : b.neurons) {
      if (!fresh.count(dest.id) && !fresh.count(src.id)) continue;
      if (!allowed(b.kind, src, dest) || have.count({src.id, dest.id})) continue;
      b.connections.push_back({src.id, dest.id, randomWeight(rng, c)});
      have.insert({src.id, dest.id});
    }
  }
}

bool mutateValue(double& v, Rng& rng, double p, double sigma, double lo, double hi) {
  if (!rng.chance(p)) return false;
  const double old = v;
  v = std::clamp(v + rng.normal(0.0, sigma), lo, hi);
  return v != old;
}

const char* layerName(Layer l) {
  switch (l) {
    case Layer::Input:
      return "input";
    case Layer::Hidden:
      return "hidden";
    case Layer::Output:
      return "output";
  }
  return "hidden";
}

const char* typeName(NeuronType t) {
  switch (t) {
    case NeuronType::Linear:
      return "linear";
    case NeuronType::Sigmoid:
      return "sigmoid";
    case NeuronType::Oscillator:
      return "oscillator";
  }
  return "sigmoid";
}

}  // namespace

int BrainGenome::count(Layer layer) const {
  return static_cast<int>(
      std::count_if(neurons.begin(), neurons.end(), [&](const Neuron& n) { return n.layer == layer; }));
}

Json toJson(const BrainMutationConfig& c) {
  return {{"probability", c.probability},
          {"sigma", c.sigma},
          {"bound", c.bound},
          {"addHidden", c.addHidden},
          {"removeHidden", c.removeHidden},
          {"maxHidden", c.maxHidden},
          {"oscillatorProbability", c.oscillatorProbability}};
}

BrainMutationConfig brainMutationConfigFromJson(const JsonCursor& c) {
  c.requireObject();
  BrainMutationConfig d, r;
  r.probability = c.getDoubleIn("probability", d.probability, 0.0, 1.0);
  r.sigma = c.getDoubleIn("sigma", d.sigma, 0.0, 1e6);
  r.bound = c.getDoubleIn("bound", d.bound, 1e-9, 1e6);
  r.addHidden = c.getDoubleIn("addHidden", d.addHidden, 0.0, 1.0);
  r.removeHidden = c.getDoubleIn("removeHidden", d.removeHidden, 0.0, 1.0);
  r.maxHidden = static_cast<int>(c.getIntIn("maxHidden", d.maxHidden, 0, 1000));
  r.oscillatorProbability = c.getDoubleIn("oscillatorProbability", d.oscillatorProbability, 0.0, 1.0);
  return r;
}

BrainGenome randomBrain(BrainKind kind, const body::Body& body, Rng& rng, const BrainMutationConfig& config) {
  const body::IoLayout io = body::ioLayout(body);
  BrainGenome b;
  b.kind = kind;
  for (const auto& ch : io.inputs) b.neurons.push_back(ioNeuron(ch, Layer::Input));
  if (kind == BrainKind::FeedForward) {
    for (int i = 0; i <= kFfnSigmoidHidden; ++i) {
      Neuron h;
      h.id = "H" + std::to_string(i + 1);
      h.layer = Layer::Hidden;
      // The last hidden neuron is the oscillator (no incoming weights), the rest sigmoids.
      randomizeNeuron(h, i == kFfnSigmoidHidden ? NeuronType::Oscillator : NeuronType::Sigmoid, rng, config);
      b.neurons.push_back(h);
    }
  }
  for (const auto& ch : io.outputs) {
    Neuron o = ioNeuron(ch, Layer::Output);
    const bool osc = kind == BrainKind::Recurrent && rng.chance(config.oscillatorProbability);
    randomizeNeuron(o, osc ? NeuronType::Oscillator : NeuronType::Sigmoid, rng, config);
    b.neurons.push_back(o);
  }
  for (const auto& dest : b.neurons) {
    for (const auto& src : b.neurons) {
      if (allowed(kind, src, dest)) b.connections.push_back({src.id, dest.id, randomWeight(rng, config)});
    }
  }
  return b;
}

void adaptToBody(BrainGenome& brain, const body::Body& body, Rng& rng, const BrainMutationConfig& config) {
  const body::IoLayout io = body::ioLayout(body);
  std::map<std::string, Neuron> oldIo;
  std::vector<Neuron> hidden;
  for (const auto& n : brain.neurons) {
    if (n.layer == Layer::Hidden)
      hidden.push_back(n);
    else
      oldIo[n.id] = n;
  }
  std::vector<Neuron> neurons;
  std::set<std::string> fresh;
  auto take = [&](const body::IoChannel& ch, Layer layer) {
    const std::string id = ioNeuronId(ch);
    auto it = oldIo.find(id);
    if (it != oldIo.end() && it->second.layer == layer) {
      neurons.push_back(it->second);
      return;
    }
    Neuron n = ioNeuron(ch, layer);
    if (layer == Layer::Output) {
      const bool osc = brain.kind == BrainKind::Recurrent && rng.chance(config.oscillatorProbability);
      randomizeNeuron(n, osc ? NeuronType::Oscillator : NeuronType::Sigmoid, rng, config);
    }
    fresh.insert(id);
    neurons.push_back(n);
  };
  for (const auto& ch : io.inputs) take(ch, Layer::Input);
  for (auto& h : hidden) neurons.push_back(std::move(h));
  for (const auto& ch : io.outputs) take(ch, Layer::Output);
  brain.neurons = std::move(neurons);
  // Drop connections of neurons that are gone; then wire the new ones.
  std::map<std::string, const Neuron*> byId;
  for (const auto& n : brain.neurons) byId[n.id] = &n;
  std::erase_if(brain.connections, [&](const Connection& k) {
    auto s = byId.find(k.src), d = byId.find(k.dest);
    return s == byId.end() || d == byId.end() || fresh.count(k.src) || fresh.count(k.dest) ||
           !allowed(brain.kind, *s->second, *d->second);
  });
  connectFresh(brain, fresh, rng, config);
}

bool mutateBrain(BrainGenome& brain, Rng& rng, const BrainMutationConfig& config) {
  bool changed = false;
  const double p = config.probability, s = config.sigma, bound = config.bound;
  // Oscillator parameters get the weight sigma scaled to their own range relative to [-bound, bound].
  const double perRange = s / (2.0 * bound);
  for (auto& k : brain.connections) changed |= mutateValue(k.weight, rng, p, s, -bound, bound);
  for (auto& n : brain.neurons) {
    if (n.layer == Layer::Input) continue;
    if (n.type == NeuronType::Oscillator) {
      changed |= mutateValue(n.period, rng, p, perRange * (kMaxPeriod - kMinPeriod), kMinPeriod, kMaxPeriod);
      changed |= mutateValue(n.phaseOffset, rng, p, perRange * (kMaxPhase - kMinPhase), kMinPhase, kMaxPhase);
      changed |= mutateValue(n.gain, rng, p, perRange * (kMaxAmplitude - kMinAmplitude), kMinAmplitude,
                             kMaxAmplitude);
    } else {
      changed |= mutateValue(n.bias, rng, p, s, -bound, bound);
      changed |= mutateValue(n.gain, rng, p, s, kMinSigmoidGain, std::max(bound, kMinSigmoidGain));
    }
  }
  if (brain.kind != BrainKind::Recurrent) return changed;
  // Structural mutations (recurrent only): remove then add a hidden neuron.
  const int hidden = brain.count(Layer::Hidden);
  if (hidden > 0 && rng.chance(config.removeHidden)) {
    int pick = static_cast<int>(rng.below(static_cast<std::uint64_t>(hidden)));
    auto it = std::find_if(brain.neurons.begin(), brain.neurons.end(),
                           [&](const Neuron& n) { return n.layer == Layer::Hidden && pick-- == 0; });
    const std::string id = it->id;
    brain.neurons.erase(it);
    std::erase_if(brain.connections, [&](const Connection& k) { return k.src == id || k.dest == id; });
    changed = true;
  }
  if (brain.count(Layer::Hidden) < config.maxHidden && rng.chance(config.addHidden)) {
    Neuron h;
    h.id = freshHiddenId(brain);
    h.layer = Layer::Hidden;
    randomizeNeuron(h,
                    rng.chance(config.oscillatorProbability) ? NeuronType::Oscillator : NeuronType::Sigmoid,
                    rng, config);
    auto pos = std::find_if(brain.neurons.begin(), brain.neurons.end(),
                            [](const Neuron& n) { return n.layer == Layer::Output; });
    brain.neurons.insert(pos, h);
    connectFresh(brain, {h.id}, rng, config);
    changed = true;
  }
  return changed;
}

std::optional<std::string> checkBrain(const BrainGenome& brain) {
  std::map<std::string, const Neuron*> byId;
  Layer last = Layer::Input;
  for (const auto& n : brain.neurons) {
    if (n.id.empty()) return "a neuron has an empty id";
    if (!byId.emplace(n.id, &n).second) return "duplicate neuron id '" + n.id + "'";
    if (static_cast<int>(n.layer) < static_cast<int>(last))
      return "neuron '" + n.id + "' is out of order (inputs, then hidden, then outputs)";
    last = n.layer;
    if ((n.layer == Layer::Input) != (n.type == NeuronType::Linear))
      return "neuron '" + n.id + "': input neurons must be linear and only input neurons may be";
    if (n.layer != Layer::Hidden && n.bodyPartId.empty())
      return "neuron '" + n.id + "': input and output neurons need a body part";
    if (!std::isfinite(n.bias) || !std::isfinite(n.gain) || !std::isfinite(n.period) ||
        !std::isfinite(n.phaseOffset))
      return "neuron '" + n.id + "' has a non-finite parameter";
    if (n.type == NeuronType::Oscillator && !(n.period > 0.0))
      return "oscillator '" + n.id + "': period " +
             ValueRange{0.0, std::numeric_limits<double>::infinity(), true}.problem(n.period, false, "s");
    if (const ValueRange amplitudes{kMinAmplitude, kMaxAmplitude};
        n.type == NeuronType::Oscillator && !amplitudes.contains(n.gain))
      return "oscillator '" + n.id + "': gain (amplitude) " + amplitudes.problem(n.gain);
    if (brain.kind == BrainKind::FeedForward && n.layer == Layer::Output && n.type != NeuronType::Sigmoid)
      return "feed-forward output '" + n.id + "' must be a sigmoid";
  }
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& k : brain.connections) {
    auto s = byId.find(k.src), d = byId.find(k.dest);
    if (s == byId.end()) return "connection " + k.src + " -> " + k.dest + ": no neuron '" + k.src + "'";
    if (d == byId.end()) return "connection " + k.src + " -> " + k.dest + ": no neuron '" + k.dest + "'";
    if (!std::isfinite(k.weight)) return "connection " + k.src + " -> " + k.dest + " has a non-finite weight";
    if (!seen.insert({k.src, k.dest}).second) return "duplicate connection " + k.src + " -> " + k.dest;
    if (d->second->layer == Layer::Input)
      return "connection " + k.src + " -> " + k.dest + " ends at an input neuron";
    if (!allowed(brain.kind, *s->second, *d->second))
      return "connection " + k.src + " -> " + k.dest + " is not allowed in a feed-forward brain";
  }
  return std::nullopt;
}

std::optional<std::string> checkBrainMatchesBody(const BrainGenome& brain, const body::Body& body) {
  if (auto r = checkBrain(brain)) return r;
  const body::IoLayout io = body::ioLayout(body);
  auto match = [&](Layer layer, const std::vector<body::IoChannel>& chans) -> std::optional<std::string> {
    std::vector<const Neuron*> ns;
    for (const auto& n : brain.neurons)
      if (n.layer == layer) ns.push_back(&n);
    const char* what = layer == Layer::Input ? "inputs" : "outputs";
    if (ns.size() != chans.size())
      return "brain has " + std::to_string(ns.size()) + " " + what + " but the body has " +
             std::to_string(chans.size());
    for (std::size_t i = 0; i < ns.size(); ++i) {
      if (ns[i]->bodyPartId != chans[i].partId || ns[i]->ioId != chans[i].ioId)
        return std::string("brain ") + what + " " + std::to_string(i) + " is '" + ns[i]->id + "' (part '" +
               ns[i]->bodyPartId + "', io " + std::to_string(ns[i]->ioId) + ") but the body expects part '" +
               chans[i].partId + "', io " + std::to_string(chans[i].ioId);
    }
    return std::nullopt;
  };
  if (auto r = match(Layer::Input, io.inputs)) return r;
  return match(Layer::Output, io.outputs);
}

bool allWeightsZero(const BrainGenome& brain) {
  return std::all_of(brain.connections.begin(), brain.connections.end(),
                     [](const Connection& k) { return k.weight == 0.0; });
}

Json toJson(const BrainGenome& brain) {
  Json ns = Json::array();
  for (const auto& n : brain.neurons) {
    Json j = {{"id", n.id}, {"layer", layerName(n.layer)}, {"type", typeName(n.type)}};
    if (!n.bodyPartId.empty()) {
      j["bodyPartId"] = n.bodyPartId;
      j["ioId"] = n.ioId;
    }
    // Every parameter is written, so a round trip is exact even for values the type ignores.
    j["bias"] = n.bias;
    j["gain"] = n.gain;
    j["period"] = n.period;
    j["phaseOffset"] = n.phaseOffset;
    ns.push_back(std::move(j));
  }
  Json cs = Json::array();
  for (const auto& k : brain.connections)
    cs.push_back({{"src", k.src}, {"dest", k.dest}, {"weight", k.weight}});
  return {{"kind", kindName(brain.kind)}, {"neurons", std::move(ns)}, {"connections", std::move(cs)}};
}

BrainGenome brainFromJson(const JsonCursor& cursor) {
  cursor.requireObject();
  BrainGenome b;
  const std::string kind = cursor.getString("kind", "recurrent");
  auto k = brainKindFromName(kind);
  if (!k) cursor["kind"].fail("unknown brain kind '" + kind + "' (expected recurrent or ffn)");
  b.kind = *k;
  const JsonCursor ns = cursor["neurons"];
  ns.requireArray();
  std::set<std::string> ids;
  for (std::size_t i = 0; i < ns.size(); ++i) {
    const JsonCursor c = ns.at(i);
    c.requireObject();
    Neuron n;
    n.id = c["id"].getString();
    if (n.id.empty()) c["id"].fail("neuron id must not be empty");
    if (!ids.insert(n.id).second) c["id"].fail("duplicate neuron id '" + n.id + "'");
    const std::string layer = c["layer"].getString();
    if (layer == "input")
      n.layer = Layer::Input;
    else if (layer == "hidden")
      n.layer = Layer::Hidden;
    else if (layer == "output")
      n.layer = Layer::Output;
    else
      c["layer"].fail("unknown layer '" + layer + "' (expected input, hidden or output)");
    const std::string type = c.getString("type", n.layer == Layer::Input ? "linear" : "sigmoid");
    if (type == "linear")
      n.type = NeuronType::Linear;
    else if (type == "sigmoid")
      n.type = NeuronType::Sigmoid;
    else if (type == "oscillator")
      n.type = NeuronType::Oscillator;
    else
      c["type"].fail("unknown neuron type '" + type + "' (expected linear, sigmoid or oscillator)");
    n.bodyPartId = c.getString("bodyPartId", "");
    n.ioId = static_cast<int>(c.getIntIn("ioId", 0, 0, 1000));
    n.bias = c.getDouble("bias", n.bias);
    n.gain = c.getDouble("gain", n.gain);
    n.period = c.getDouble("period", n.period);
    n.phaseOffset = c.getDouble("phaseOffset", n.phaseOffset);
    b.neurons.push_back(std::move(n));
  }
  const JsonCursor cs = cursor["connections"];
  cs.requireArray();
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const JsonCursor c = cs.at(i);
    c.requireObject();
    Connection k{c["src"].getString(), c["dest"].getString(), c["weight"].getDouble()};
    if (!ids.count(k.src)) c["src"].fail("no neuron '" + k.src + "'");
    if (!ids.count(k.dest)) c["dest"].fail("no neuron '" + k.dest + "'");
    b.connections.push_back(std::move(k));
  }
  if (auto r = checkBrain(b)) cursor.fail(*r);
  return b;
}

const char* kindName(BrainKind kind) {
  return kind == BrainKind::FeedForward ? "ffn" : "recurrent";
}

std::optional<BrainKind> brainKindFromName(std::string_view name) {
  if (name == "recurrent") return BrainKind::Recurrent;
  if (name == "ffn" || name == "feed-forward" || name == "feedforward") return BrainKind::FeedForward;
  return std::nullopt;
}

}  // namespace recolab::brain
