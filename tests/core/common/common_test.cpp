// SPDX-License-Identifier: GPL-3.0-or-later
// Common utilities: the RNG's reference values and statistics, seed derivation, JSON cursor errors.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "recolab/common/json.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/common/words.hpp"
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

// Expects parseJson(text) to throw an Error starting with `prefix` and containing `fragment`.
void expectParseError(const std::string& text, const std::string& prefix, const std::string& fragment) {
  try {
    parseJson(text, "in.json");
    ADD_FAILURE() << "no error for " << text.substr(0, 40);
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(ParseJson, NumbersBeyondDoubleGiveFileLineColumn) {
  // Once "internal error: ... number overflow" with no position.
  expectParseError("{\n  \"x\": 1e309}", "in.json:2:", "number overflow");
  expectParseError("[-1e400]", "in.json:1:", "number overflow");
  EXPECT_EQ(parseJson("[1e308]").at(0).get<double>(), 1e308);
}

TEST(ParseJson, NestingIsLimitedBeforeParsing) {
  // 100,000 nested arrays once overflowed the stack; the first bracket past the limit is named.
  expectParseError(std::string(100000, '['), "in.json:1:257:", "nesting deeper than 256");
  expectParseError("{\"a\":\n" + std::string(300, '{'), "in.json:2:256:", "nesting deeper");
  // At the limit it parses; brackets inside strings (even after an escaped quote) do not count.
  EXPECT_NO_THROW(parseJson(std::string(256, '[') + std::string(256, ']')));
  EXPECT_NO_THROW(parseJson("[\"\\\"" + std::string(1000, '[') + "\"]"));
}

TEST(JsonCursor, UnknownKeysAreErrorsNamingTheNearestKnownKey) {
  const Json j =
      parseJson(R"({"ea": {"muu": 7, "lambda": 2}, "list": [{"x": 1, "y": 2}], "free": {"q": 1}})");
  auto decode = [](const JsonCursor& c) {
    (void)c["ea"].getInt("mu", 1);
    (void)c["ea"].getInt("lambda", 1);
    for (std::size_t i = 0; i < c["list"].size(); ++i) (void)c["list"].at(i)["x"].getDouble();
    c["free"].acceptAllKeys();
    return 0;
  };
  try {
    decodeDocument(j, "exp.json", decode);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.path(), "/ea/muu");
    EXPECT_EQ(e.reason(), "unknown key 'muu' (did you mean 'mu'?)");
  }
  // A plain cursor does not check (documents built in code, stored runs).
  EXPECT_NO_THROW(decode(JsonCursor(j, "x")));
  // Array elements are checked too; keys are JSON-pointer escaped.
  const Json k = parseJson(R"({"ea": {}, "list": [{"x": 1, "a/b": 2}], "free": {}})");
  try {
    decodeDocument(k, "exp.json", decode);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.path(), "/list/0/a~1b");
    EXPECT_NE(e.reason().find("known keys here: x"), std::string::npos) << e.reason();
  }
}

TEST(JsonFileKind, RecognisesEveryKindByItsShape) {
  EXPECT_EQ(jsonFileKind(parseJson(R"({"format": "recolab-robot"})")), "robot");
  EXPECT_EQ(jsonFileKind(parseJson(R"({"body": {"id": "Core", "type": "core"}})")), "robot");
  EXPECT_EQ(jsonFileKind(parseJson(R"({"body": {"part": []}, "brain": {}})")), "RoboGen robot");
  EXPECT_EQ(jsonFileKind(parseJson(R"({"ea": {"mu": 3}})")), "experiment");
  EXPECT_EQ(jsonFileKind(parseJson(R"({"body": {"minParts": 2}, "sim": {}})")), "experiment");
  EXPECT_EQ(jsonFileKind(parseJson(R"({"size": [4, 4]})")), "arena");
  EXPECT_EQ(jsonFileKind(parseJson(R"({"timeStep": 0.005})")), "simulation settings");
  EXPECT_EQ(jsonFileKind(parseJson(R"([1, 2])")), "");
  EXPECT_THROW(requireFileKind(parseJson(R"({"ea": {}})"), "e.json", "arena"), Error);
  EXPECT_NO_THROW(requireFileKind(parseJson(R"({"body": {"part": []}})"), "r.json", "robot"));
  EXPECT_NO_THROW(requireFileKind(parseJson(R"({"name": "x"})"), "a.json", "arena"));
}

// The word table of an enumeration (common/words.hpp): the current word is written, current and former words
// are read, only current ones are offered and listed; a word matches exactly.
enum class Shade { Light, Dark, Grey };
constexpr EnumWord<Shade> kShadeWords[] = {
    {Shade::Light, "light"}, {Shade::Dark, "dark"}, {Shade::Dark, "black", true}, {Shade::Grey, "grey"}};

TEST(EnumWords, WriteCurrentReadFormerListCurrent) {
  static_assert(wordOf(kShadeWords, Shade::Dark) == "dark");
  static_assert(fromWord(kShadeWords, "black") == Shade::Dark);
  EXPECT_EQ(wordOf(kShadeWords, Shade::Grey), "grey");
  EXPECT_EQ(fromWord(kShadeWords, "light"), Shade::Light);
  EXPECT_EQ(fromWord(kShadeWords, "Light"), std::nullopt);
  EXPECT_EQ(fromWord(kShadeWords, "ligh"), std::nullopt);
  EXPECT_EQ(fromWord(kShadeWords, ""), std::nullopt);
  EXPECT_EQ(currentWords(kShadeWords), (std::vector<std::string>{"light", "dark", "grey"}));
  EXPECT_EQ(wordList(kShadeWords), R"("light", "dark" or "grey")");
  constexpr EnumWord<Shade> kTwo[] = {{Shade::Light, "light"}, {Shade::Dark, "dark"}};
  EXPECT_EQ(wordList(kTwo), R"("light" or "dark")");
  constexpr EnumWord<Shade> kOne[] = {{Shade::Grey, "grey"}};
  EXPECT_EQ(wordList(kOne), R"("grey")");
}

}  // namespace
}  // namespace recolab
