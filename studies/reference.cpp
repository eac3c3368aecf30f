#include "studies/reference.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "studies/record.hpp"
#include "libsim/core/errors.hpp"

#ifndef GRANFLOW_REFERENCE_SOURCE
#define GRANFLOW_REFERENCE_SOURCE ""
#endif
#ifndef GRANFLOW_REFERENCE_INSTALLED
#define GRANFLOW_REFERENCE_INSTALLED ""
#endif

namespace granflow::studies {

const std::string& ReferenceEntry::text(const std::string& key) const {
  const auto it = fields.find(key);
  if (it == fields.end()) throw sim::InputError("reference entry [" + id + "] has no '" + key + "'");
  return it->second;
}

double ReferenceEntry::number(const std::string& key) const {
  try {
    return parse_number(text(key));
  } catch (const std::invalid_argument&) {
    throw sim::InputError("reference entry [" + id + "] " + key + " = '" + text(key) + "' is not a number");
  }
}

std::string Reference::default_path() {
  if (const char* env = std::getenv("GRANFLOW_REFERENCE")) return env;
  for (const char* p : {GRANFLOW_REFERENCE_SOURCE, GRANFLOW_REFERENCE_INSTALLED})
    if (*p && std::filesystem::exists(p)) return p;
  return GRANFLOW_REFERENCE_SOURCE;
}

Reference Reference::load(const std::string& path) {
  const std::string p = path.empty() ? default_path() : path;
  std::ifstream f(p);
  if (!f) {
    Reference r;
    r.origin_ = p;
    r.problem_ = "cannot read the reference file '" + p + "'";
    return r;
  }
  std::ostringstream buf;
  buf << f.rdbuf();
  return from_text(buf.str(), p);
}

Reference Reference::from_text(const std::string& text, const std::string& origin) {
  Reference r;
  r.origin_ = origin;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  auto trim = [](std::string s) {
    const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  while (std::getline(in, line)) {
    ++number;
    line = trim(line);
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    if (line.front() == '[') {
      if (line.back() != ']') throw sim::InputError(origin + ":" + std::to_string(number) + ": bad section line");
      r.entries_.push_back({trim(line.substr(1, line.size() - 2)), {}});
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos || r.entries_.empty())
      throw sim::InputError(origin + ":" + std::to_string(number) + ": expected key = value inside a [section]");
    r.entries_.back().fields[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  r.loaded_ = true;
  return r;
}

const ReferenceEntry* Reference::find(const std::string& id) const {
  for (const auto& e : entries_)
    if (e.id == id) return &e;
  return nullptr;
}

std::string to_string(Verdict v) {
  switch (v) {
    case Verdict::agree: return "agree";
    case Verdict::disagree: return "DISAGREE";
    case Verdict::not_measured: return "not measured";
    case Verdict::no_reference: return "no reference";
    case Verdict::inconclusive: return "inconclusive";
  }
  return "?";
}

Comparison describe(const Reference& ref, const std::string& id) {
  Comparison c;
  c.id = id;
  const ReferenceEntry* e = ref.find(id);
  if (!e) {
    c.verdict = Verdict::no_reference;
    c.note = ref.loaded() ? "no entry [" + id + "] in " + ref.origin() : ref.problem();
    return c;
  }
  c.quantity = e->has("quantity") ? e->text("quantity") : id;
  c.where = e->has("where") ? e->text("where") : "";
  if (e->has("paper")) c.paper = e->text("paper");
  else if (e->has("low") && e->has("high")) c.paper = e->text("low") + " .. " + e->text("high");
  else if (e->has("value")) c.paper = e->text("value");
  else if (e->has("class")) c.paper = e->text("class");
  return c;
}

namespace {
// The paper's range of an entry: [low, high] (either may be open), else value +- tolerance.
std::pair<double, double> range_of(const ReferenceEntry& e) {
  if (e.has("low") || e.has("high"))
    return {e.has("low") ? e.number("low") : -INFINITY, e.has("high") ? e.number("high") : INFINITY};
  const double v = e.number("value"), tol = e.has("tolerance") ? e.number("tolerance") : 0.0;
  return {v - tol, v + tol};
}
}  // namespace

Comparison compare_number(const Reference& ref, const std::string& id, double measured, const std::string& measured_text) {
  Comparison c = describe(ref, id);
  c.measured = measured_text.empty() ? number_text(measured) : measured_text;
  if (c.verdict == Verdict::no_reference) return c;
  const ReferenceEntry& e = *ref.find(id);
  if (!std::isfinite(measured)) {
    c.verdict = Verdict::not_measured;
    return c;
  }
  const auto [low, high] = range_of(e);
  c.verdict = (measured >= low && measured <= high) ? Verdict::agree : Verdict::disagree;
  return c;
}

Comparison compare_interval(const Reference& ref, const std::string& id, double measured, double lower, double upper,
                            const std::string& measured_text) {
  Comparison c = compare_number(ref, id, measured, measured_text);
  if (c.verdict != Verdict::agree && c.verdict != Verdict::disagree) return c;
  const ReferenceEntry& e = *ref.find(id);
  const auto [low, high] = range_of(e);
  if (!(lower <= measured && measured <= upper)) return c;  // no usable interval: the point decides
  if (lower >= low && upper <= high) c.verdict = Verdict::agree;
  else if (upper < low || lower > high) c.verdict = Verdict::disagree;
  else {
    c.verdict = Verdict::inconclusive;
    // Appended piece by piece: GCC 12 warns (-Wrestrict, wrongly) on "literal" + a temporary string.
    std::string note = "the interval straddles the paper's bound";
    if (lower < low) note.append(" ").append(number_text(low));
    if (upper > high) note.append(" ").append(number_text(high));
    if (!c.note.empty()) note.append("; ").append(c.note);
    c.note = std::move(note);
  }
  return c;
}

Comparison compare_class(const Reference& ref, const std::string& id, const std::string& measured_class,
                         const std::string& measured_text) {
  Comparison c = describe(ref, id);
  c.measured = measured_text.empty() ? measured_class : measured_text;
  if (c.verdict == Verdict::no_reference) return c;
  if (measured_class.empty()) {
    c.verdict = Verdict::not_measured;
    return c;
  }
  c.verdict = measured_class == ref.find(id)->text("class") ? Verdict::agree : Verdict::disagree;
  return c;
}

std::string comparisons_summary(const std::vector<Comparison>& cs) {
  int n[5] = {0, 0, 0, 0, 0};
  for (const auto& c : cs) ++n[static_cast<int>(c.verdict)];
  std::string s = std::to_string(n[0]) + " agree, " + std::to_string(n[1]) + " disagree";
  if (n[4]) s += ", " + std::to_string(n[4]) + " inconclusive";
  if (n[2]) s += ", " + std::to_string(n[2]) + " not measured";
  if (n[3]) s += ", " + std::to_string(n[3]) + " without a reference entry";
  return s;
}

std::string comparisons_text(const std::vector<Comparison>& cs) {
  std::string out = "Comparison with the paper (datasets/reference): " + comparisons_summary(cs) + "\n";
  for (const auto& c : cs) {
    std::string verdict = to_string(c.verdict);
    verdict.resize(std::max<std::size_t>(verdict.size(), 13), ' ');
    out += "  " + verdict + " " + (c.quantity.empty() ? c.id : c.quantity) + "\n      paper: " + c.paper +
           "   measured: " + c.measured + "\n";
    if (!c.where.empty()) out += "      where: " + c.where + "\n";
    if (!c.note.empty()) out += "      note: " + c.note + "\n";
  }
  return out;
}

Json comparisons_json(const std::vector<Comparison>& cs) {
  Json a = Json::array();
  for (const auto& c : cs) {
    Json o = Json::object({{"id", c.id}, {"quantity", c.quantity}, {"paper", c.paper}, {"measured", c.measured},
                           {"verdict", to_string(c.verdict) == "DISAGREE" ? std::string("disagree") : to_string(c.verdict)},
                           {"where", c.where}});
    if (!c.note.empty()) o["note"] = c.note;
    a.push(std::move(o));
  }
  return a;
}

}  // namespace granflow::studies
