// SPDX-License-Identifier: GPL-3.0-or-later
#include "field_options.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "recolab/evolution/parameters.hpp"

namespace recolab::cli {

namespace {

constexpr std::size_t kHelpWidth = 108;  // characters a --help line may take

const evolution::Parameter& field(const std::string& pointer) {
  const evolution::Parameter* p = evolution::findParameter(pointer);
  if (!p) throw std::logic_error("no parameter " + pointer + " in the experiment's table");
  return *p;
}

std::string join(const std::vector<std::string>& words, const std::string& sep) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : sep) + w;
  return out;
}

// "≥ 0" or "in (0, 1]", for "must be …".
std::string rangeWords(const evolution::Parameter& p) {
  const std::string text = p.rangeText();
  return (text[0] == '[' || text[0] == '(') ? "in " + text : text;
}

// The default as the experiment file writes it: 0.01, 10.0, 3000, euclid (a word without its quotes).
std::string defaultText(const evolution::Parameter& p) {
  const Json d = p.defaultValue();
  return d.is_string() ? d.get<std::string>() : d.dump();
}

void outOfRange(const std::string& flag, const evolution::Parameter& p, const std::string& got) {
  throw UsageError(flag + ": must be " + rangeWords(p) + " (" + (p.unit.empty() ? "" : p.unit + "; ") +
                   p.pointer + "), got " + got);
}

// A range or a unit is one word for the wrapping ('\x01' stands for its spaces until the end).
std::string unbroken(std::string t) {
  std::replace(t.begin(), t.end(), ' ', '\x01');
  return t;
}

// A default as --help writes it: 20, 0.5.
std::string numberText(double v, bool integer) {
  if (integer) return std::to_string(static_cast<long long>(v));
  std::ostringstream s;
  s << v;
  return s.str();
}

// "  FLAG METAVAR   Meaning (facts)." wrapped at kHelpWidth, continuation lines indented to `column`. After
// a prefix the meaning goes on in lower case ("stochastic: time constant …").
std::string helpLine(const std::string& flag, const std::string& metavar, std::string meaning,
                     std::string facts, int column, const std::string& prefix) {
  while (!facts.empty() && (facts.back() == ' ' || facts.back() == ';')) facts.pop_back();
  if (!meaning.empty() && meaning.back() == '.') meaning.pop_back();
  if (!prefix.empty() && !meaning.empty() && meaning[0] >= 'A' && meaning[0] <= 'Z' &&
      !(meaning.size() > 1 && meaning[1] >= 'A' && meaning[1] <= 'Z'))
    meaning[0] = static_cast<char>(meaning[0] - 'A' + 'a');
  const std::string text = prefix + meaning + (facts.empty() ? "" : " (" + facts + ")") + ".";
  std::string head = "  " + flag + " " + metavar;
  const auto indent = static_cast<std::size_t>(column);
  head.resize(std::max(head.size() + 1, indent), ' ');
  std::string out = head;
  std::istringstream words(text);
  std::string word;
  std::size_t width = head.size();
  bool first = true;
  while (words >> word) {
    if (!first && width + 1 + word.size() > kHelpWidth) {
      out += "\n" + std::string(indent, ' ');
      width = indent;
      first = true;
    }
    out += (first ? "" : " ") + word;
    width += (first ? 0 : 1) + word.size();
    first = false;
  }
  std::replace(out.begin(), out.end(), '\x01', ' ');
  return out + "\n";
}

}  // namespace

std::string fieldHelp(const std::string& flag, const std::string& metavar, const std::string& pointer,
                      int column, const std::string& prefix, bool withDefault) {
  const evolution::Parameter& p = field(pointer);
  std::string facts;
  if (!p.unit.empty()) facts += unbroken(p.unit) + "; ";
  if (!p.choices.empty()) facts += join(p.choices, " | ") + "; ";
  if (p.range) facts += unbroken(p.rangeText()) + "; ";
  if (withDefault) facts += "default " + defaultText(p);
  return helpLine(flag, metavar, p.meaning, facts, column, prefix);
}

std::string NumberOption::help(int column) const {
  std::string facts;
  if (!unit.empty()) facts += unbroken(unit) + "; ";
  facts += unbroken(range.text(integer)) + "; ";
  facts += "default " + (defaultText.empty() ? numberText(fallback, integer) : defaultText);
  return helpLine(flag, metavar, meaning, facts, column, "");
}

double NumberOption::read(Args& args) const {
  const auto text = args.option(flag);
  if (!text) return fallback;
  const double v = integer ? static_cast<double>(parseInteger(flag, *text)) : parseNumber(flag, *text);
  if (const std::string why = range.problem(v, integer, unit); !why.empty())
    throw UsageError(flag + ": " + why);
  return v;
}

long long NumberOption::readInteger(Args& args) const {
  return static_cast<long long>(read(args));
}

double fieldNumber(Args& args, const std::string& flag, const std::string& pointer) {
  const evolution::Parameter& p = field(pointer);
  const auto text = args.option(flag);
  if (!text) return p.defaultValue().get<double>();
  const double v = parseNumber(flag, *text);
  if (p.range && !p.range->contains(v)) outOfRange(flag, p, *text);
  return v;
}

long long fieldInteger(Args& args, const std::string& flag, const std::string& pointer) {
  const evolution::Parameter& p = field(pointer);
  const auto text = args.option(flag);
  if (!text) return p.defaultValue().get<long long>();
  const long long v = parseInteger(flag, *text);
  if (p.range && !p.range->contains(static_cast<double>(v))) outOfRange(flag, p, *text);
  return v;
}

std::string fieldChoice(Args& args, const std::string& flag, const std::string& pointer) {
  const evolution::Parameter& p = field(pointer);
  const auto text = args.option(flag);
  if (!text) return p.defaultValue().get<std::string>();
  if (std::find(p.choices.begin(), p.choices.end(), *text) == p.choices.end())
    throw UsageError(flag + ": unknown value '" + *text + "' (known: " + join(p.choices, ", ") + "; " +
                     p.pointer + ")");
  return *text;
}

}  // namespace recolab::cli
