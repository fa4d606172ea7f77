// SPDX-License-Identifier: GPL-3.0-or-later
// The robots and generations of a run database (run_store_impl.hpp): a generation committed in one
// transaction (its new robots with their genomes, parents and results, the population, the statistics, the
// evolver's state), robots read back from their rows, and the queries over them: populations, the best of
// each generation, statistics, lineage and children.
#include <deque>
#include <set>

#include "run_store_impl.hpp"

namespace recolab::evolution {

using namespace detail;

namespace {

// Whether a stored robot's JSON names its body model (robots stored from revision 4 on may).
bool namesBodyModel(const Json& robotJson) {
  return robotJson.contains("body") && robotJson.at("body").is_object() &&
         robotJson.at("body").contains("model");
}

Json idsToJson(const std::vector<std::uint64_t>& ids) {
  Json a = Json::array();
  for (auto id : ids) a.push_back(id);
  return a;
}

}  // namespace

bool GenerationStats::operator==(const GenerationStats& o) const {
  return generation == o.generation && best == o.best && mean == o.mean && stddev == o.stddev &&
         worst == o.worst && diversity == o.diversity && inbreeding == o.inbreeding &&
         evaluations == o.evaluations && invalid == o.invalid;
}

StoredRobot RunStore::Impl::readRobot(const Statement& s, int c0, int baseColumn) const {
  StoredRobot r;
  const std::string genome = genomeText(storedGenome(s, c0, baseColumn));
  const std::string name = file.string() + ": robot " + std::to_string(s.integer(c0));
  Json j;
  try {
    j = parseJson(genome, "genome");
    r.robot = robot::robotFromJson(JsonCursor(j, "genome"));
  } catch (const std::exception& e) {
    throw Error(name + ": its stored genome is damaged (" + printable(e.what()) + ")");
  }
  if (recolab3Bodies && !namesBodyModel(j)) r.robot.body.model = body::BodyModel::Recolab3;
  auto& e = r.result;
  e.robotId = static_cast<std::uint64_t>(s.integer(c0));
  e.score.fitness = s.real(c0 + 2);
  const Json terms = parseJson(s.text(c0 + 3), file.string() + ": terms");
  e.score.terms = termsFromJson(JsonCursor(terms, file.string() + ": terms"));
  e.score.reachedGoal = s.integer(c0 + 4) != 0;
  e.score.reachTime = s.real(c0 + 5);
  e.valid = s.integer(c0 + 6) != 0;
  e.invalidReason = s.text(c0 + 7);
  if (!s.isNull(c0 + 8)) e.fitnessBeforeLearning = s.real(c0 + 8);
  if (s.integer(c0 + 9) != 0) {
    learning::LearningResult l;
    l.skipped = s.integer(c0 + 10) != 0;
    l.skipReason = s.text(c0 + 11);
    l.valid = s.integer(c0 + 12) != 0;
    l.invalidReason = s.text(c0 + 13);
    l.episodeRewards = s.floats(c0 + 14);
    l.motors = static_cast<int>(s.integer(c0 + 15));
    l.firstEpisodeMotors = s.floats(c0 + 16);
    l.lastEpisodeMotors = s.floats(c0 + 17);
    const Json b = parseJson(s.text(c0 + 18), file.string() + ": learned brain");
    l.learned = brain::brainFromJson(JsonCursor(b, file.string() + ": learned brain"));
    e.learning = std::move(l);
  }
  e.seconds = s.real(c0 + 19);
  return r;
}

/// Calls `visit` with each robot `clause` selects, one at a time.
void RunStore::Impl::visitRobots(const std::string& clause, std::int64_t arg, bool bindArg,
                                 const std::function<void(StoredRobot&&)>& visit) const {
  Statement s(db, std::string("SELECT ") + kRobotColumns + genomeColumns() + " FROM " + clause, file);
  if (bindArg) s.bind(1, arg);
  while (s.step()) visit(readRobot(s, 0, 20));
}

std::vector<StoredRobot> RunStore::Impl::robotsWhere(const std::string& clause, std::int64_t arg,
                                                     bool bindArg) const {
  std::vector<StoredRobot> out;
  visitRobots(clause, arg, bindArg, [&](StoredRobot&& r) { out.push_back(std::move(r)); });
  return out;
}

RunState RunStore::state() const {
  RunState st;
  {
    Statement s(impl_->db, "SELECT generation, rng, next_robot_id FROM run_state WHERE id = 1", impl_->file);
    if (!s.step()) impl_->fail("run state missing");
    st.generation = static_cast<int>(s.integer(0));
    st.rngState = s.text(1);
    st.nextRobotId = static_cast<std::uint64_t>(s.integer(2));
  }
  if (st.generation >= 0) {
    Statement s(impl_->db, "SELECT robot_id FROM populations WHERE generation = ? ORDER BY rank",
                impl_->file);
    s.bind(1, st.generation);
    while (s.step()) st.population.push_back(static_cast<std::uint64_t>(s.integer(0)));
  }
  return st;
}

void RunStore::commitGeneration(const std::vector<StoredRobot>& newRobots, const GenerationStats& stats,
                                const RunState& state) {
  if (impl_->readOnly) throw Error(impl_->file.string() + ": opened read-only");
  const RunState previous = this->state();
  if (state.generation != previous.generation + 1 || stats.generation != state.generation)
    throw Error(impl_->file.string() + ": generation " + std::to_string(state.generation) +
                " does not follow the last committed generation " + std::to_string(previous.generation));
  sqlite3* db = impl_->db;
  const auto& file = impl_->file;
  impl_->exec("BEGIN IMMEDIATE");
  try {
    const bool compress = impl_->compressesGenomes();
    Statement ins(
        db,
        std::string("INSERT INTO robots(id, generation, parents, operators, origin, genome, fitness, "
                    "terms, reached_goal, reach_time, valid, reason, fitness_before, fitness_after, "
                    "learning, learning_skipped, learning_skip_reason, learning_valid, "
                    "learning_reason, episode_rewards, motors, first_motors, last_motors, "
                    "learned_brain, seconds") +
            (compress ? ", genome_base, genome_depth" : "") +
            ") VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?" + (compress ? ",?,?" : "") + ")",
        file);
    Statement par(db, "INSERT INTO robot_parents(child, position, parent) VALUES (?,?,?)", file);
    std::map<std::uint64_t, GenomeCache::Entry> batch;  // genome texts of this commit (cached once committed)
    for (const auto& sr : newRobots) {
      const auto& p = sr.robot.provenance;
      const auto& r = sr.result;
      Json ops = Json::array();
      for (const auto& o : p.operators) ops.push_back(o);
      ins.bind(1, p.id).bind(2, p.generation).bind(3, idsToJson(p.parents).dump()).bind(4, ops.dump());
      Json genome = robot::toJson(sr.robot);
      // A revision-3 run's genomes stay as that revision wrote them: the run implies their body model.
      if (impl_->recolab3Bodies && genome["body"].is_object()) genome["body"].erase("model");
      std::string text = genome.dump();
      ins.bind(5, p.origin).bind(7, r.score.fitness);
      if (compress) {
        // Against the first parent's stored genome while its chain is short enough, else alone (a
        // keyframe); checked to read back before it is stored.
        std::optional<GenomeCache::Entry> parent;
        if (!p.parents.empty()) parent = impl_->genomeEntry(p.parents.front(), batch);
        const bool delta = parent && parent->depth + 1 < kKeyframeInterval;
        const std::string* dictionary = delta ? &parent->text : nullptr;
        const std::string blob = deflateGenome(text, dictionary);
        if (inflateGenome(blob, dictionary) != text)
          throw Error(file.string() + ": robot " + std::to_string(p.id) +
                      ": its compressed genome does not read back as written (zlib fault); not stored");
        const int depth = delta ? parent->depth + 1 : 0;
        ins.bindBlob(6, blob).bind(27, depth);
        if (delta)
          ins.bind(26, p.parents.front());
        else
          ins.bindNull(26);
        batch[p.id] = GenomeCache::Entry{std::move(text), depth};
      } else {
        ins.bind(6, text);
      }
      ins.bind(8, termsToJson(r.score.terms).dump()).bind(9, r.score.reachedGoal).bind(10, r.score.reachTime);
      ins.bind(11, r.valid).bind(12, r.invalidReason);
      if (r.fitnessBeforeLearning) {
        ins.bind(13, *r.fitnessBeforeLearning).bind(14, r.score.fitness);
      } else {
        ins.bindNull(13).bindNull(14);
      }
      if (r.learning) {
        const auto& l = *r.learning;
        ins.bind(15, 1)
            .bind(16, l.skipped)
            .bind(17, l.skipReason)
            .bind(18, l.valid)
            .bind(19, l.invalidReason);
        ins.bindFloats(20, l.episodeRewards).bind(21, l.motors).bindFloats(22, l.firstEpisodeMotors);
        ins.bindFloats(23, l.lastEpisodeMotors).bind(24, brain::toJson(l.learned).dump());
      } else {
        ins.bind(15, 0);
        for (int c = 16; c <= 24; ++c) ins.bindNull(c);
      }
      ins.bind(25, r.seconds);
      ins.run();
      for (std::size_t k = 0; k < p.parents.size(); ++k) {
        par.bind(1, p.id).bind(2, static_cast<int>(k)).bind(3, p.parents[k]);
        par.run();
      }
    }
    Statement pop(db, "INSERT INTO populations(generation, rank, robot_id) VALUES (?,?,?)", file);
    for (std::size_t k = 0; k < state.population.size(); ++k) {
      pop.bind(1, state.generation).bind(2, static_cast<int>(k)).bind(3, state.population[k]);
      pop.run();
    }
    Statement gen(
        db,
        "INSERT INTO generations(generation, best, mean, stddev, worst, diversity, inbreeding, evaluations, "
        "invalid, seconds) VALUES (?,?,?,?,?,?,?,?,?,?)",
        file);
    gen.bind(1, stats.generation)
        .bind(2, stats.best)
        .bind(3, stats.mean)
        .bind(4, stats.stddev)
        .bind(5, stats.worst);
    gen.bind(6, stats.diversity).bind(7, stats.inbreeding).bind(8, stats.evaluations).bind(9, stats.invalid);
    gen.bind(10, stats.seconds);
    gen.run();
    Statement st(db, "UPDATE run_state SET generation = ?, rng = ?, next_robot_id = ? WHERE id = 1", file);
    st.bind(1, state.generation).bind(2, state.rngState).bind(3, state.nextRobotId);
    st.run();
    impl_->exec("COMMIT");
    // The next generation's parents are among these (and the population read before): no re-decoding.
    const std::lock_guard<std::mutex> lock(impl_->genomeMutex);
    for (auto& [id, entry] : batch) impl_->genomeCache.put(id, std::move(entry.text), entry.depth);
  } catch (...) {
    if (!sqlite3_get_autocommit(db)) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  impl_->checkpoint();
}

std::optional<StoredRobot> RunStore::robot(std::uint64_t id) const {
  auto v = impl_->robotsWhere("robots r WHERE r.id = ?", static_cast<std::int64_t>(id), true);
  if (v.empty()) return std::nullopt;
  return std::move(v.front());
}

std::vector<StoredRobot> RunStore::population(int generation) const {
  return impl_->robotsWhere(
      "populations p JOIN robots r ON r.id = p.robot_id WHERE p.generation = ? ORDER BY p.rank", generation,
      true);
}

std::map<int, std::uint64_t> RunStore::bestIds() const {
  Statement s(impl_->db, "SELECT generation, robot_id FROM populations WHERE rank = 0", impl_->file);
  std::map<int, std::uint64_t> out;
  while (s.step()) out[static_cast<int>(s.integer(0))] = static_cast<std::uint64_t>(s.integer(1));
  return out;
}

std::optional<int> RunStore::firstGoalGeneration() const {
  Statement s(impl_->db, "SELECT COUNT(*), MIN(generation) FROM robots WHERE reached_goal = 1", impl_->file);
  if (!s.step() || s.integer(0) == 0) return std::nullopt;
  return static_cast<int>(s.integer(1));
}

std::vector<GenerationStats> RunStore::stats() const {
  Statement s(
      impl_->db,
      "SELECT generation, best, mean, stddev, worst, diversity, inbreeding, evaluations, invalid, seconds "
      "FROM generations ORDER BY generation",
      impl_->file);
  std::vector<GenerationStats> out;
  while (s.step()) {
    GenerationStats g;
    g.generation = static_cast<int>(s.integer(0));
    g.best = s.real(1);
    g.mean = s.real(2);
    g.stddev = s.real(3);
    g.worst = s.real(4);
    g.diversity = s.real(5);
    g.inbreeding = s.real(6);
    g.evaluations = static_cast<int>(s.integer(7));
    g.invalid = static_cast<int>(s.integer(8));
    g.seconds = s.real(9);
    out.push_back(g);
  }
  return out;
}

std::vector<StoredRobot> RunStore::lineage(std::uint64_t id) const {
  std::vector<StoredRobot> out;
  std::set<std::uint64_t> seen{id};
  std::deque<std::uint64_t> queue{id};
  while (!queue.empty()) {
    const std::uint64_t next = queue.front();
    queue.pop_front();
    auto r = robot(next);
    if (!r) {
      if (out.empty()) throw Error(impl_->file.string() + ": no robot with id " + std::to_string(id));
      continue;
    }
    for (auto p : r->robot.provenance.parents)
      if (seen.insert(p).second) queue.push_back(p);
    out.push_back(std::move(*r));
  }
  return out;
}

std::vector<std::uint64_t> RunStore::children(std::uint64_t id) const {
  Statement s(impl_->db, "SELECT DISTINCT child FROM robot_parents WHERE parent = ? ORDER BY child",
              impl_->file);
  s.bind(1, id);
  std::vector<std::uint64_t> out;
  while (s.step()) out.push_back(static_cast<std::uint64_t>(s.integer(0)));
  return out;
}

std::vector<StoredRobot> RunStore::allRobots() const {
  return impl_->robotsWhere("robots r ORDER BY r.id", 0, false);
}

void RunStore::forEachRobot(const std::function<void(const StoredRobot&)>& visit) const {
  impl_->visitRobots("robots r ORDER BY r.id", 0, false, [&](StoredRobot&& r) { visit(r); });
}

std::map<int, std::vector<std::uint64_t>> RunStore::populationIds() const {
  Statement s(impl_->db, "SELECT generation, robot_id FROM populations ORDER BY generation, rank",
              impl_->file);
  std::map<int, std::vector<std::uint64_t>> out;
  while (s.step()) out[static_cast<int>(s.integer(0))].push_back(static_cast<std::uint64_t>(s.integer(1)));
  return out;
}

}  // namespace recolab::evolution
