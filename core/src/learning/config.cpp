// SPDX-License-Identifier: GPL-3.0-or-later
// JSON forms of the learning settings and results, with field-level validation.

#include <algorithm>
#include <cmath>
#include <limits>

#include "recolab/common/range.hpp"
#include "recolab/common/text.hpp"
#include "recolab/learning/learning.hpp"
#include "recolab/learning/reward.hpp"

namespace recolab::learning {

namespace {

Json floats(const std::vector<float>& v) {
  Json a = Json::array();
  for (float x : v) a.push_back(x);
  return a;
}

std::vector<float> floatsFrom(const JsonCursor& c, std::string_view key) {
  std::vector<float> out;
  auto f = c.optional(key);
  if (!f) return out;
  f->requireArray();
  out.reserve(f->size());
  for (std::size_t i = 0; i < f->size(); ++i) out.push_back(static_cast<float>(f->at(i).getDouble()));
  return out;
}

}  // namespace

Json toJson(const LearningConfig& c) {
  return Json{{"enabled", c.enabled},
              {"episodes", c.episodes},
              {"episodeSeconds", c.episodeSeconds},
              {"alpha", c.alpha},
              {"beta", c.beta},
              {"reward", c.reward},
              {"writeBack", c.writeBack},
              {"recordMotorSteps", c.recordMotorSteps},
              {"method", c.method},
              {"explorationSigma", c.explorationSigma},
              {"baselineSteps", c.baselineSteps}};
}

LearningConfig learningConfigFromJson(const JsonCursor& c) {
  c.requireObject();
  LearningConfig d, r;
  r.enabled = c.getBool("enabled", d.enabled);
  r.episodes = static_cast<int>(c.getIntIn("episodes", d.episodes, ranges::kEpisodes));
  r.episodeSeconds = c.getDoubleIn("episodeSeconds", d.episodeSeconds, ranges::kEpisodeSeconds, "s");
  r.alpha = c.getDoubleIn("alpha", d.alpha, ranges::kAlpha);
  r.beta = c.getDoubleIn("beta", d.beta, ranges::kBeta);
  if (auto f = c.optional("reward")) {
    r.reward = f->getString();
    if (!rewardRegistry().contains(r.reward)) f->fail(rewardRegistry().unknown(r.reward));
  }
  r.writeBack = c.getBool("writeBack", d.writeBack);
  r.recordMotorSteps =
      static_cast<int>(c.getIntIn("recordMotorSteps", d.recordMotorSteps, ranges::kRecordMotorSteps));
  if (auto f = c.optional("method")) {
    r.method = f->getString();
    if (!learningMethodFromName(r.method))
      f->fail("unknown method '" + r.method + "' (known: " + wordList(kLearningMethodWords) + ")");
  }
  r.explorationSigma = c.getDoubleIn("explorationSigma", d.explorationSigma, ranges::kExplorationSigma);
  r.baselineSteps = static_cast<int>(c.getIntIn("baselineSteps", d.baselineSteps, ranges::kBaselineSteps));
  return r;
}

Json toJson(const LearningResult& r) {
  return Json{{"skipped", r.skipped},
              {"skipReason", r.skipReason},
              {"episodeRewards", floats(r.episodeRewards)},
              {"firstEpisodeMotors", floats(r.firstEpisodeMotors)},
              {"lastEpisodeMotors", floats(r.lastEpisodeMotors)},
              {"motors", r.motors},
              {"learned", brain::toJson(r.learned)},
              {"valid", r.valid},
              {"invalidReason", r.invalidReason},
              {"rewardUsed", r.rewardUsed},
              {"rewardNote", r.rewardNote},
              {"trainedWeights", r.trainedWeights}};
}

LearningResult learningResultFromJson(const JsonCursor& c) {
  c.requireObject();
  LearningResult r;
  r.skipped = c.getBool("skipped", false);
  r.skipReason = c.getString("skipReason", "");
  r.episodeRewards = floatsFrom(c, "episodeRewards");
  r.firstEpisodeMotors = floatsFrom(c, "firstEpisodeMotors");
  r.lastEpisodeMotors = floatsFrom(c, "lastEpisodeMotors");
  r.motors = static_cast<int>(c.getIntIn("motors", 0, 0, 1'000'000));
  if (r.motors > 0) {
    const auto rows = static_cast<std::size_t>(r.motors);
    if (r.firstEpisodeMotors.size() % rows != 0)
      c["firstEpisodeMotors"].fail("length is not a multiple of motors");
    if (r.lastEpisodeMotors.size() % rows != 0)
      c["lastEpisodeMotors"].fail("length is not a multiple of motors");
  }
  if (c.has("learned")) r.learned = brain::brainFromJson(c["learned"]);
  r.valid = c.getBool("valid", true);
  r.invalidReason = c.getString("invalidReason", "");
  r.rewardUsed = c.getString("rewardUsed", "");
  r.rewardNote = c.getString("rewardNote", "");
  r.trainedWeights = static_cast<int>(c.getIntIn("trainedWeights", 0, 0, 1'000'000'000));
  return r;
}

std::optional<std::string> episodeLengthProblem(const LearningConfig& c, const sim::SimConfig& sim) {
  sim::SimConfig episode = sim;  // an episode counts its control steps as an evaluation of its length does
  episode.seconds = c.episodeSeconds;
  if (episode.controlSteps() >= 1) return std::nullopt;
  return formatNumber(c.episodeSeconds) + " s is shorter than one control period (" +
         formatNumber(sim.controlPeriod()) + " s): an episode would run no step";
}

}  // namespace recolab::learning
