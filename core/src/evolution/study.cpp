// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/evolution/study.hpp"

#include <algorithm>
#include <set>
#include <sstream>
#include <stdexcept>

#include "recolab/common/paths.hpp"
#include "recolab/evolution/parameters.hpp"
#include "recolab/sim/config.hpp"

namespace recolab::evolution {

namespace {

namespace fs = std::filesystem;

constexpr const char* kStudyFormat = "recolab-study";
constexpr int kStudyVersion = 1;

bool validLabel(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '.' ||
           ch == '+' || ch == '_';
  });
}

// Study names may also hold '-' (cell names use it to join labels, study names are never split).
bool validName(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](char ch) { return ch == '-' || validLabel(std::string(1, ch)); });
}

// A JSON pointer as RFC 6901 writes it: "" or "/a/b"; nlohmann checks the escapes.
void requirePointer(const JsonCursor& at, const std::string& pointer) {
  try {
    (void)Json::json_pointer(pointer);
  } catch (const Json::exception&) {
    at.fail("'" + pointer + "' is not a JSON pointer (RFC 6901: \"/ea/mu\")");
  }
  if (pointer.empty()) at.fail("the pointer must name a field, not the whole experiment");
}

StudyLevel levelFromJson(const JsonCursor& c, const std::string& factorPointer) {
  c.requireObject();
  StudyLevel level;
  level.label = c["label"].getString();
  if (!validLabel(level.label))
    c["label"].fail("a label is letters, digits, '.', '+' and '_' (it names files), got '" + level.label +
                    "'");
  const auto value = c.optional("value");
  const auto set = c.optional("set");
  if (value && set) c.fail("give \"value\" or \"set\", not both");
  if (!value && !set) c.fail("a level needs \"value\" (for the factor's pointer) or \"set\"");
  if (value) {
    if (factorPointer.empty()) value->fail("\"value\" needs the factor's \"pointer\"; or use \"set\"");
    level.set.emplace_back(factorPointer, value->value());
  } else {
    set->requireObject();
    set->acceptAllKeys();
    if (set->value().empty()) set->fail("sets no field");
    for (const auto& [pointer, v] : set->value().items()) {
      requirePointer((*set)[pointer], pointer);
      level.set.emplace_back(pointer, v);
    }
  }
  return level;
}

StudyFactor factorFromJson(const JsonCursor& c) {
  c.requireObject();
  StudyFactor f;
  f.name = c["name"].getString();
  if (f.name.empty()) c["name"].fail("must not be empty");
  if (auto p = c.optional("pointer")) {
    f.pointer = p->getString();
    requirePointer(*p, f.pointer);
  }
  const JsonCursor levels = c["levels"];
  levels.requireArray();
  if (levels.size() == 0) levels.fail("a factor needs at least one level");
  std::set<std::string> labels;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    f.levels.push_back(levelFromJson(levels.at(i), f.pointer));
    if (!labels.insert(f.levels.back().label).second)
      levels.at(i)["label"].fail("label '" + f.levels.back().label + "' is used twice in factor '" + f.name +
                                 "'");
  }
  return f;
}

void checkPublished(const JsonCursor& c, const std::vector<std::string>& cells) {
  c.requireObject();
  (void)c.getString("source", "");
  (void)c.getString("note", "");
  const auto cellsCursor = c.optional("cells");
  if (!cellsCursor) return;
  cellsCursor->requireObject();
  cellsCursor->acceptAllKeys();
  const auto& metrics = publishedMetricNames();
  for (const auto& [cell, values] : cellsCursor->value().items()) {
    const JsonCursor cc = (*cellsCursor)[cell];
    if (std::find(cells.begin(), cells.end(), cell) == cells.end())
      cc.fail("no cell is named '" + cell + "' (the cells are the levels' labels joined by '-')");
    cc.requireObject();
    cc.acceptAllKeys();
    for (const auto& [metric, v] : values.items()) {
      const JsonCursor mc = cc[metric];
      if (std::find(metrics.begin(), metrics.end(), metric) == metrics.end()) {
        std::string known;
        for (const auto& m : metrics) known += (known.empty() ? "" : ", ") + m;
        mc.fail("unknown metric '" + metric + "' (known: " + known + ")");
      }
      const double x = mc.getDouble();
      if (metric == "success" && !(x >= 0.0 && x <= 1.0)) mc.fail("a success rate is a fraction in [0, 1]");
    }
  }
}

// Sets `pointer` in `j`, naming the study field on failure (a pointer through a number, say).
void setField(Json& j, const std::string& pointer, const Json& value, const std::string& source,
              const std::string& where) {
  try {
    j[Json::json_pointer(pointer)] = value;
  } catch (const Json::exception& e) {
    throw FieldError(source, where, "cannot set " + pointer + " in the experiment: " + e.what());
  }
}

}  // namespace

const Parameter& StudyBudgetField::parameter() const {
  const Parameter* p = findParameter(pointer);
  if (!p || !p->range)
    throw std::logic_error("study budget field '" + std::string(key) + "': no number " +
                           std::string(pointer) + " in the parameter table");
  return *p;
}

