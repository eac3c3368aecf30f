#pragma once
// The paper's results (datasets/reference/paper.ini) and the comparison of a
// study's measurement with them.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "libanalysis/present/json.hpp"

namespace granflow::studies {

using present::Json;  // the one JSON writer (libanalysis/present)

struct ReferenceEntry {
  std::string id;                            // the INI section, e.g. "regimes.A_upper"
  std::map<std::string, std::string> fields;  // value, low, high, class, where, ...
  bool has(const std::string& key) const { return fields.count(key) > 0; }
  const std::string& text(const std::string& key) const;  // throws InputError naming the entry
  double number(const std::string& key) const;
};

class Reference {
 public:
  // Empty path: the default file (GRANFLOW_REFERENCE, else the one in the
  // source tree this binary was built from, else the installed one).
  static Reference load(const std::string& path = {});
  static Reference from_text(const std::string& text, const std::string& origin);
  static std::string default_path();

  const ReferenceEntry* find(const std::string& id) const;
  const std::string& origin() const { return origin_; }
  bool loaded() const { return loaded_; }
  const std::string& problem() const { return problem_; }  // why not loaded

 private:
  std::vector<ReferenceEntry> entries_;
  std::string origin_, problem_;
  bool loaded_ = false;
};

// inconclusive: a measured interval that straddles a bound of the paper's range.
enum class Verdict { agree, disagree, not_measured, no_reference, inconclusive };
std::string to_string(Verdict v);

struct Comparison {
  std::string id;        // reference entry
  std::string quantity;  // what is compared
  std::string paper;     // the paper's value as text
  std::string measured;  // ours as text
  std::string where;     // where in the paper
  Verdict verdict = Verdict::not_measured;
  std::string note;
};

// measured inside [low, high] of the entry (or value +- tolerance).
Comparison compare_number(const Reference& ref, const std::string& id, double measured, const std::string& measured_text = {});
// A measured value with its interval [lower, upper] against the entry's range:
// agree when the whole interval lies inside it, disagree when the whole
// interval lies outside, inconclusive when it straddles a bound.
Comparison compare_interval(const Reference& ref, const std::string& id, double measured, double lower, double upper,
                            const std::string& measured_text);
// measured equals the entry's `class`.
Comparison compare_class(const Reference& ref, const std::string& id, const std::string& measured_class,
                         const std::string& measured_text = {});
// Fills quantity, paper and where from the entry (verdict left to the caller).
Comparison describe(const Reference& ref, const std::string& id);

std::string comparisons_text(const std::vector<Comparison>& cs);
Json comparisons_json(const std::vector<Comparison>& cs);
// "3 agree, 1 disagree, 2 not measured"
std::string comparisons_summary(const std::vector<Comparison>& cs);

}  // namespace granflow::studies
