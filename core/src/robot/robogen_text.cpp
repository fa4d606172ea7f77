// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's text robot format (.txt) converted to RoboGen's robot JSON message. What each line means, the
// neurons a body implies and the order of the result follow RoboGen's own reader and serialiser (its
// RobotRepresentation, PartList and NeuralNetworkRepresentation); this is an independent implementation.
//
// A file is: the body (one part per line, nested by leading tabs), a blank line, then three brain sections,
// each ended by one blank line: hidden neurons ("<part> <type>"), weights ("<src part> <src io> <dest part>
// <dest io> <weight>") and neuron parameters ("<part> <io> <bias>" or "<part> <io> <type> <params..>").

#include "recolab/robot/robogen_text.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "recolab/common/range.hpp"

namespace recolab::robot {

namespace {

// One RoboGen part type as its text reader sees it, for RoboGen's default (planar) build: rotational
// components and infrared sensors on; cardans and touch sensors off.
struct TextPartType {
  char code;         // one-letter code
  const char* name;  // RoboGen type name
  int arity;         // child slots
  int sensors;       // input neurons it implies (ioId 0..sensors-1)
  int motors;        // output neurons it implies
  bool core;         // a core's child slots are its faces 0..; other parts' child slot i is face i+1
  int paramCount;    // parameters on its line, in RoboGen units
  std::array<ValueRange, 3> ranges;  // of its parameters, in RoboGen units
};

constexpr ValueRange kWheelRadius{0.03, 0.08};  // metres
constexpr std::array<TextPartType, 12> kTypes{{
    {'I', "ActiveHinge", 1, 0, 1, false, 0, {}},
    {'J', "ActiveWheel", 0, 0, 1, false, 1, {kWheelRadius}},
    {'G', "ActiveWheg", 0, 0, 1, false, 1, {kWheelRadius}},
    {'E', "CoreComponent", 4, 6, 0, true, 0, {}},
    {'N', "CoreComponentNoIMU", 4, 0, 0, true, 0, {}},
    {'F', "FixedBrick", 3, 0, 0, false, 0, {}},
    {'L', "LightSensor", 0, 1, 0, false, 0, {}},
    // Bar length (m), tilt (degrees), rotation (degrees; a zero-width range in planar builds).
    {'B',
     "ParametricJoint",
     1,
     0,
     0,
     false,
     3,
     {ValueRange{0.02, 0.1}, ValueRange{-90.0, 90.0}, ValueRange{0.0, 0.0}}},
    {'H', "PassiveHinge", 1, 0, 0, false, 0, {}},
    {'W', "PassiveWheel", 1, 0, 0, false, 1, {kWheelRadius}},
    {'R', "Rotator", 1, 0, 1, false, 0, {}},
    {'D', "IrSensor", 0, 1, 0, false, 0, {}},
}};

constexpr int kMaxOrientation = 3;
constexpr std::size_t kMaxHidden = 20;  // RoboGen's limit on hidden neurons
constexpr double kZeroWidth = 1e-6;     // a parameter range narrower than this is fixed at its lower end

const TextPartType* findType(const std::string& s) {
  for (const auto& t : kTypes) {
    if (s.size() == 1 ? s[0] == t.code : s == t.name) return &t;
  }
  return nullptr;
}

std::string typeList() {
  std::string names, codes;
  for (const auto& t : kTypes) {
    names += std::string(names.empty() ? "" : ", ") + t.name;
    codes += std::string(codes.empty() ? "" : ", ") + t.code;
  }
  return names + " (or the codes " + codes + ")";
}

enum class Layer { Input, Output, Hidden };
enum class Kind { Simple, Sigmoid, Ctrnn, Oscillator };

std::optional<Kind> kindFromName(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (s == "simple") return Kind::Simple;
  if (s == "sigmoid" || s == "logistic") return Kind::Sigmoid;
  if (s == "ctrnn_sigmoid") return Kind::Ctrnn;
  if (s == "oscillator") return Kind::Oscillator;
  return std::nullopt;
}

const char* kindName(Kind k) {
  switch (k) {
    case Kind::Simple:
      return "simple";
    case Kind::Sigmoid:
      return "sigmoid";
    case Kind::Ctrnn:
      return "ctrnn_sigmoid";
    case Kind::Oscillator:
      return "oscillator";
  }
  return "sigmoid";
}

bool isBlank(const std::string& line) {
  for (char c : line)
    if (!std::isspace(static_cast<unsigned char>(c))) return false;
  return true;
}

std::vector<std::string> splitLines(std::string_view text) {
  std::vector<std::string> lines;
  std::string cur;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      lines.push_back(std::move(cur));
      cur.clear();
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) lines.push_back(std::move(cur));
  return lines;
}

std::vector<std::string> tokens(std::string_view s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    std::size_t j = i;
    while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
    if (j > i) out.emplace_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::optional<double> toNumber(const std::string& s) {
  double v = 0.0;
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> toIndex(const std::string& s) {
  if (s.empty() || s.size() > 6) return std::nullopt;
  int v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + (c - '0');
  }
  return v;
}

struct Part {
  std::string id;
  const TextPartType* type = nullptr;
  int orientation = 0;
  std::vector<double> raw;  // parameters as written (RoboGen units)
  int line = 0;
  std::vector<std::optional<std::size_t>> children;  // by slot
};

struct Neuron {
  std::string id, part;
  int ioId = 0;
  Layer layer = Layer::Hidden;
  Kind kind = Kind::Sigmoid;
  double bias = 0.0, tau = 0.0, phaseOffset = 0.0, period = 0.0, gain = 1.0;  // RoboGen's defaults
  int line = 0;  // the line that created or last configured it
};

class Reader {
 public:
  Reader(std::string_view text, std::string source) : lines_(splitLines(text)), source_(std::move(source)) {}

  RobogenTextRobot run() {
    readBody();
    implicitNeurons();
    skipBlank();
    section([&](int n, const std::vector<std::string>& t) { hiddenLine(n, t); });
    section([&](int n, const std::vector<std::string>& t) { weightLine(n, t); });
    section([&](int n, const std::vector<std::string>& t) { paramsLine(n, t); });
    for (; next_ < lines_.size(); ++next_) {
      if (!isBlank(lines_[next_]))
        fail(lineNo(),
             "unexpected line after the neuron parameter section (the file ends with that section; " +
                 std::string(kSectionsHint) + ")");
    }
    return emit();
  }

 private:
  static constexpr const char* kSectionsHint =
      "after the body come three sections, each ended by one blank line: hidden neurons, weights, neuron "
      "parameters; an empty section is just its blank line";

  [[noreturn]] void fail(int line, const std::string& reason) const {
    throw Error(source_ + ":" + std::to_string(line) + ": " + reason);
  }
  int lineNo() const { return static_cast<int>(next_) + 1; }

  // --- Body -------------------------------------------------------------------------------------------

  void readBody() {
    if (lines_.empty() || isBlank(lines_[0]))
      fail(1, "expected the root part on the first line, '<slot> <part type> <part id> <orientation>'");
    std::vector<std::size_t> path;  // path[d]: the latest part at depth d
    for (; next_ < lines_.size() && !isBlank(lines_[next_]); ++next_) {
      const std::string& text = lines_[next_];
      const int n = lineNo();
      std::size_t tabs = 0;
      while (tabs < text.size() && text[tabs] == '\t') ++tabs;
      if (std::isspace(static_cast<unsigned char>(text[tabs])))
        fail(n, "bad indentation: indent parts with tabs only, one per level (found a space)");
      const std::vector<std::string> t = tokens(std::string_view(text).substr(tabs));
      if (t.size() < 4)
        fail(n,
             "expected a body part line '<tabs><slot> <part type> <part id> <orientation> [parameters]', got "
             "'" +
                 text + "'");
      Part p;
      p.line = n;
      const auto slot = toIndex(t[0]);
      if (!slot) fail(n, "slot must be a non-negative integer, got '" + t[0] + "'");
      p.type = findType(t[1]);
      if (!p.type) fail(n, "unknown part type '" + t[1] + "'; known types: " + typeList());
      p.id = t[2];
      const auto orientation = toIndex(t[3]);
      if (!orientation || *orientation > kMaxOrientation)
        fail(n, "orientation must be 0-3 (quarter turns), got '" + t[3] + "'");
      p.orientation = *orientation;
      const std::size_t given = t.size() - 4;
      if (given != static_cast<std::size_t>(p.type->paramCount))
        fail(n, "wrong parameter count: " + std::string(p.type->name) + " takes " +
                    std::to_string(p.type->paramCount) + " parameter" + (p.type->paramCount == 1 ? "" : "s") +
                    ", got " + std::to_string(given));
      for (std::size_t k = 0; k < given; ++k) {
        const auto v = toNumber(t[4 + k]);
        if (!v) fail(n, "parameter " + std::to_string(k + 1) + " must be a number, got '" + t[4 + k] + "'");
        if (const std::string why = p.type->ranges[k].problem(*v); !why.empty())
          fail(n, std::string(p.type->name) + " parameter " + std::to_string(k + 1) + " " + why);
        p.raw.push_back(*v);
      }
      p.children.resize(static_cast<std::size_t>(p.type->arity));
      if (auto it = partIndex_.find(p.id); it != partIndex_.end())
        fail(n, "duplicate part id '" + p.id + "' (already used on line " +
                    std::to_string(parts_[it->second].line) + ")");

      const std::size_t self = parts_.size();
      if (parts_.empty()) {
        if (tabs != 0) fail(n, "bad indentation: the root part (first line) must not be indented");
      } else {
        if (tabs == 0)
          fail(n,
               "bad indentation: a second root part; every part after the first hangs, indented by tabs, "
               "below its parent");
        if (tabs > path.size())
          fail(n, "bad indentation: " + std::to_string(tabs) + " tabs, but the part above is at depth " +
                      std::to_string(path.size() - 1) + " (at most " + std::to_string(path.size()) +
                      " tabs)");
        Part& parent = parts_[path[tabs - 1]];
        const int arity = parent.type->arity;
        if (arity == 0)
          fail(n, "'" + parent.id + "' (" + parent.type->name + ", line " + std::to_string(parent.line) +
                      ") takes no children");
        if (*slot >= arity)
          fail(n, "slot " + std::to_string(*slot) + " out of range: " + parent.type->name + " '" + parent.id +
                      "' has slots 0-" + std::to_string(arity - 1));
        auto& taken = parent.children[static_cast<std::size_t>(*slot)];
        if (taken)
          fail(n, "slot " + std::to_string(*slot) + " of '" + parent.id + "' is already taken by '" +
                      parts_[*taken].id + "' (line " + std::to_string(parts_[*taken].line) + ")");
        taken = self;
        path.resize(tabs);
      }
      partIndex_[p.id] = self;
      parts_.push_back(std::move(p));
      path.push_back(self);
    }
  }

  // --- Brain ------------------------------------------------------------------------------------------

  void insertNeuron(const std::string& part, int ioId, Layer layer, Kind kind, int line) {
    Neuron nn;
    nn.id = part + "-" + std::to_string(ioId);
    nn.part = part;
    nn.ioId = ioId;
    nn.layer = layer;
    nn.kind = kind;
    nn.line = line;
    neurons_.push_back(std::move(nn));
    const std::size_t self = neurons_.size() - 1;
    byIo_[{part, ioId}] = self;
    // RoboGen connects every neuron to every non-input, non-oscillator neuron (itself included), weight 0.
    const Neuron& s = neurons_[self];
    for (const auto& [key, other] : byIo_) {
      const Neuron& o = neurons_[other];
      if (s.layer != Layer::Input && s.kind != Kind::Oscillator) weights_[{o.id, s.id}] = 0.0;
      if (o.layer != Layer::Input && o.kind != Kind::Oscillator) weights_[{s.id, o.id}] = 0.0;
    }
  }

  // Inputs for every sensor channel, then outputs for every motor, each by part id (RoboGen's order).
  void implicitNeurons() {
    for (const auto& [id, i] : partIndex_)
      for (int k = 0; k < parts_[i].type->sensors; ++k)
        insertNeuron(id, k, Layer::Input, Kind::Simple, parts_[i].line);
    for (const auto& [id, i] : partIndex_)
      for (int k = 0; k < parts_[i].type->motors; ++k)
        insertNeuron(id, k, Layer::Output, Kind::Sigmoid, parts_[i].line);
  }

  void skipBlank() {
    if (next_ < lines_.size()) ++next_;  // the blank line that ends the body
  }

  template <class F>
  void section(F handle) {
    for (; next_ < lines_.size() && !isBlank(lines_[next_]); ++next_) handle(lineNo(), tokens(lines_[next_]));
    if (next_ < lines_.size()) ++next_;  // its closing blank line
  }

  void hiddenLine(int n, const std::vector<std::string>& t) {
    if (t.size() != 2)
      fail(n, "expected a hidden neuron line '<part id> <neuron type>' (" + std::string(kSectionsHint) + ")");
    const auto kind = kindFromName(t[1]);
    if (!kind) fail(n, "unknown neuron type '" + t[1] + "' (simple, sigmoid, ctrnn_sigmoid or oscillator)");
    std::size_t hidden = 0;
    for (const auto& nn : neurons_) hidden += nn.layer == Layer::Hidden ? 1 : 0;
    if (hidden >= kMaxHidden) fail(n, "too many hidden neurons (at most " + std::to_string(kMaxHidden) + ")");
    int ioId = 0;  // the part's next free io id
    while (byIo_.count({t[0], ioId})) ++ioId;
    insertNeuron(t[0], ioId, Layer::Hidden, *kind, n);
  }

  Neuron& neuronAt(int n, const std::string& part, const std::string& io) {
    const auto ioId = toIndex(io);
    if (!ioId) fail(n, "io id must be a non-negative integer, got '" + io + "'");
    auto it = byIo_.find({part, *ioId});
    if (it != byIo_.end()) return neurons_[it->second];
    int count = 0;
    while (byIo_.count({part, count})) ++count;
    if (count == 0)
      fail(n, "unknown neuron reference '" + part + " " + io + "': no neuron belongs to '" + part + "'" +
                  (partIndex_.count(part) ? " (that part has no inputs or outputs)" : " (no such part)"));
    fail(n, "unknown neuron reference '" + part + " " + io + "': '" + part + "' has neuron" +
                (count == 1 ? " 0" : "s 0-" + std::to_string(count - 1)));
  }

  void weightLine(int n, const std::vector<std::string>& t) {
    if (t.size() != 5)
      fail(n,
           "expected a weight line '<source part> <source io> <destination part> <destination io> <weight>' "
           "(" +
               std::string(kSectionsHint) + ")");
    const Neuron& from = neuronAt(n, t[0], t[1]);
    const Neuron& to = neuronAt(n, t[2], t[3]);
    const auto w = toNumber(t[4]);
    if (!w) fail(n, "weight must be a number, got '" + t[4] + "'");
    if (to.layer == Layer::Input)
      fail(n, "weight into input neuron '" + to.id + "' (inputs take no connections)");
    weights_[{from.id, to.id}] = *w;
    weightLines_[{from.id, to.id}] = n;
  }

  void paramsLine(int n, const std::vector<std::string>& t) {
    if (t.size() < 3)
      fail(n,
           "expected a neuron parameter line '<part id> <io id> <bias>' or '<part id> <io id> <neuron type> "
           "<parameters>' (" +
               std::string(kSectionsHint) + ")");
    Neuron& nn = neuronAt(n, t[0], t[1]);
    Kind kind = Kind::Sigmoid;
    std::vector<double> ps;
    if (t.size() == 3) {
      const auto bias = toNumber(t[2]);
      if (!bias)
        fail(n, "expected a bias (a number) or a neuron type and its parameters, got '" + t[2] + "'");
      ps.push_back(*bias);
    } else {
      const auto k = kindFromName(t[2]);
      if (!k) fail(n, "unknown neuron type '" + t[2] + "' (simple, sigmoid, ctrnn_sigmoid or oscillator)");
      kind = *k;
      for (std::size_t i = 3; i < t.size(); ++i) {
        const auto v = toNumber(t[i]);
        if (!v)
          fail(n, "neuron parameter " + std::to_string(i - 2) + " must be a number, got '" + t[i] + "'");
        ps.push_back(*v);
      }
    }
    if (nn.layer == Layer::Input) fail(n, "cannot set parameters of input neuron '" + nn.id + "'");
    const std::size_t want = kind == Kind::Oscillator ? 3 : kind == Kind::Ctrnn ? 2 : 1;
    const char* what = kind == Kind::Oscillator ? " (period, phase offset, gain)"
                       : kind == Kind::Ctrnn    ? " (bias, tau)"
                                                : " (bias)";
    if (ps.size() != want)
      fail(n, "wrong parameter count: " + std::string(kind == Kind::Oscillator ? "an " : "a ") +
                  kindName(kind) + " neuron takes " + std::to_string(want) + " parameter" +
                  (want == 1 ? "" : "s") + what + ", got " + std::to_string(ps.size()));
    switch (kind) {
      case Kind::Simple:
      case Kind::Sigmoid:
        nn.bias = ps[0];
        break;
      case Kind::Ctrnn:
        nn.bias = ps[0];
        nn.tau = ps[1];
        break;
      case Kind::Oscillator:
        nn.period = ps[0];
        nn.phaseOffset = ps[1];
        nn.gain = ps[2];
        // An oscillator ignores its inputs: RoboGen drops every connection into it.
        for (auto it = weights_.begin(); it != weights_.end();)
          it = it->first.second == nn.id ? weights_.erase(it) : std::next(it);
        break;
    }
    nn.kind = kind;
    nn.line = n;
  }

  // --- Output -----------------------------------------------------------------------------------------

  // RoboGen stores a parameter normalised to [0, 1] and writes it back in its units; a zero-width range
  // (the planar joint's rotation) always comes back as its lower end.
  double paramValue(const Part& p, std::size_t k) const {
    const ValueRange& r = p.type->ranges[k];
    if (std::fabs(r.max - r.min) < kZeroWidth) return r.min;
    const double normalised = (p.raw[k] - r.min) / (r.max - r.min);
    return normalised * (r.max - r.min) + r.min;
  }

  void emitPart(std::size_t i, bool root, Json& parts, Json& connections, RobogenTextRobot& out) const {
    const Part& p = parts_[i];
    Json j = {{"id", p.id}, {"type", p.type->name}, {"root", root}};
    if (!p.raw.empty()) {
      Json ev = Json::array();
      for (std::size_t k = 0; k < p.raw.size(); ++k) ev.push_back({{"paramValue", paramValue(p, k)}});
      j["evolvableParam"] = std::move(ev);
    }
    j["orientation"] = p.orientation;
    out.lineOf["/body/part/" + std::to_string(parts.size())] = p.line;
    parts.push_back(std::move(j));
    for (std::size_t s = 0; s < p.children.size(); ++s) {
      if (!p.children[s]) continue;
      const Part& c = parts_[*p.children[s]];
      out.lineOf["/body/connection/" + std::to_string(connections.size())] = c.line;
      connections.push_back({{"src", p.id},
                             {"srcSlot", static_cast<int>(p.type->core ? s : s + 1)},
                             {"dest", c.id},
                             {"destSlot", 0}});
      emitPart(*p.children[s], false, parts, connections, out);
    }
  }

  RobogenTextRobot emit() const {
    RobogenTextRobot out;
    Json parts = Json::array(), bodyConnections = Json::array();
    emitPart(0, true, parts, bodyConnections, out);
    Json neurons = Json::array();
    std::map<std::string, int> lineOfNeuron;
    for (const auto& [key, i] : byIo_) {
      const Neuron& nn = neurons_[i];
      Json j = {{"id", nn.id},
                {"layer", nn.layer == Layer::Input    ? "input"
                          : nn.layer == Layer::Output ? "output"
                                                      : "hidden"},
                {"type", kindName(nn.kind)},
                {"bodyPartId", nn.part},
                {"ioId", nn.ioId}};
      if (nn.kind == Kind::Sigmoid || nn.kind == Kind::Ctrnn) j["bias"] = nn.bias;
      if (nn.kind == Kind::Ctrnn) j["tau"] = nn.tau;
      if (nn.kind == Kind::Oscillator) {
        j["period"] = nn.period;
        j["phaseOffset"] = nn.phaseOffset;
      }
      j["gain"] = nn.gain;
      out.lineOf["/brain/neuron/" + std::to_string(neurons.size())] = nn.line;
      lineOfNeuron[nn.id] = nn.line;
      neurons.push_back(std::move(j));
    }
    Json brainConnections = Json::array();
    for (const auto& [key, w] : weights_) {
      auto wl = weightLines_.find(key);
      out.lineOf["/brain/connection/" + std::to_string(brainConnections.size())] =
          wl != weightLines_.end() ? wl->second : lineOfNeuron[key.second];
      brainConnections.push_back({{"src", key.first}, {"dest", key.second}, {"weight", w}});
    }
    // Like RoboGen's protobuf-to-JSON writer, an empty repeated field is left out.
    Json body = {{"part", std::move(parts)}};
    if (!bodyConnections.empty()) body["connection"] = std::move(bodyConnections);
    Json brain = {{"neuron", std::move(neurons)}};
    if (!brainConnections.empty()) brain["connection"] = std::move(brainConnections);
    out.message = {{"id", 1}, {"body", std::move(body)}, {"brain", std::move(brain)}};
    return out;
  }

  std::vector<std::string> lines_;
  std::string source_;
  std::size_t next_ = 0;  // index of the next line to read

  std::vector<Part> parts_;  // in file order; parts_[0] is the root
  std::map<std::string, std::size_t> partIndex_;
  std::vector<Neuron> neurons_;
  std::map<std::pair<std::string, int>, std::size_t> byIo_;        // (part id, io id) -> neuron
  std::map<std::pair<std::string, std::string>, double> weights_;  // (src id, dest id) -> weight
  std::map<std::pair<std::string, std::string>, int> weightLines_;
};

}  // namespace

RobogenTextRobot robogenTextToJson(std::string_view text, const std::string& source) {
  return Reader(text, source).run();
}

Robot robotFromRobogenText(std::string_view text, const std::string& source, const std::string& name) {
  const RobogenTextRobot t = robogenTextToJson(text, source);
  try {
    Robot r = robotFromRobogenJson(JsonCursor(t.message, source));
    r.name = name;
    return r;
  } catch (const FieldError& e) {
    // Re-issue the importer's complaint at the text line that produced the element it names.
    for (std::string p = e.path(); !p.empty(); p.resize(p.rfind('/'))) {
      if (auto it = t.lineOf.find(p); it != t.lineOf.end())
        throw Error(source + ":" + std::to_string(it->second) + ": " + e.reason());
    }
    // A brain-wide complaint usually quotes a neuron id: point at the line that configured it.
    const Json& ns = t.message["brain"]["neuron"];
    for (std::size_t i = 0; i < ns.size(); ++i) {
      if (e.reason().find("'" + ns[i]["id"].get<std::string>() + "'") != std::string::npos)
        throw Error(source + ":" + std::to_string(t.lineOf.at("/brain/neuron/" + std::to_string(i))) + ": " +
                    e.reason());
    }
    throw Error(source + ": " + e.reason());
  }
}

bool isRobogenTextFile(const std::filesystem::path& file) {
  return file.extension() == ".txt";
}

Robot loadRobogenTextRobot(const std::filesystem::path& file) {
  return robotFromRobogenText(readTextFile(file), file.string(), file.stem().string());
}

}  // namespace recolab::robot