const std::vector<StudyBudgetField>& studyBudgetFields() {
  static const std::vector<StudyBudgetField> fields{
      {"generations", "/ea/generations"},
      {"evaluationSeconds", "/sim/seconds"},
      {"episodes", "/learning/episodes"},
      {"episodeSeconds", "/learning/episodeSeconds"},
  };
  return fields;
}

const Json* StudyBudget::find(std::string_view key) const {
  for (const auto& [k, v] : values)
    if (k == key) return &v;
  return nullptr;
}

std::string studyBudgetReference() {
  std::ostringstream md;
  md << "| budget key | sets | unit | range | meaning |\n|---|---|---|---|---|\n";
  for (const StudyBudgetField& f : studyBudgetFields()) {
    const Parameter& p = f.parameter();
    md << "| `" << f.key << "` | `" << f.pointer << "` | " << p.unit << " | " << p.rangeText() << " | "
       << p.meaning << " |\n";
  }
  return md.str();
}

bool Study::operator==(const Study& o) const {
  return name == o.name && description == o.description && basePreset == o.basePreset &&
         baseExperiment == o.baseExperiment && budget == o.budget && seeds == o.seeds &&
         factors == o.factors && published == o.published;
}

const std::vector<std::string>& publishedMetricNames() {
  static const std::vector<std::string> names{"success",     "firstGeneration", "lastGeneration",
                                              "bestFitness", "worstSd",         "finalBestMean"};
  return names;
}

Json toJson(const Study& s) {
  Json j{{"format", kStudyFormat}, {"version", kStudyVersion}, {"name", s.name}};
  if (!s.description.empty()) j["description"] = s.description;
  j["base"] = s.basePreset.empty() ? Json{{"experiment", s.baseExperiment.generic_string()}}
                                   : Json{{"preset", s.basePreset}};
  if (!s.budget.values.empty()) {
    Json budget = Json::object();
    for (const auto& [key, value] : s.budget.values) budget[key] = value;
    j["budget"] = budget;
  }
  j["seeds"] = s.seeds;
  Json factors = Json::array();
  for (const auto& f : s.factors) {
    Json jf{{"name", f.name}};
    if (!f.pointer.empty()) jf["pointer"] = f.pointer;
    Json levels = Json::array();
    for (const auto& l : f.levels) {
      Json jl{{"label", l.label}};
      if (!f.pointer.empty() && l.set.size() == 1 && l.set.front().first == f.pointer) {
        jl["value"] = l.set.front().second;
      } else {
        Json set = Json::object();
        for (const auto& [p, v] : l.set) set[p] = v;
        jl["set"] = set;
      }
      levels.push_back(jl);
    }
    jf["levels"] = levels;
    factors.push_back(jf);
  }
  j["factors"] = factors;
  if (!s.published.is_null()) j["published"] = s.published;
  return j;
}

Study studyFromJson(const JsonCursor& c, const fs::path& baseDir) {
  c.requireObject();
  if (c["format"].getString() != kStudyFormat)
    c["format"].fail("expected \"" + std::string(kStudyFormat) + "\", got \"" + c["format"].getString() +
                     "\"");
  if (c.has("version") && c["version"].getInt() != kStudyVersion)
    c["version"].fail("unsupported version " + std::to_string(c["version"].getInt()) + " (this build reads " +
                      std::to_string(kStudyVersion) + ")");
  Study s;
  s.baseDir = baseDir;
  s.name = c.getString("name", s.name);
  if (!validName(s.name))
    c["name"].fail("a study name is letters, digits, '.', '+', '_' and '-', got '" + s.name + "'");
  s.description = c.getString("description", "");

  const JsonCursor base = c["base"];
  base.requireObject();
  const auto preset = base.optional("preset");
  const auto experiment = base.optional("experiment");
  if (preset.has_value() == experiment.has_value())
    base.fail("give {\"preset\": NAME} or {\"experiment\": FILE}");
  if (preset) s.basePreset = preset->getString();
  if (experiment) s.baseExperiment = experiment->getString();

  if (auto b = c.optional("budget")) {
    b->requireObject();
    // Each checked against the range of the experiment field it sets, and reported where it was written.
    for (const StudyBudgetField& f : studyBudgetFields()) {
      if (!b->has(f.key)) continue;
      const Parameter& p = f.parameter();
      s.budget.values.emplace_back(std::string(f.key),
                                   p.kind == ParameterKind::Integer
                                       ? Json(b->getIntIn(f.key, 0, *p.range))
                                       : Json(b->getDoubleIn(f.key, 0, *p.range, p.unit)));
    }
  }

  const JsonCursor seeds = c["seeds"];
  seeds.requireArray();
  if (seeds.size() == 0) seeds.fail("a study needs at least one seed");
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const JsonCursor sc = seeds.at(i);
    if (!sc.value().is_number_integer() || (!sc.value().is_number_unsigned() && sc.getInt() < 0))
      sc.fail("a seed is a non-negative integer");
    const auto seed = sc.value().get<std::uint64_t>();
    if (std::find(s.seeds.begin(), s.seeds.end(), seed) != s.seeds.end())
      sc.fail("seed " + std::to_string(seed) + " is listed twice");
    s.seeds.push_back(seed);
  }

  if (auto factors = c.optional("factors")) {
    factors->requireArray();
    std::set<std::string> names;
    for (std::size_t i = 0; i < factors->size(); ++i) {
      s.factors.push_back(factorFromJson(factors->at(i)));
      if (!names.insert(s.factors.back().name).second)
        factors->at(i)["name"].fail("factor '" + s.factors.back().name + "' is named twice");
    }
  }
  if (auto p = c.optional("published")) {
    checkPublished(*p, studyCells(s));
    s.published = p->value();
  }
  return s;
}

