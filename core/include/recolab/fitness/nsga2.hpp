// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file NSGA-II building blocks (Deb et al. 2002) for multi-objective selection (SPEC §5.5): fast
/// non-dominated sorting, crowding distance, the crowded-comparison operator and survivor selection.
/// Every objective is MAXIMISED. All functions are deterministic: ties are broken by the lower index.

#include <limits>
#include <vector>

namespace recolab::fitness {

/// Objective vectors, one row per individual, all rows the same length.
using Objectives = std::vector<std::vector<double>>;

/// True if `a` is at least as good as `b` in every objective and better in one (maximising).
bool dominates(const std::vector<double>& a, const std::vector<double>& b);

/// Fast non-dominated sorting: fronts[0] holds the individuals nobody dominates, fronts[1] those dominated
/// only by fronts[0], and so on; indices ascending within a front. Throws Error for ragged rows or NaN.
std::vector<std::vector<int>> nonDominatedFronts(const Objectives& objectives);

/// Crowding distance of each member of `front` (same order as `front`): per objective, the two extremes get
/// +infinity and inner points the gap between their neighbours divided by the objective's range on the
/// front; summed over objectives. An objective that is constant on the front adds nothing (it cannot tell
/// members apart). Fronts of one or two members are all +infinity.
std::vector<double> crowdingDistances(const Objectives& objectives, const std::vector<int>& front);

/// Rank (front number, 0 = best) and crowding distance of every individual.
struct Nsga2Ranking {
  std::vector<int> rank;
  std::vector<double> crowding;
};
Nsga2Ranking nsga2Rank(const Objectives& objectives);

/// The crowded-comparison operator ≺n for tournaments: true if `a` beats `b` (lower rank, or the same rank
/// and larger crowding distance). Neither beats the other on a full tie.
bool crowdedBetter(const Nsga2Ranking& ranking, int a, int b);

/// Survivor selection: indices of the `mu` individuals NSGA-II keeps, BEST FIRST — whole fronts in order,
/// the last, partly fitting front by decreasing crowding distance (lower index on ties). `mu` larger than
/// the population keeps everyone (still ordered). Throws Error for mu < 0.
std::vector<int> nsga2Select(const std::vector<std::vector<double>>& objectives, int mu);

}  // namespace recolab::fitness
