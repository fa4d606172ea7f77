// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Body variation: random bodies, the six mutation operators and subtree crossover (SPEC §1).
/// Every operator returns a valid tree; an operator whose result violates the constraints is retried up
/// to `maxAttempts` times, after which the parent is returned unchanged (a clone).
///
/// The brain is not touched here: whenever an operator changed the body, the caller must call
/// brain::adaptToBody(brain, body, rng, config) so input/output neurons follow the new sensors and motors.
///
/// Operators: node insertion adds a random part at a random slot; if the slot is taken, the new part goes
/// between the parent and that child (which moves to a slot of the new part). Subtree removal drops a
/// random non-core subtree. Subtree duplication copies a random subtree (fresh ids) to a random free slot.
/// Subtree swap exchanges the positions of two disjoint subtrees. Node removal removes one part and moves its
/// children up to its parent (first child into the freed slot, others into free slots). Parameter
/// modification perturbs the parameters of one random part (Gaussian, clamped to [0,1]), or, for a part
/// without parameters, turns it to a different orientation.

#include <string>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/common/rng.hpp"

namespace recolab::body {

/// Probabilities of each operator being applied to a child (each drawn independently, in this order).
struct BodyMutationConfig {
  double nodeInsertion = 0.1;
  double subtreeRemoval = 0.1;
  double subtreeDuplication = 0.1;
  double subtreeSwap = 0.1;
  double nodeRemoval = 0.1;
  double parameterModification = 0.1;
  double parameterSigma = 0.1;  ///< Gaussian sigma on normalised [0,1] parameters
  int maxAttempts = 100;        ///< attempts per operator before giving up (SPEC §9)
  bool operator==(const BodyMutationConfig&) const = default;
};
Json toJson(const BodyMutationConfig& c);
BodyMutationConfig bodyMutationConfigFromJson(const JsonCursor& c);

/// Which part types random insertion may create, with relative weights (defaults: RoboGen's default
/// evolvable set, all equal; the rotational components and the IMU-less core only when asked for).
struct PartWeights {
  double weights[kPartTypeCount] = {0, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0};  ///< index = PartType; cores 0
};

/// A random body with between minParts and maxParts parts (inclusive, core counted) satisfying `limits`.
Body randomBody(Rng& rng, int minParts, int maxParts, const BodyConstraints& limits,
                const PartWeights& weights = {}, BodyModel model = BodyModel::Robogen);

/// Names of the operators, as stored in the run database ("node_insertion", ...).
enum class BodyOperator {
  NodeInsertion,
  SubtreeRemoval,
  SubtreeDuplication,
  SubtreeSwap,
  NodeRemoval,
  ParameterModification,
  Crossover
};
const char* operatorName(BodyOperator op);

/// Applies each operator with its probability; returns the operators that changed the body.
std::vector<BodyOperator> mutateBody(Body& body, Rng& rng, const BodyMutationConfig& config,
                                     const BodyConstraints& limits, const PartWeights& weights = {});

/// Single operators (return true if the body was changed; false if no valid result was found).
bool insertNode(Body& body, Rng& rng, const BodyConstraints& limits, const PartWeights& weights,
                int maxAttempts);
bool removeSubtree(Body& body, Rng& rng, const BodyConstraints& limits, int maxAttempts);
bool duplicateSubtree(Body& body, Rng& rng, const BodyConstraints& limits, int maxAttempts);
bool swapSubtrees(Body& body, Rng& rng, const BodyConstraints& limits, int maxAttempts);
bool removeNode(Body& body, Rng& rng, const BodyConstraints& limits, int maxAttempts);
bool modifyParameters(Body& body, Rng& rng, double sigma, const BodyConstraints& limits, int maxAttempts);

/// Subtree crossover: a copy of `a` with one non-root subtree replaced by a copy of one of `b`'s subtrees
/// (part ids renamed to stay unique). Returns `a` unchanged if no valid child is found.
Body crossoverBodies(const Body& a, const Body& b, Rng& rng, const BodyConstraints& limits, int maxAttempts);

}  // namespace recolab::body