Study loadStudy(const fs::path& file) {
  const Json j = readJsonFile(file);
  return decodeDocument(j, file.string(),
                        [&](const JsonCursor& c) { return studyFromJson(c, file.parent_path()); });
}

std::vector<std::string> studyCells(const Study& s) {
  std::vector<std::string> cells{""};
  for (const auto& f : s.factors) {
    std::vector<std::string> next;
    for (const auto& prefix : cells)
      for (const auto& l : f.levels) next.push_back(prefix.empty() ? l.label : prefix + "-" + l.label);
    cells = std::move(next);
  }
  if (s.factors.empty()) cells = {"base"};
  return cells;
}

std::vector<StudyRun> expandStudy(const Study& s, const std::string& source) {
  fs::path baseFile;
  if (!s.basePreset.empty()) {
    baseFile = dataFile("presets/" + s.basePreset + ".json");
  } else {
    baseFile = s.baseExperiment.is_absolute() ? s.baseExperiment : s.baseDir / s.baseExperiment;
  }
  Json base = readJsonFile(baseFile);
  requireFileKind(base, baseFile.string(), "experiment");
  if (!base.is_object()) throw Error(baseFile.string() + " is not an experiment file");
  for (const StudyBudgetField& f : studyBudgetFields())
    if (const Json* v = s.budget.find(f.key))
      setField(base, std::string(f.pointer), *v, source, "/budget/" + std::string(f.key));

  // The cells: one level index per factor, the first factor varying slowest.
  std::vector<std::vector<std::size_t>> combos{{}};
  for (const auto& f : s.factors) {
    std::vector<std::vector<std::size_t>> next;
    for (const auto& prefix : combos)
      for (std::size_t l = 0; l < f.levels.size(); ++l) {
        next.push_back(prefix);
        next.back().push_back(l);
      }
    combos = std::move(next);
  }
  const auto cells = studyCells(s);
  std::vector<StudyRun> runs;
  for (std::size_t c = 0; c < combos.size(); ++c) {
    Json cellJson = base;
    std::vector<std::pair<std::string, std::string>> levels;
    for (std::size_t f = 0; f < s.factors.size(); ++f) {
      const StudyLevel& level = s.factors[f].levels[combos[c][f]];
      levels.emplace_back(s.factors[f].name, level.label);
      for (const auto& [pointer, value] : level.set)
        setField(cellJson, pointer, value, source,
                 "/factors/" + std::to_string(f) + "/levels/" + std::to_string(combos[c][f]));
    }
    const std::string cellSource = source + ", cell " + cells[c];
    // Decoded once per cell (the seed changes nothing else), then validated once.
    Experiment e = decodeDocument(cellJson, cellSource, [&](const JsonCursor& cur) {
      return experimentFromJson(cur, baseFile.parent_path());
    });
    try {
      validateExperiment(e);
    } catch (const Error& err) {
      throw Error(cellSource + ": " + err.what());
    }
    for (const auto seed : s.seeds) {
      StudyRun run;
      run.cell = cells[c];
      run.levels = levels;
      run.seed = seed;
      run.id = cells[c] + "-s" + std::to_string(seed);
      run.experiment = e;
      run.experiment.seed = seed;
      run.experiment.name = s.name + " " + run.id;
      if (cellJson.contains("sim") && cellJson["sim"].is_object()) run.sim = cellJson["sim"];
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

long long plannedEvaluations(const Experiment& e) {
  return static_cast<long long>(e.ea.mu) + static_cast<long long>(e.ea.lambda) * e.ea.generations;
}

std::string firstExperimentDifference(const Experiment& a, const Experiment& b) {
  Json ja = toJson(a), jb = toJson(b);
  for (Json* j : {&ja, &jb}) {
    (*j)["ea"].erase("generations");
    // The arena's description is its documentation: mending its words changes no run.
    if (j->contains("arena") && (*j)["arena"].is_object()) (*j)["arena"].erase("description");
  }
  const Json patch = Json::diff(ja, jb);
  if (patch.empty()) return "";
  return patch.front().value("path", std::string("/"));
}

}  // namespace recolab::evolution
