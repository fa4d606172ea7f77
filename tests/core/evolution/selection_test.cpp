// SPDX-License-Identifier: GPL-3.0-or-later
// Selection on hand-made fitness lists: the tournament against a hand-worked Rng sequence, survivor
// ranking, the inbreeding coefficient and the diversity measure.

#include <gtest/gtest.h>

#include <cmath>

#include "recolab/evolution/evolver.hpp"
#include "recolab/evolution/population_stats.hpp"
#include "support/fixtures.hpp"

namespace recolab::evolution {
namespace {

// The first raw outputs of Rng(7), printed once and pinned here: the picks below were worked out by hand
// from them (below(n) is v % n; rejection never triggers for n = 3 or 4 at these values).
constexpr std::uint64_t kRng7[] = {16364480853149029173ULL, 11231382816576475842ULL, 4582443774187606656ULL,
                                   3262406405382615804ULL,  11881015880564504792ULL, 7552929092594550303ULL,
                                   10850420402564519843ULL, 1891102468290564664ULL};

TEST(BinaryTournament, RngSequenceIsThePinnedOne) {
  Rng r(7);
  for (auto v : kRng7) EXPECT_EQ(r.next(), v);
}

TEST(BinaryTournament, PicksMatchHandWorkedDraws) {
  // Draw pairs (a = v % 4, then b = v % 3, shifted past a): (1,0) (0,1) (0,1) (3,1).
  // Fitness 3.0, 0.5, 1.0, 3.0: winners 0, 0, 0, 3.
  Rng r(7);
  const std::vector<int> picks = binaryTournament({3.0, 0.5, 1.0, 3.0}, 4, r);
  EXPECT_EQ(picks, (std::vector<int>{0, 0, 0, 3}));
}

TEST(BinaryTournament, TiesGoToTheLowerIndex) {
  // Pairs for n = 2: a = v1 % 2 = 1, b = 0; then a = v3 % 2 = 0, b = 1. Equal fitness: index 0 both times.
  Rng r(7);
  EXPECT_EQ(binaryTournament({2.0, 2.0}, 2, r), (std::vector<int>{0, 0}));
}

TEST(BinaryTournament, WorstNeverWinsAndBestWinsAboutTwoInN) {
  // With distinct contestants the strict worst always loses; the strict best wins whenever drawn (2/n).
  const std::vector<double> f{0.3, 0.9, 0.1, 0.5, 0.7};
  Rng r(11);
  const int picks = 20000;
  const auto v = binaryTournament(f, picks, r);
  int best = 0;
  for (int p : v) {
    EXPECT_NE(p, 2);
    best += p == 1 ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(best) / picks, 2.0 / 5.0, 0.02);
}

TEST(BinaryTournament, SingleRobotAndEmptyPopulation) {
  Rng r(1);
  EXPECT_EQ(binaryTournament({1.0}, 3, r), (std::vector<int>{0, 0, 0}));
  EXPECT_THROW(binaryTournament({}, 1, r), Error);
}

TEST(BestIndices, StableForTiesAndTruncates) {
  EXPECT_EQ(bestIndices({1.0, 3.0, 2.0, 3.0, 0.0}, 3), (std::vector<int>{1, 3, 2}));
  EXPECT_EQ(bestIndices({1.0, 1.0, 1.0}, 2), (std::vector<int>{0, 1}));
  EXPECT_EQ(bestIndices({0.5, 0.2}, 5), (std::vector<int>{0, 1}));
}

TEST(Inbreeding, Equation61) {
  // ΔF = 1 − (1 − 1/(2N))^t by hand: N = 20, t = 1 → 1/40; N = 10, t = 2 → 1 − 0.95² = 0.0975.
  EXPECT_NEAR(inbreedingCoefficient(20, 1), 0.025, test::kTight);
  EXPECT_NEAR(inbreedingCoefficient(10, 2), 0.0975, test::kTight);
  EXPECT_EQ(inbreedingCoefficient(10, 0), 0.0);
  // The thesis: N = 10 reaches ~1 by 100 generations (1 − 0.95^100 ≈ 0.994).
  EXPECT_NEAR(inbreedingCoefficient(10, 100), 1.0 - std::pow(0.95, 100), test::kTight);
  EXPECT_GT(inbreedingCoefficient(10, 100), 0.99);
}

StoredRobot withBody(body::Body b, double fitness) {
  StoredRobot s;
  s.robot.body = std::move(b);
  s.result.score.fitness = fitness;
  return s;
}

body::Body coreWith(body::PartType t, int slot, int orientation, const std::string& id) {
  body::Body b;
  body::BodyNode n;
  n.id = id;
  n.type = t;
  n.parentSlot = slot;
  n.orientation = orientation;
  n.params.assign(static_cast<std::size_t>(body::partSpec(t).paramCount), 0.5);
  b.root.children.push_back(n);
  return b;
}

TEST(PopulationStats, SummaryAndShapeDiversityByHand) {
  // Shapes: two identical hinge bodies (ids and parameters differ, shape is the same), one brick, a lone
  // core.
  auto hingeA = coreWith(body::PartType::ActiveHinge, 0, 0, "P1");
  auto hingeB = coreWith(body::PartType::ActiveHinge, 0, 0, "P9");
  auto brick = coreWith(body::PartType::FixedBrick, 0, 0, "P1");
  std::vector<StoredRobot> pop{withBody(hingeA, 4.0), withBody(hingeB, 2.0), withBody(brick, 1.0),
                               withBody(body::Body{}, 1.0)};
  pop[3].result.valid = false;  // invalid robots count as fitness 0 whatever was stored
  const GenerationStats s = populationStats(pop, 3, 4);
  EXPECT_EQ(s.generation, 3);
  EXPECT_DOUBLE_EQ(s.best, 4.0);
  EXPECT_DOUBLE_EQ(s.worst, 0.0);
  EXPECT_DOUBLE_EQ(s.mean, 7.0 / 4.0);
  // Deviations 2.25, 0.25, -0.75, -1.75: squares sum 5.0 + ... = 5.0625 + 0.0625 + 0.5625 + 3.0625 = 8.75.
  EXPECT_NEAR(s.stddev, std::sqrt(8.75 / 4.0), test::kTight);
  EXPECT_DOUBLE_EQ(s.diversity, 3.0 / 4.0);
  EXPECT_NEAR(s.inbreeding, 1.0 - std::pow(1.0 - 1.0 / 8.0, 3), test::kTight);
  // Orientation changes the shape.
  EXPECT_NE(bodyShape(hingeA), bodyShape(coreWith(body::PartType::ActiveHinge, 0, 1, "P1")));
  EXPECT_EQ(bodyShape(hingeA), bodyShape(hingeB));
}

}  // namespace
}  // namespace recolab::evolution
