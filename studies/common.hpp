#pragma once
// What every study shares: its seed, the runner's settings, the reference
// file, and the helpers for tables and gnuplot figures.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "libanalysis/present/json.hpp"
#include "libanalysis/present/table.hpp"
#include "studies/reference.hpp"
#include "studies/runner.hpp"
#include "libsim/scene/scene.hpp"

namespace granflow::studies {

// The studies write their tables and JSON with libanalysis/present, as the
// analyze report does.
using present::fmt;
using present::Json;
using present::num;
using present::Table;

struct StudyOptions {
  std::uint64_t seed = 1;        // the study's seed; every task's seed derives from it and the task id
  RunnerOptions runner;          // --jobs, -o DIR, --quiet
  std::string reference;         // --reference FILE; empty: Reference::default_path()
  std::vector<std::string> sets; // --set section.key=value applied to every task's scene
};

// What every study's result starts with: its options, its ensemble (costs,
// and on MPI ranks other than 0 no results) and its comparison with the paper.
template <class Options>
struct StudyResult {
  Options options;
  EnsembleOutcome ensemble;
  std::vector<Comparison> comparisons;
};

// The element of `items` that `same` picks, or a new one at the end (then
// `created` is set): how a study groups its runs into points.
template <class T, class Same>
T& find_or_add(std::vector<T>& items, Same same, bool& created) {
  created = false;
  for (T& item : items)
    if (same(item)) return item;
  created = true;
  return items.emplace_back();
}

// A study's scene as a value: the built-in defaults with the user's --set
// applied (sim::apply_override, which names a bad key or value as a scene file
// would). The study then sets its own fields, which win, and validates it
// (validated()); a scene is turned into text only where it is stored (the
// task's input, sim::scene_text).
sim::Scene user_scene(const StudyOptions& o);
sim::Scene validated(sim::Scene s);
// validated, and the user's --set keys checked against what the study set
// after them: a key the study overrode would be dropped without a word, so it
// is refused, naming the key and the value the study gave it.
sim::Scene validated(sim::Scene s, const StudyOptions& o);
// A task's cost estimate for the runner (Task::cost): its disks times its steps.
double disk_steps(const sim::Scene& s);
// user_scene with what regimes, phase diagram and scaling share: the paper's
// layout on n_s base disks at sin_theta and alpha, the task's seed, to t_end,
// and no wall-clock checkpoints (a task is run again, never resumed).
sim::Scene paper_scene(const StudyOptions& o, int n_s, double sin_theta, double alpha, std::uint64_t seed, double t_end);

// run_ensemble on the study's runner settings, its progress and cost lines
// labelled with the study's name.
EnsembleOutcome run_study(const std::string& label, const StudyOptions& o, const std::vector<Task>& tasks,
                          const std::function<Record(std::size_t)>& work);

// Every study's JSON: {"study": name, "parameters": ..., its parts in order,
// "comparison": the comparison with the paper, "run": run_info_json}.
Json study_json(const char* name, Json parameters, std::initializer_list<std::pair<const char*, Json>> parts,
                const std::vector<Comparison>& comparisons, const EnsembleOutcome& e);
// An array with one element per item, each(item).
template <class T, class Each>
Json json_array(const std::vector<T>& items, Each each) {
  Json a = Json::array();
  for (const T& item : items) a.push(each(item));
  return a;
}

// The study's own description for JSON (no wall times: equal results give equal files).
Json run_info_json(const EnsembleOutcome& e);
// "ran 12 tasks (30 reused from DIR) in 1m20s on 2 threads x 1 rank"
std::string cost_line(const std::string& label, const EnsembleOutcome& e);

// Figures: writes DIR/<name>.gp (gnuplot script drawing `body` to
// DIR/<name>.png and DIR/<name>.svg, present::gnuplot_script) and runs gnuplot
// in DIR (present::run_gnuplot). Data files the body reads must already be in
// DIR. Returns false (and says why on stderr) when gnuplot is missing or
// fails; the script stays for a later run.
bool gnuplot_figure(const std::string& dir, const std::string& name, const std::string& body, int width = 900,
                    int height = 600);
void write_text_file(const std::string& path, const std::string& text);  // atomically; creates folders

}  // namespace granflow::studies
