// SPDX-License-Identifier: GPL-3.0-or-later
// Body variation (SPEC §1): random bodies, the six operators and subtree crossover. Every operator works on
// a copy, keeps it only if checkBody accepts it, and retries up to maxAttempts times; otherwise the body is
// left unchanged (the child is a clone of its parent).

#include "recolab/body/mutation.hpp"

#include <algorithm>
#include <functional>

namespace recolab::body {

namespace {

/// A node with where it hangs (parent == nullptr for the root).
struct NodeRef {
  BodyNode* node;
  BodyNode* parent;
  std::size_t childIndex;
};

void collect(BodyNode& n, BodyNode* parent, std::size_t index, std::vector<NodeRef>& out) {
  out.push_back({&n, parent, index});
  for (std::size_t i = 0; i < n.children.size(); ++i) collect(n.children[i], &n, i, out);
}

std::vector<NodeRef> nodes(Body& b) {
  std::vector<NodeRef> out;
  collect(b.root, nullptr, 0, out);
  return out;
}

bool isAncestor(const BodyNode& a, const BodyNode* b) {
  for (const auto& c : a.children) {
    if (&c == b || isAncestor(c, b)) return true;
  }
  return false;
}

std::vector<int> freeSlots(const BodyNode& n) {
  std::vector<int> out;
  const int slots = partSpec(n.type).childSlots;
  for (int s = 0; s < slots; ++s) {
    if (std::none_of(n.children.begin(), n.children.end(),
                     [&](const BodyNode& c) { return c.parentSlot == s; }))
      out.push_back(s);
  }
  return out;
}

template <class T>
const T& pick(Rng& rng, const std::vector<T>& v) {
  return v[static_cast<std::size_t>(rng.below(v.size()))];
}

/// Hands out fresh "P<n>" ids above every id already in the body.
class IdAllocator {
 public:
  explicit IdAllocator(const Body& b) {
    std::string id = freshPartId(b);
    next_ = std::stoll(id.substr(1));
  }
  std::string next() { return "P" + std::to_string(next_++); }
  void rename(BodyNode& n) {
    n.id = next();
    for (auto& c : n.children) rename(c);
  }

