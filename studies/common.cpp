#include "studies/common.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "libanalysis/present/figure.hpp"
#include "libsim/core/errors.hpp"

namespace granflow::studies {

sim::Scene user_scene(const StudyOptions& o) {
  sim::Scene s;
  for (const std::string& set : o.sets) sim::apply_override(s, set);
  return s;
}

sim::Scene paper_scene(const StudyOptions& o, int n_s, double sin_theta, double alpha, std::uint64_t seed, double t_end) {
  sim::Scene s = user_scene(o);
  s.n_s = n_s;
  s.sin_theta = sin_theta;
  s.alpha = alpha;
  s.seed = seed;
  s.t_end = t_end;
  s.layout = sim::Layout::paper;
  s.checkpoint_wall = 0.0;
  return s;
}

sim::Scene validated(sim::Scene s) {
  sim::validate(s);
  return s;
}

sim::Scene validated(sim::Scene s, const StudyOptions& o) {
  s = validated(std::move(s));
  if (o.sets.empty()) return s;
  // Each key applied again: one the study set after it changes the scene
  // once more (a key it left alone, or set to the same value, does not).
  const std::string text = sim::scene_text(s);
  for (const std::string& set : o.sets) {
    sim::Scene again = s;
    sim::apply_override(again, set);
    bool changed = true;  // a key that the validated scene refuses now was overridden too (say, rho for a study's n)
    try {
      sim::validate(again);
      changed = sim::scene_text(again) != text;
    } catch (const sim::InputError&) {
    }
    if (!changed) continue;
    const std::string key = set.substr(0, set.find('='));
    const sim::Keyword* k = sim::find_keyword(key);  // the study's value, as its stored text holds it
    const std::string now = k && sim::recorded(*k, s) ? std::string(k->key) + " = " + k->get(s) : std::string();
    throw sim::InputError("--set " + set + ": the study sets " + key + " itself" +
                          (now.empty() ? std::string() : " (here " + now + ")") +
                          ", so the key would be ignored; the study's own options set it (--help)");
  }
  return s;
}

double disk_steps(const sim::Scene& s) { return static_cast<double>(s.n) * static_cast<double>(s.total_steps()); }

EnsembleOutcome run_study(const std::string& label, const StudyOptions& o, const std::vector<Task>& tasks,
                          const std::function<Record(std::size_t)>& work) {
  RunnerOptions runner = o.runner;
  runner.label = label;
  return run_ensemble(tasks, work, runner);
}

Json study_json(const char* name, Json parameters, std::initializer_list<std::pair<const char*, Json>> parts,
                const std::vector<Comparison>& comparisons, const EnsembleOutcome& e) {
  Json j = Json::object({{"study", name}, {"parameters", std::move(parameters)}});
  j.add(parts);
  return j.add({{"comparison", comparisons_json(comparisons)}, {"run", run_info_json(e)}});
}

Json run_info_json(const EnsembleOutcome& e) {
  Json o = Json::object();
  o["tasks"] = e.results.size();
  return o;
}

std::string cost_line(const std::string& label, const EnsembleOutcome& e) {
  const long t = static_cast<long>(e.wall_seconds + 0.5);
  std::string per_rank;
  if (e.ranks > 1) {
    per_rank = " (tasks per rank:";
    for (std::size_t k = 0; k < e.tasks_per_rank.size(); ++k) per_rank += fmt(" %zu", e.tasks_per_rank[k]);
    per_rank += ")";
  }
  return fmt("%s: %zu tasks, %zu run now and %zu reused, in %ldm%02lds (%.1f s) on %d thread%s x %d rank%s; %.1f s of CPU in the "
             "tasks run now (each task's in DIR/tasks/<id>.cost)",
             label.c_str(), e.results.size(), e.computed, e.reused, t / 60, t % 60, e.wall_seconds, e.jobs,
             e.jobs == 1 ? "" : "s", e.ranks, e.ranks == 1 ? "" : "s", e.cpu_seconds) + per_rank;
}

void write_text_file(const std::string& path, const std::string& text) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) throw sim::InputError("cannot create '" + parent.string() + "': " + ec.message());
  }
  write_file_atomic(path, text);
}

namespace {

// The studies' look: sans 10, and each figure's multiplot closed after its body.
std::string terminal(const std::string& format, int width, int height) {
  return format == "png" ? fmt("set terminal pngcairo size %d,%d font 'sans,10'\n", width, height)
                         : fmt("set terminal svg size %d,%d font 'sans,10'\n", width, height);
}

}  // namespace

bool gnuplot_figure(const std::string& dir, const std::string& name, const std::string& body, int width, int height) {
  const present::FigureLook look{{"png", "svg"}, &terminal, "\nunset multiplot\nset output\n"};
  const std::vector<present::Figure> figures{{name, body, width, height}};
  write_text_file(dir + "/" + name + ".gp",
                  present::gnuplot_script("# " + name + ": written by granflow; `gnuplot " + name + ".gp` redraws " + name +
                                              ".png and " + name + ".svg\n",
                                          figures, look));
  try {
    present::run_gnuplot("gnuplot", dir, name + ".gp", present::figure_files(figures, look));
  } catch (const present::FigureError& e) {
    std::fprintf(stderr, "granflow: %s; %s/%s.gp is kept for a later run\n", e.what(), dir.c_str(), name.c_str());
    return false;
  }
  return true;
}

}  // namespace granflow::studies
