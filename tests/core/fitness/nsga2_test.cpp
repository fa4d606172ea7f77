// SPDX-License-Identifier: GPL-3.0-or-later
// NSGA-II: fronts, crowding distances and selection on a small set worked out by hand, and the front
// definition checked on random sets.

#include "recolab/fitness/nsga2.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "recolab/common/error.hpp"
#include "recolab/common/rng.hpp"
#include "support/fixtures.hpp"

namespace recolab::fitness {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Both objectives maximised.
//   0 (1,5)  1 (2,4)  2 (3,3)  3 (5,1)  7 (3,3): nobody dominates them       -> front 0
//   4 (2,2): dominated by 1, 2, 7;   6 (4,1): dominated by 3 only             -> front 1
//   5 (1,1): dominated by 4 as well                                          -> front 2
const Objectives kSet = {{1, 5}, {2, 4}, {3, 3}, {5, 1}, {2, 2}, {1, 1}, {4, 1}, {3, 3}};

TEST(Nsga2, Dominance) {
  EXPECT_TRUE(dominates({2, 4}, {2, 2}));
  EXPECT_FALSE(dominates({2, 2}, {2, 4}));
  EXPECT_FALSE(dominates({3, 3}, {3, 3}));  // equal: neither
  EXPECT_FALSE(dominates({1, 5}, {5, 1}));
}

TEST(Nsga2, FrontsByHand) {
  const auto fronts = nonDominatedFronts(kSet);
  ASSERT_EQ(fronts.size(), 3u);
  EXPECT_EQ(fronts[0], (std::vector<int>{0, 1, 2, 3, 7}));
  EXPECT_EQ(fronts[1], (std::vector<int>{4, 6}));
  EXPECT_EQ(fronts[2], (std::vector<int>{5}));
  EXPECT_TRUE(nonDominatedFronts({}).empty());
}

TEST(Nsga2, CrowdingByHand) {
  // Front 0 sorted by objective 0: 0(1) 1(2) 2(3) 7(3) 3(5), range 4 -> 1: (3−1)/4, 2: (3−2)/4, 7: (5−3)/4.
  // By objective 1: 3(1) 2(3) 7(3) 1(4) 0(5), range 4 -> 2: (3−1)/4, 7: (4−3)/4, 1: (5−3)/4.
  // Extremes 0 and 3 are infinite. Totals: 1 = 1.0, 2 = 0.75, 7 = 0.75.
  const auto d = crowdingDistances(kSet, {0, 1, 2, 3, 7});
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[0], kInf);
  EXPECT_NEAR(d[1], 1.0, test::kTight);
  EXPECT_NEAR(d[2], 0.75, test::kTight);
  EXPECT_EQ(d[3], kInf);
  EXPECT_NEAR(d[4], 0.75, test::kTight);
  // Two members: both extremes.
  EXPECT_EQ(crowdingDistances(kSet, {4, 6}), (std::vector<double>{kInf, kInf}));
  // An objective constant on the front adds nothing: only objective 0 spreads (0, 1, 3) over range 3.
  const Objectives flat = {{0, 7}, {1, 7}, {3, 7}};
  const auto f = crowdingDistances(flat, {0, 1, 2});
  EXPECT_EQ(f[0], kInf);
  EXPECT_NEAR(f[1], 1.0, test::kTight);
  EXPECT_EQ(f[2], kInf);
}

TEST(Nsga2, SelectionByHand) {
  // Front 0 has 5 members; ordered by crowding: 0 (inf), 3 (inf), 1 (1.0), 2 (0.75), 7 (0.75; lower index 2
  // first). Then front 1: 4, 6 (both inf), then 5.
  EXPECT_EQ(nsga2Select(kSet, 3), (std::vector<int>{0, 3, 1}));
  EXPECT_EQ(nsga2Select(kSet, 6), (std::vector<int>{0, 3, 1, 2, 7, 4}));
  EXPECT_EQ(nsga2Select(kSet, 8), (std::vector<int>{0, 3, 1, 2, 7, 4, 6, 5}));
  EXPECT_EQ(nsga2Select(kSet, 20), nsga2Select(kSet, 8));
  EXPECT_TRUE(nsga2Select(kSet, 0).empty());
  EXPECT_THROW(nsga2Select(kSet, -1), Error);
}

TEST(Nsga2, CrowdedComparison) {
  const Nsga2Ranking r = nsga2Rank(kSet);
  EXPECT_EQ(r.rank, (std::vector<int>{0, 0, 0, 0, 1, 2, 1, 0}));
  EXPECT_TRUE(crowdedBetter(r, 1, 4));  // better front
  EXPECT_FALSE(crowdedBetter(r, 4, 1));
  EXPECT_TRUE(crowdedBetter(r, 1, 2));   // same front, less crowded
  EXPECT_TRUE(crowdedBetter(r, 0, 1));   // an extreme beats an inner point
  EXPECT_FALSE(crowdedBetter(r, 2, 7));  // a full tie: neither wins
  EXPECT_FALSE(crowdedBetter(r, 7, 2));
}

TEST(Nsga2, BadInput) {
  EXPECT_THROW(nonDominatedFronts({{1, 2}, {1}}), Error);
  EXPECT_THROW(nonDominatedFronts({{1, std::nan("")}}), Error);
}

TEST(Nsga2, FrontsSatisfyTheDefinitionOnRandomSets) {
  // Independent check of the definition: nobody in front k is dominated by anyone in front k or later, and
  // everyone in front k > 0 is dominated by someone in front k − 1.
  Rng rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = rng.intIn(1, 40), m = rng.intIn(1, 4);
    Objectives o(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(m)));
    for (auto& row : o)
      for (auto& v : row) v = static_cast<double>(rng.intIn(0, 6));  // small range: many ties
    const auto fronts = nonDominatedFronts(o);
    std::size_t total = 0;
    for (std::size_t k = 0; k < fronts.size(); ++k) {
      total += fronts[k].size();
      for (int p : fronts[k]) {
        for (std::size_t l = k; l < fronts.size(); ++l)
          for (int q : fronts[l]) EXPECT_FALSE(dominates(o[q], o[p])) << "trial " << trial;
        if (k == 0) continue;
        bool dominated = false;
        for (int q : fronts[k - 1]) dominated = dominated || dominates(o[q], o[p]);
        EXPECT_TRUE(dominated) << "trial " << trial;
      }
    }
    EXPECT_EQ(total, static_cast<std::size_t>(n));
    // Selection keeps whole better fronts first.
    const int mu = rng.intIn(0, n);
    const auto chosen = nsga2Select(o, mu);
    ASSERT_EQ(chosen.size(), static_cast<std::size_t>(mu));
    const Nsga2Ranking r = nsga2Rank(o);
    for (std::size_t i = 1; i < chosen.size(); ++i) EXPECT_LE(r.rank[chosen[i - 1]], r.rank[chosen[i]]);
    const int worstChosen = chosen.empty() ? -1 : r.rank[chosen.back()];
    for (int i = 0; i < n; ++i) {
      if (std::find(chosen.begin(), chosen.end(), i) == chosen.end()) {
        EXPECT_GE(r.rank[i], worstChosen);
      }
    }
  }
}

}  // namespace
}  // namespace recolab::fitness
