// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/fitness/nsga2.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "recolab/common/error.hpp"

namespace recolab::fitness {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check(const Objectives& objectives) {
  if (objectives.empty()) return;
  const std::size_t m = objectives.front().size();
  for (std::size_t i = 0; i < objectives.size(); ++i) {
    if (objectives[i].size() != m) {
      throw Error("NSGA-II: individual " + std::to_string(i) + " has " +
                  std::to_string(objectives[i].size()) + " objectives, individual 0 has " +
                  std::to_string(m));
    }
    for (double v : objectives[i])
      if (std::isnan(v)) throw Error("NSGA-II: individual " + std::to_string(i) + " has a NaN objective");
  }
}

}  // namespace

bool dominates(const std::vector<double>& a, const std::vector<double>& b) {
  bool better = false;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) {
    if (a[k] < b[k]) return false;
    if (a[k] > b[k]) better = true;
  }
  return better;
}

std::vector<std::vector<int>> nonDominatedFronts(const Objectives& objectives) {
  check(objectives);
  const int n = static_cast<int>(objectives.size());
  // Deb's bookkeeping: who each individual dominates, and by how many it is dominated.
  std::vector<std::vector<int>> dominated(static_cast<std::size_t>(n));
  std::vector<int> dominatedBy(static_cast<std::size_t>(n), 0);
  for (int p = 0; p < n; ++p) {
    for (int q = p + 1; q < n; ++q) {
      if (dominates(objectives[p], objectives[q])) {
        dominated[p].push_back(q);
        ++dominatedBy[q];
      } else if (dominates(objectives[q], objectives[p])) {
        dominated[q].push_back(p);
        ++dominatedBy[p];
      }
    }
  }
  std::vector<std::vector<int>> fronts;
  std::vector<int> current;
  for (int p = 0; p < n; ++p)
    if (dominatedBy[p] == 0) current.push_back(p);
  while (!current.empty()) {
    std::vector<int> next;
    for (int p : current) {
      for (int q : dominated[p])
        if (--dominatedBy[q] == 0) next.push_back(q);
    }
    std::sort(next.begin(), next.end());
    fronts.push_back(std::move(current));
    current = std::move(next);
  }
  return fronts;
}

std::vector<double> crowdingDistances(const Objectives& objectives, const std::vector<int>& front) {
  const std::size_t size = front.size();
  std::vector<double> distance(size, 0.0);
  if (size <= 2) {
    std::fill(distance.begin(), distance.end(), kInf);
    return distance;
  }
  const std::size_t m = objectives[static_cast<std::size_t>(front.front())].size();
  std::vector<std::size_t> order(size);
  for (std::size_t k = 0; k < m; ++k) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    auto value = [&](std::size_t i) { return objectives[static_cast<std::size_t>(front[i])][k]; };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return value(a) < value(b); });
    const double lo = value(order.front()), hi = value(order.back());
    if (!(hi > lo)) continue;  // constant on this front: no information
    distance[order.front()] = kInf;
    distance[order.back()] = kInf;
    for (std::size_t j = 1; j + 1 < size; ++j) {
      if (std::isinf(distance[order[j]])) continue;
      distance[order[j]] += (value(order[j + 1]) - value(order[j - 1])) / (hi - lo);
    }
  }
  return distance;
}

Nsga2Ranking nsga2Rank(const Objectives& objectives) {
  Nsga2Ranking r;
  r.rank.assign(objectives.size(), 0);
  r.crowding.assign(objectives.size(), 0.0);
  const auto fronts = nonDominatedFronts(objectives);
  for (std::size_t f = 0; f < fronts.size(); ++f) {
    const auto d = crowdingDistances(objectives, fronts[f]);
    for (std::size_t i = 0; i < fronts[f].size(); ++i) {
      r.rank[static_cast<std::size_t>(fronts[f][i])] = static_cast<int>(f);
      r.crowding[static_cast<std::size_t>(fronts[f][i])] = d[i];
    }
  }
  return r;
}

bool crowdedBetter(const Nsga2Ranking& ranking, int a, int b) {
  const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
  if (ranking.rank[ia] != ranking.rank[ib]) return ranking.rank[ia] < ranking.rank[ib];
  return ranking.crowding[ia] > ranking.crowding[ib];
}

std::vector<int> nsga2Select(const std::vector<std::vector<double>>& objectives, int mu) {
  if (mu < 0) throw Error("NSGA-II: cannot select " + std::to_string(mu) + " survivors");
  const auto fronts = nonDominatedFronts(objectives);
  std::vector<int> chosen;
  chosen.reserve(objectives.size());
  const auto want = static_cast<std::size_t>(mu);
  for (const auto& front : fronts) {
    if (chosen.size() >= want) break;
    // Every front is ordered by crowding too, so the result is a full ranking, best first.
    const auto d = crowdingDistances(objectives, front);
    std::vector<std::size_t> order(front.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d[a] > d[b]; });
    for (std::size_t i : order) {
      if (chosen.size() >= want) break;
      chosen.push_back(front[i]);
    }
  }
  return chosen;
}

}  // namespace recolab::fitness
