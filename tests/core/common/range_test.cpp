// SPDX-License-Identifier: GPL-3.0-or-later
// ValueRange, the range every field table states: which values it admits, how it is written, and the
// reason it gives for a value outside (hand-written expectations).

#include "recolab/common/range.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace recolab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ValueRange, OpenEndsExcludeTheirBoundAndNanIsNeverInside) {
  const ValueRange r{0.0, 3600.0, true, false};
  EXPECT_FALSE(r.contains(0.0));
  EXPECT_TRUE(r.contains(1e-300));
  EXPECT_TRUE(r.contains(3600.0));
  EXPECT_FALSE(r.contains(3600.0000001));
  EXPECT_FALSE(r.contains(std::nan("")));
  EXPECT_FALSE((ValueRange{0.0, 1.0, false, true}).contains(1.0));
  EXPECT_TRUE(ValueRange{}.contains(-1e300));  // no bound at all
  EXPECT_FALSE(ValueRange{}.contains(std::nan("")));
}

TEST(ValueRange, TextWritesIntervalsAndOneSidedBounds) {
  EXPECT_EQ((ValueRange{0.0, 1.0}).text(), "[0, 1]");
  EXPECT_EQ((ValueRange{0.0, 3600.0, true}).text(), "(0, 3600]");
  EXPECT_EQ((ValueRange{0.0, 1.0, false, true}).text(), "[0, 1)");
  EXPECT_EQ((ValueRange{1.0, kInf}).text(true), "≥ 1");
  EXPECT_EQ((ValueRange{0.0, kInf, true}).text(), "> 0");
  EXPECT_EQ((ValueRange{-kInf, 5.0}).text(), "≤ 5");
  EXPECT_EQ((ValueRange{-kInf, 5.0, false, true}).text(), "< 5");
  EXPECT_EQ(ValueRange{}.text(), "");
  // Whole numbers in full, fractions as messages quote them.
  EXPECT_EQ((ValueRange{0.0, 1e6}).text(), "[0, 1000000]");
  EXPECT_EQ((ValueRange{1e-4, 10.0}).text(), "[0.0001, 10]");
  // A whole-number field's top at the largest int is its type's, not a bound.
  EXPECT_EQ((ValueRange{1.0, static_cast<double>(std::numeric_limits<int>::max())}).text(true), "≥ 1");
  EXPECT_FALSE((ValueRange{1.0, static_cast<double>(std::numeric_limits<int>::max())}).bounded(true));
  EXPECT_TRUE((ValueRange{1.0, static_cast<double>(std::numeric_limits<int>::max())}).bounded(false));
}

TEST(ValueRange, ProblemSaysWhatIsAdmittedAndWhatWasGiven) {
  EXPECT_EQ((ValueRange{0.0, 100.0}).problem(50.0), "");
  EXPECT_EQ((ValueRange{0.0, 100.0}).problem(-1.0), "must be in [0, 100], got -1");
  EXPECT_EQ((ValueRange{0.0, 1000.0, true}).problem(-1.0, false, "m"), "must be in (0, 1000] m, got -1");
  EXPECT_EQ((ValueRange{0.0, kInf, true}).problem(0.0), "must be greater than 0, got 0");
  EXPECT_EQ((ValueRange{1.0, kInf}).problem(0.0, true), "must be at least 1, got 0");
  EXPECT_EQ((ValueRange{-kInf, 5.0}).problem(6.5, false, "s"), "must be at most 5 s, got 6.5");
  EXPECT_EQ((ValueRange{-kInf, 5.0, false, true}).problem(5.0), "must be less than 5, got 5");
  EXPECT_EQ(ValueRange{}.problem(std::nan("")), "must be a number, got nan");
  // A whole number beyond a long long is quoted as a number, not cast.
  EXPECT_EQ((ValueRange{0.0, 3.0}).problem(9.3e18, true), "must be in [0, 3], got 9.3e+18");
  // A whole-number field bounded only by its type: the range writes no top, the reason still names it.
  const ValueRange anyInt{0.0, 2147483647.0};
  EXPECT_EQ(anyInt.text(true), "≥ 0");
  EXPECT_EQ(anyInt.problem(4294967297.0, true), "must be at most 2147483647, got 4294967297");
  EXPECT_EQ(anyInt.problem(-2.0, true), "must be at least 0, got -2");
}

}  // namespace
}  // namespace recolab
