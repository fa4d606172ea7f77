// SPDX-License-Identifier: GPL-3.0-or-later
// Common utilities: the RNG's reference values and statistics, seed derivation, JSON cursor errors.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "recolab/common/json.hpp"
#include "recolab/common/rng.hpp"
#include "support/fixtures.hpp"

namespace recolab {
namespace {

TEST(SplitMix64, MatchesTheReferenceSequence) {
  // Reference: Vigna's splitmix64.c seeded with 0 yields these first outputs (state += golden gamma first).
  EXPECT_EQ(splitMix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitMix64(0x9E3779B97F4A7C15ULL), 0x6E789E6AA1B965F4ULL);
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

TEST(Rng, StateRoundTripContinuesTheStream) {
  Rng a(7);
  for (int i = 0; i < 10; ++i) a.next();
  Rng b = Rng::fromStateString(a.stateString());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.next(), b.next());
  EXPECT_THROW(Rng::fromStateString("xyz"), Error);
}

TEST(Rng, UniformAndNormalHaveTheRightMoments) {
  Rng r(1);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    const double g = r.normal(2.0, 3.0);
    sn += g;
    sn2 += g * g;
  }
  // Standard errors: uniform mean 1/sqrt(12n) ~ 6.5e-4, normal mean 3/sqrt(n) ~ 6.7e-3.
  EXPECT_NEAR(su / n, 0.5, 4e-3);
  EXPECT_NEAR(su2 / n - (su / n) * (su / n), 1.0 / 12.0, 2e-3);
  EXPECT_NEAR(sn / n, 2.0, 0.04);
  EXPECT_NEAR(std::sqrt(sn2 / n - (sn / n) * (sn / n)), 3.0, 0.04);
}

TEST(Rng, BelowIsUniformOverItsRange) {
  Rng r(3);
  int counts[6] = {};
  for (int i = 0; i < 60000; ++i) ++counts[r.below(6)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
  for (int i = 0; i < 1000; ++i) {
    const int v = r.intIn(-2, 2);
    EXPECT_GE(v, -2);
    EXPECT_LE(v, 2);
  }
}

TEST(DeriveSeed, DependsOnEveryInput) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t run : {1ULL, 2ULL})
    for (std::uint64_t id : {1ULL, 2ULL, 3ULL})
      for (Purpose p : {Purpose::Variation, Purpose::Evaluation, Purpose::Trial})
        for (std::uint64_t extra : {0ULL, 1ULL}) seen.insert(deriveSeed(run, id, p, extra));
  EXPECT_EQ(seen.size(), 2u * 3u * 3u * 2u);
  EXPECT_EQ(deriveSeed(5, 9, Purpose::Trial, 1), deriveSeed(5, 9, Purpose::Trial, 1));
}

TEST(JsonCursor, ReportsThePathOfABadField) {
  const Json j = Json::parse(R"({"ea": {"mu": 0, "name": 3, "list": [1, "two"]}})");
  JsonCursor c(j, "exp.json");
  try {
    c["ea"].getIntIn("mu", 20, 1, 1000);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(std::string(e.what()), "exp.json: /ea/mu: must be in [1, 1000], got 0");
    EXPECT_EQ(e.path(), "/ea/mu");
  }
  EXPECT_THROW(c["ea"]["name"].getString(), FieldError);
  EXPECT_THROW(c["ea"]["list"].at(1).getDouble(), FieldError);
  EXPECT_THROW(c["missing"], FieldError);
  EXPECT_EQ(c["ea"].getInt("absent", 5), 5);
  EXPECT_EQ(c["ea"]["list"].at(0).getInt(), 1);
}

TEST(ParseJson, TruncatedInputGivesFileLineColumn) {
  try {
    parseJson("{\"a\": [1,\n 2,", "robot.json");
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("robot.json:2:", 0), 0u) << what;
  }
}

}  // namespace
}  // namespace recolab