 private:
  long long next_ = 1;
};

/// A random part type by weight, leaving out types whose count is already at its limit.
std::optional<PartType> randomType(Rng& rng, const PartWeights& w, const BodyStats& s,
                                   const BodyConstraints& lim, bool needsSlot) {
  double total = 0.0;
  double wt[kPartTypeCount];
  for (int i = 0; i < kPartTypeCount; ++i) {
    const auto t = static_cast<PartType>(i);
    bool ok = !isCore(t) && w.weights[i] > 0.0;
    if (isSensor(t) && s.sensors >= lim.maxSensors) ok = false;
    if (isMotor(t) && s.motors >= lim.maxMotors) ok = false;
    if (needsSlot && partSpec(t).childSlots == 0) ok = false;
    wt[i] = ok ? w.weights[i] : 0.0;
    total += wt[i];
  }
  if (total <= 0.0) return std::nullopt;
  double r = rng.uniform(0.0, total);
  for (int i = 0; i < kPartTypeCount; ++i) {
    if (wt[i] <= 0.0) continue;
    if (r < wt[i]) return static_cast<PartType>(i);
    r -= wt[i];
  }
  for (int i = kPartTypeCount - 1; i >= 0; --i)
    if (wt[i] > 0.0) return static_cast<PartType>(i);
  return std::nullopt;
}

BodyNode newPart(Rng& rng, PartType type, std::string id, int slot) {
  BodyNode n;
  n.id = std::move(id);
  n.type = type;
  n.parentSlot = slot;
  n.orientation = rng.intIn(0, 3);
  for (int i = 0; i < partSpec(type).paramCount; ++i) n.params.push_back(rng.uniform());
  return n;
}

/// Runs `attempt` on copies of `body` until one yields a body checkBody accepts (then keeps it).
bool retry(Body& body, const BodyConstraints& limits, int maxAttempts,
           const std::function<bool(Body&)>& attempt) {
  for (int i = 0; i < std::max(1, maxAttempts); ++i) {
    Body candidate = body;
    if (!attempt(candidate)) continue;
    if (checkBody(candidate, limits)) continue;
    body = std::move(candidate);
    return true;
  }
  return false;
}

/// Places `n` at a random free slot in `b`; false if there is none.
bool attachAnywhere(Body& b, BodyNode n, Rng& rng) {
  std::vector<std::pair<BodyNode*, int>> slots;
  for (const NodeRef& r : nodes(b)) {
    for (int s : freeSlots(*r.node)) slots.push_back({r.node, s});
  }
  if (slots.empty()) return false;
  auto [parent, slot] = pick(rng, slots);
  n.parentSlot = slot;
  parent->children.push_back(std::move(n));
  return true;
}

bool insertOnce(Body& b, Rng& rng, const BodyConstraints& limits, const PartWeights& weights) {
  std::vector<NodeRef> all = nodes(b);
  std::vector<std::pair<BodyNode*, int>> slots;  // every (parent, slot), taken or not
  for (const NodeRef& r : all) {
    for (int s = 0; s < partSpec(r.node->type).childSlots; ++s) slots.push_back({r.node, s});
  }
  if (slots.empty()) return false;
  auto [parent, slot] = pick(rng, slots);
  // slot is init-captured: clang before 16 (clang-tidy) cannot capture a structured binding.
  auto it = std::find_if(parent->children.begin(), parent->children.end(),
                         [slot = slot](const BodyNode& c) { return c.parentSlot == slot; });
  const bool taken = it != parent->children.end();
  auto type = randomType(rng, weights, stats(b), limits, taken);
  if (!type) return false;
  BodyNode n = newPart(rng, *type, IdAllocator(b).next(), slot);
  if (taken) {
    // Insert between the parent and the child that held the slot: the child moves to a slot of the new part.
    BodyNode old = std::move(*it);
    parent->children.erase(it);
    old.parentSlot = rng.intIn(0, partSpec(*type).childSlots - 1);
    n.children.push_back(std::move(old));
  }
  parent->children.push_back(std::move(n));
  return true;
}

}  // namespace

Json toJson(const BodyMutationConfig& c) {
  return {{"nodeInsertion", c.nodeInsertion},
          {"subtreeRemoval", c.subtreeRemoval},
          {"subtreeDuplication", c.subtreeDuplication},
          {"subtreeSwap", c.subtreeSwap},
          {"nodeRemoval", c.nodeRemoval},
          {"parameterModification", c.parameterModification},
          {"parameterSigma", c.parameterSigma},
          {"maxAttempts", c.maxAttempts}};
}

BodyMutationConfig bodyMutationConfigFromJson(const JsonCursor& c) {
  c.requireObject();
  BodyMutationConfig d, r;
  r.nodeInsertion = c.getDoubleIn("nodeInsertion", d.nodeInsertion, 0.0, 1.0);
  r.subtreeRemoval = c.getDoubleIn("subtreeRemoval", d.subtreeRemoval, 0.0, 1.0);
  r.subtreeDuplication = c.getDoubleIn("subtreeDuplication", d.subtreeDuplication, 0.0, 1.0);
  r.subtreeSwap = c.getDoubleIn("subtreeSwap", d.subtreeSwap, 0.0, 1.0);
  r.nodeRemoval = c.getDoubleIn("nodeRemoval", d.nodeRemoval, 0.0, 1.0);
  r.parameterModification = c.getDoubleIn("parameterModification", d.parameterModification, 0.0, 1.0);
  r.parameterSigma = c.getDoubleIn("parameterSigma", d.parameterSigma, 0.0, 1.0);
  r.maxAttempts = static_cast<int>(c.getIntIn("maxAttempts", d.maxAttempts, 1, 100000));
  return r;
}

const char* operatorName(BodyOperator op) {
  switch (op) {
    case BodyOperator::NodeInsertion:
      return "node_insertion";
    case BodyOperator::SubtreeRemoval:
      return "subtree_removal";
    case BodyOperator::SubtreeDuplication:
      return "subtree_duplication";
    case BodyOperator::SubtreeSwap:
      return "subtree_swap";
    case BodyOperator::NodeRemoval:
      return "node_removal";
    case BodyOperator::ParameterModification:
      return "parameter_modification";
    case BodyOperator::Crossover:
      return "crossover";
  }
  return "unknown";
}

Body randomBody(Rng& rng, int minParts, int maxParts, const BodyConstraints& limits,
                const PartWeights& weights, BodyModel model) {
  // Restarts when growth gets stuck (no valid insertion); each restart keeps the same target size.
  constexpr int kRestarts = 20;
  constexpr int kAttemptsPerPart = 100;
  int hi = std::max(1, maxParts);
  if (limits.maxParts > 0) hi = std::min(hi, limits.maxParts);
  const int lo = std::clamp(minParts, 1, hi);
  const int target = rng.intIn(lo, hi);
  Body best;
  best.model = model;
  for (int restart = 0; restart < kRestarts; ++restart) {
    Body b;
    b.model = model;
    int parts = 1;
    bool stuck = false;
    while (parts < target && !stuck) {
      stuck = true;
      for (int a = 0; a < kAttemptsPerPart; ++a) {
        Body candidate = b;
        auto type = randomType(rng, weights, stats(candidate), limits, false);
        if (!type) break;
        if (!attachAnywhere(candidate, newPart(rng, *type, IdAllocator(candidate).next(), 0), rng)) break;
        if (checkBody(candidate, limits)) continue;
        b = std::move(candidate);
        ++parts;
        stuck = false;
        break;
      }
    }
    if (parts == target) return b;
    if (stats(b).parts > stats(best).parts) best = std::move(b);
  }
  return best;  // the target was not reachable under the constraints: the largest body found
}

bool insertNode(Body& body, Rng& rng, const BodyConstraints& limits, const PartWeights& weights,
                int maxAttempts) {
  return retry(body, limits, maxAttempts, [&](Body& b) { return insertOnce(b, rng, limits, weights); });
}

bool removeSubtree(Body& body, Rng& rng, const BodyConstraints& limits, int maxAttempts) {
  if (body.root.children.empty()) return false;
  return retry(body, limits, maxAttempts, [&](Body& b) {
    std::vector<NodeRef> all = nodes(b);
    const NodeRef& r = all[1 + rng.below(all.size() - 1)];
    r.parent->children.erase(r.parent->children.begin() + static_cast<std::ptrdiff_t>(r.childIndex));
    return true;
  });
}

bool duplicateSubtree(Body& body, Rng& rng, const BodyConstraints& limits, int maxAttempts) {
  if (body.root.children.empty()) return false;
  return retry(body, limits, maxAttempts, [&](Body& b) {
    std::vector<NodeRef> all = nodes(b);
    BodyNode copy = *all[1 + rng.below(all.size() - 1)].node;
    IdAllocator(b).rename(copy);
    return attachAnywhere(b, std::move(copy), rng);
  });
}

bool swapSubtrees(Body& body, Rng& rng, const BodyConstraints& limits, int maxAttempts) {
  if (stats(body).parts < 3) return false;
  return retry(body, limits, maxAttempts, [&](Body& b) {
    std::vector<NodeRef> all = nodes(b);
    const NodeRef& x = all[1 + rng.below(all.size() - 1)];
    const NodeRef& y = all[1 + rng.below(all.size() - 1)];
    if (x.node == y.node || isAncestor(*x.node, y.node) || isAncestor(*y.node, x.node)) return false;
    // Exchange the two subtrees' positions (parent and slot); each keeps its orientation.
    BodyNode& xs = x.parent->children[x.childIndex];
    BodyNode& ys = y.parent->children[y.childIndex];
    std::swap(xs, ys);
    std::swap(xs.parentSlot, ys.parentSlot);
    return true;
  });
}

bool removeNode(Body& body, Rng& rng, const BodyConstraints& limits, int maxAttempts) {
  if (body.root.children.empty()) return false;
  return retry(body, limits, maxAttempts, [&](Body& b) {
    std::vector<NodeRef> all = nodes(b);
    const NodeRef& r = all[1 + rng.below(all.size() - 1)];
    BodyNode* parent = r.parent;
    BodyNode removed = std::move(parent->children[r.childIndex]);
    parent->children.erase(parent->children.begin() + static_cast<std::ptrdiff_t>(r.childIndex));
    // Its children move up to the parent: the first takes the freed slot, the others random free slots.
    std::vector<BodyNode> orphans = std::move(removed.children);
    if (orphans.empty()) return true;
    std::size_t first = rng.below(orphans.size());
    orphans[first].parentSlot = removed.parentSlot;
    parent->children.push_back(std::move(orphans[first]));
    for (std::size_t i = 0; i < orphans.size(); ++i) {
      if (i == first) continue;
      std::vector<int> fs = freeSlots(*parent);
      if (fs.empty()) return false;
      orphans[i].parentSlot = pick(rng, fs);
      parent->children.push_back(std::move(orphans[i]));
    }
    return true;
  });
}

bool modifyParameters(Body& body, Rng& rng, double sigma, const BodyConstraints& limits, int maxAttempts) {
  if (body.root.children.empty()) return false;
  return retry(body, limits, maxAttempts, [&](Body& b) {
    std::vector<NodeRef> all = nodes(b);
    BodyNode& n = *all[1 + rng.below(all.size() - 1)].node;
    if (n.params.empty()) {
      // Parts without parameters: the evolvable quantity is their orientation (a different quarter turn).
      n.orientation = (n.orientation + rng.intIn(1, 3)) % 4;
      return true;
    }
    for (double& p : n.params) p = std::clamp(p + rng.normal(0.0, sigma), 0.0, 1.0);
    return true;
  });
}

std::vector<BodyOperator> mutateBody(Body& body, Rng& rng, const BodyMutationConfig& c,
                                     const BodyConstraints& limits, const PartWeights& weights) {
  std::vector<BodyOperator> applied;
  auto apply = [&](double p, BodyOperator op, const std::function<bool()>& f) {
    if (rng.chance(p) && f()) applied.push_back(op);
  };
  apply(c.nodeInsertion, BodyOperator::NodeInsertion,
        [&] { return insertNode(body, rng, limits, weights, c.maxAttempts); });
  apply(c.subtreeRemoval, BodyOperator::SubtreeRemoval,
        [&] { return removeSubtree(body, rng, limits, c.maxAttempts); });
  apply(c.subtreeDuplication, BodyOperator::SubtreeDuplication,
        [&] { return duplicateSubtree(body, rng, limits, c.maxAttempts); });
  apply(c.subtreeSwap, BodyOperator::SubtreeSwap,
        [&] { return swapSubtrees(body, rng, limits, c.maxAttempts); });
  apply(c.nodeRemoval, BodyOperator::NodeRemoval,
        [&] { return removeNode(body, rng, limits, c.maxAttempts); });
  apply(c.parameterModification, BodyOperator::ParameterModification,
        [&] { return modifyParameters(body, rng, c.parameterSigma, limits, c.maxAttempts); });
  return applied;
}

Body crossoverBodies(const Body& a, const Body& b, Rng& rng, const BodyConstraints& limits, int maxAttempts) {
  Body child = a;
  if (a.root.children.empty() || b.root.children.empty()) return child;
  Body donor = b;
  std::vector<NodeRef> donorNodes = nodes(donor);
  retry(child, limits, maxAttempts, [&](Body& c) {
    std::vector<NodeRef> all = nodes(c);
    const NodeRef& target = all[1 + rng.below(all.size() - 1)];
    BodyNode graft = *donorNodes[1 + rng.below(donorNodes.size() - 1)].node;
    const int slot = target.node->parentSlot;
    BodyNode* parent = target.parent;
    parent->children.erase(parent->children.begin() + static_cast<std::ptrdiff_t>(target.childIndex));
    IdAllocator(c).rename(graft);
    graft.parentSlot = slot;
    parent->children.push_back(std::move(graft));
    return true;
  });
  return child;
}

}  // namespace recolab::body
