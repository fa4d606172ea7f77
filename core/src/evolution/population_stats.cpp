// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/evolution/population_stats.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "recolab/body/parts.hpp"

namespace recolab::evolution {

namespace {

void appendShape(const body::BodyNode& n, std::string& out) {
  out += partSpec(n.type).name;
  out += '@';
  out += std::to_string(n.parentSlot);
  out += '/';
  out += std::to_string(n.orientation);
  if (n.children.empty()) return;
  out += '(';
  // Children in slot order, so the same tree always reads the same.
  std::vector<const body::BodyNode*> kids;
  for (const auto& c : n.children) kids.push_back(&c);
  std::stable_sort(kids.begin(), kids.end(), [](auto* a, auto* b) { return a->parentSlot < b->parentSlot; });
  for (std::size_t i = 0; i < kids.size(); ++i) {
    if (i) out += ',';
    appendShape(*kids[i], out);
  }
  out += ')';
}

}  // namespace

double inbreedingCoefficient(int populationSize, int generation) {
  if (populationSize <= 0 || generation <= 0) return 0.0;
  return 1.0 - std::pow(1.0 - 1.0 / (2.0 * populationSize), generation);
}

std::string bodyShape(const body::Body& body) {
  std::string s;
  appendShape(body.root, s);
  return s;
}

double shapeDiversity(const std::vector<StoredRobot>& population) {
  if (population.empty()) return 0.0;
  std::set<std::string> shapes;
  for (const auto& p : population) shapes.insert(bodyShape(p.robot.body));
  return static_cast<double>(shapes.size()) / static_cast<double>(population.size());
}

GenerationStats populationStats(const std::vector<StoredRobot>& population, int generation, int mu) {
  GenerationStats s;
  s.generation = generation;
  if (!population.empty()) {
    double sum = 0.0;
    s.best = -INFINITY;
    s.worst = INFINITY;
    for (const auto& p : population) {
      const double f = p.result.valid ? p.result.score.fitness : 0.0;
      sum += f;
      s.best = std::max(s.best, f);
      s.worst = std::min(s.worst, f);
    }
    const double n = static_cast<double>(population.size());
    s.mean = sum / n;
    double sq = 0.0;
    for (const auto& p : population) {
      const double d = (p.result.valid ? p.result.score.fitness : 0.0) - s.mean;
      sq += d * d;
    }
    s.stddev = std::sqrt(sq / n);
  }
  s.diversity = shapeDiversity(population);
  s.inbreeding = inbreedingCoefficient(mu, generation);
  return s;
}

}  // namespace recolab::evolution
