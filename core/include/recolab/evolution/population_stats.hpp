// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Per-generation statistics of a population: fitness summary, a measured diversity, and the
/// inbreeding coefficient of Eq. 6.1.

#include <string>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/evolution/run_store.hpp"

namespace recolab::evolution {

/// ΔF = 1 − (1 − 1/(2N))^t (thesis Eq. 6.1): N = population size (μ), t = generations elapsed.
double inbreedingCoefficient(int populationSize, int generation);

/// The body's shape: its tree of part types, parent slots and orientations, ignoring part ids and
/// continuous parameters (two bodies with the same string look alike to the eye).
std::string bodyShape(const body::Body& body);

/// Diversity: the fraction of distinct body shapes in the population, in (0, 1] (1 = all different,
/// 1/N = all the same shape). 0 for an empty population.
double shapeDiversity(const std::vector<StoredRobot>& population);

/// best / mean / stddev (population, divisor N) / worst of the selection fitness (invalid robots count as 0),
/// diversity and inbreeding for `generation` with N = `mu`. evaluations/invalid/seconds are left 0.
GenerationStats populationStats(const std::vector<StoredRobot>& population, int generation, int mu);

}  // namespace recolab::evolution
