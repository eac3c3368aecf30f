// The paper's studies as commands: restitution, regimes, phase-diagram,
// scaling-study. Thin: parse, call studies/ (granflow_studies), print.
// Each runs its ensemble on every core (--jobs) or on MPI ranks (mpirun),
// stores a file per finished task in -o DIR (a rerun resumes), prints a
// table and its comparison with the paper (datasets/reference), and writes
// --json and --plots DIR.
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "studies/grid.hpp"
#include "studies/mpi.hpp"
#include "studies/phase_diagram.hpp"
#include "studies/regimes.hpp"
#include "studies/restitution.hpp"
#include "studies/scaling.hpp"
#include "libsim/core/errors.hpp"

namespace po = boost::program_options;

namespace granflow::cli {

namespace {

struct Common {
  int jobs = 0;
  std::string out, json, plots, reference, seed = "1";
  std::vector<std::string> sets;
};

void add_common(po::options_description& d, Common& c) {
  d.add_options()("help,h", "this help")(
      "jobs,j", po::value(&c.jobs), "worker threads (default: every core; under mpirun 1 per rank)")(
      "output,o", po::value(&c.out), "DIR for a file per finished task (a rerun resumes) and the default --json place")(
      "json", po::value(&c.json)->implicit_value(""),
      "write the result as JSON: --json alone to DIR/<study>.json with -o DIR, else to stdout; --json=FILE")(
      "plots", po::value(&c.plots), "DIR for the figures (gnuplot: PNG and SVG, with their scripts and data)")(
      "seed", po::value(&c.seed), "the study's seed; every task's seed derives from it and the task's id (default 1)")(
      "reference", po::value(&c.reference), "the paper's results (default datasets/reference/paper.ini)")(
      "set", po::value(&c.sets)->composing(), "a scene key for every run: section.key=value (repeatable; a key the study sets itself is refused)")(
      "quiet,q", "no progress on stderr");
}

studies::StudyOptions study_options(const Common& c, const po::variables_map& vm) {
  studies::StudyOptions s;
  try {
    std::size_t used = 0;
    const long long v = std::stoll(c.seed, &used);
    if (used != c.seed.size() || v < 0) throw std::invalid_argument("");
    s.seed = static_cast<std::uint64_t>(v);
  } catch (...) {
    throw sim::InputError("--seed '" + c.seed + "' is not a whole number >= 0");
  }
  if (vm.count("jobs") && c.jobs < 1) throw sim::InputError("--jobs must be at least 1");
  s.runner.jobs = c.jobs;
  s.runner.dir = c.out;
  s.runner.quiet = vm.count("quiet") > 0;
  s.reference = c.reference;
  s.sets = c.sets;
  return s;
}

const char* kLists = "\nLists: comma-separated values, ranges start:end:step (end included), or both: 0.1,0.2:0.3:0.05\n";

// What every study command holds: its MPI session (first, so that under
// mpirun the ranks start before anything else), its options with the common
// ones, and where their values go.
struct StudyCommand {
  studies::mpi::Session mpi_session;
  po::options_description opts;
  Common c;
  explicit StudyCommand(const std::string& usage) : opts(usage) { add_common(opts, c); }
};

// The command line, with the common options into `study`; nullopt after
// printing the help.
std::optional<po::variables_map> parse_study(const std::vector<std::string>& args, const StudyCommand& cmd,
                                             studies::StudyOptions& study) {
  po::variables_map vm = parse_command_line(args, cmd.opts);
  if (vm.count("help")) {
    std::cout << cmd.opts << kLists;
    return std::nullopt;
  }
  study = study_options(cmd.c, vm);
  return vm;
}

// Table on stdout, JSON where asked, figures, and the cost on stderr.
template <class R>
int finish(const std::string& study, const Common& c, const po::variables_map& vm, const R& result,
           std::string (*table)(const R&), studies::Json (*json)(const R&), void (*plots)(const R&, const std::string&)) {
  if (!result.ensemble.root) return 0;  // MPI ranks other than 0 hold no results
  const bool want_json = vm.count("json") > 0;
  std::string json_path = c.json;
  if (want_json && json_path.empty() && !c.out.empty()) json_path = c.out + "/" + study + ".json";
  const bool json_stdout = want_json && (json_path.empty() || json_path == "-");
  if (!json_stdout) std::fputs(table(result).c_str(), stdout);
  if (want_json) {
    const std::string text = json(result).dump();
    if (json_stdout) std::fputs(text.c_str(), stdout);
    else studies::write_text_file(json_path, text);
  }
  std::fflush(stdout);
  if (!c.plots.empty()) {
    std::filesystem::create_directories(c.plots);
    plots(result, c.plots);
  }
  if (!vm.count("quiet")) {
    std::fprintf(stderr, "%s\n", studies::cost_line(study, result.ensemble).c_str());
    if (want_json && !json_stdout) std::fprintf(stderr, "%s: wrote %s\n", study.c_str(), json_path.c_str());
    if (!c.plots.empty()) std::fprintf(stderr, "%s: figures in %s\n", study.c_str(), c.plots.c_str());
  }
  return 0;
}

std::vector<double> values(const po::variables_map& vm, const char* key, const std::vector<double>& fallback) {
  if (!vm.count(key)) return fallback;
  return studies::parse_values(vm[key].as<std::string>(), std::string("--") + key);
}

int cmd_restitution(const std::vector<std::string>& args) {
  StudyCommand cmd(
      "granflow restitution [options]\n\nOne collision at a time: a free pair head-on (m_eff = 1/2) and a disk dropped on a "
      "glued disk (m_eff = 1), e_n averaged over touch phases, against the analytic linear spring-dashpot and the "
      "paper's \"around 0.7\".\n\nOptions");
  int phases = 8;
  cmd.opts.add_options()("speeds", po::value<std::string>(), "impact speeds (default 0.5,1,2,4)")(
      "dt", po::value<std::string>(), "time steps (default 1e-4,1e-5)")("phases", po::value(&phases),
                                                                        "touch phases averaged over (default 8)");
  studies::RestitutionOptions o;
  const auto parsed = parse_study(args, cmd, o.study);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  o.speeds = values(vm, "speeds", o.speeds);
  o.dts = values(vm, "dt", o.dts);
  o.phases = phases;
  const auto r = studies::run_restitution(o);
  return finish("restitution", cmd.c, vm, r, studies::restitution_table, studies::restitution_json, studies::restitution_plots);
}

int cmd_regimes(const std::vector<std::string>& args) {
  studies::RegimesOptions o;
  StudyCommand cmd(
      "granflow regimes [options]\n\nOne disk (n = 1) on the rough slope over a grid of sin theta and a set of starts "
      "(u0, v0, drop height): each run stops (A), stays steady (B) or accelerates (C); fractions per sin theta, the "
      "A/B and B/C boundaries and the band where the outcome depends on the start.\n\nOptions");
  cmd.opts.add_options()("sin-theta", po::value<std::string>(), "grid of sin theta (default 0.05:0.25:0.005)")(
      "u0", po::value<std::string>(), "initial velocities down the slope (default 0.5,1,2,4)")(
      "v0", po::value<std::string>(), "initial vertical velocities (default 0)")(
      "repeats", po::value(&o.repeats), "starts per (u0, v0), each from another drop height (default 4)")(
      "alpha", po::value(&o.alpha), "drop height spread: y(0) = 1.002 + alpha xi (default 3)")(
      "t-max", po::value(&o.t_max), "length of each run (default 1000)")(
      "window", po::value(&o.window), "final fraction of t_max over which a steady run's mean u is taken (default 0.5)")(
      "stop-below", po::value(&o.stop_below), "stopped: E below this ... (default 1e-8)")(
      "stop-confirm", po::value(&o.stop_confirm), "... for this long (default 1)")(
      "accelerated-above", po::value(&o.accelerated_above), "accelerated: E above this (default 50)")(
      "sample-every", po::value(&o.sample_every), "E sampled this often in the final window for the growth test (default 0.1)")(
      "trend-alpha", po::value(&o.trend_alpha), "level of the growth test of E over the final window (default 0.01)")(
      "same-velocity", po::value(&o.same_velocity_tolerance), "steady starts agree when sd/mean <= this (default 0.1)")(
      "n-s", po::value(&o.n_s), "base disks: L = 1.002 n_s (default 20)");
  const auto parsed = parse_study(args, cmd, o.study);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  o.sin_theta = values(vm, "sin-theta", studies::default_regimes_grid());
  o.u0 = values(vm, "u0", o.u0);
  o.v0 = values(vm, "v0", o.v0);
  const auto r = studies::run_regimes(o);
  return finish("regimes", cmd.c, vm, r, studies::regimes_table, studies::regimes_json, studies::regimes_plots);
}

int cmd_phase_diagram(const std::vector<std::string>& args) {
  studies::PhaseDiagramOptions o;
  StudyCommand cmd(
      "granflow phase-diagram [options]\n\nThe paper's phase diagram (fig. 3) at L = 20.04: per (sin theta, rho) point "
      "--trials runs; accelerated if mean E exceeds 500 by t_max, static if it falls below --static-below, uniform "
      "otherwise; a point takes the class of more than half its runs.\n\nOptions");
  cmd.opts.add_options()("sin-theta", po::value<std::string>(), "grid of sin theta (default 0.1:0.5:0.05)")(
      "rho", po::value<std::string>(), "grid of rho = n / L (default 0.25:1.5:0.25)")(
      "trials", po::value(&o.trials), "runs per point (default 10)")("t-max", po::value(&o.t_max), "length of each run (default 20000)")(
      "accelerated-above", po::value(&o.accelerated_above), "accelerated: mean E above this (default 500)")(
      "trend-alpha", po::value(&o.trend_alpha), "level of the growth test of mean E over the second half (default 0.01)")(
      "static-below", po::value(&o.static_below), "mean E threshold of 'static' (default 1e-6)")(
      "below-after", po::value(&o.below_after), "the static test applies from this time (default 10)")(
      "n-s", po::value(&o.n_s), "base disks: L = 1.002 n_s (default 20)")("alpha", po::value(&o.alpha), "drop height spread: y(0) = 1.002 + alpha xi (default 3)")(
      "quick", "a small grid that finishes in about five minutes on two cores: sin theta 0.3,0.4,0.45,0.5 x rho "
               "0.5,0.65,1; 3 trials; t_max 5000 (other options still override)");
  const auto parsed = parse_study(args, cmd, o.study);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  if (vm.count("quick")) {
    const studies::PhaseDiagramOptions q = studies::quick_phase_diagram();
    if (!vm.count("trials")) o.trials = q.trials;
    if (!vm.count("t-max")) o.t_max = q.t_max;
    o.sin_theta = q.sin_theta;
    o.rho = q.rho;
  }
  o.sin_theta = values(vm, "sin-theta", o.sin_theta.empty() ? studies::default_phase_sin_theta() : o.sin_theta);
  o.rho = values(vm, "rho", o.rho.empty() ? studies::default_phase_rho() : o.rho);
  const auto r = studies::run_phase_diagram(o);
  return finish("phase-diagram", cmd.c, vm, r, studies::phase_diagram_table, studies::phase_diagram_json,
                studies::phase_diagram_plots);
}

int cmd_scaling_study(const std::vector<std::string>& args) {
  studies::ScalingOptions o;
  StudyCommand cmd(
      "granflow scaling-study [options]\n\nLong runs at sin theta = 0.45 over system sizes L and densities rho, several "
      "seeds each: onset of clustering or censoring, clustered or not, cluster length l and height h; then beta, "
      "beta', L_c with intervals and the survival of uniform flow per L.\n\nThe default is small (L 125.25,250.5,501; "
      "rho 0.75; 2 seeds; t_end 3000: minutes). --paper: L 250.5,501,1002,2004; rho 0.75,1; 5 seeds; t_end 10000 (about "
      "1.9 CPU-hours with jumps, the default; seven with --set numerics.free_flight=step; docs/results.md).\n\nOptions");
  cmd.opts.add_options()("L", po::value<std::string>(), "system sizes, each 1.002 n_s (default 125.25,250.5,501)")(
      "rho", po::value<std::string>(), "densities (default 0.75)")("seeds", po::value(&o.seeds), "runs per (L, rho) (default 2)")(
      "t-end", po::value(&o.t_end), "length of each run (default 3000)")(
      "sin-theta", po::value(&o.sin_theta), "slope of every run (default 0.45)")(
      "alpha", po::value(&o.alpha), "drop height spread: y(0) = 1.002 + alpha xi (default 3)")(
      "transient", po::value(&o.transient), "analysis starts at this time (default 300)")(
      "snapshot-every", po::value(&o.snapshot_every), "frames for the cluster geometry (default 10)")(
      "paper", "the paper-size setting (other options still override)");
  const auto parsed = parse_study(args, cmd, o.study);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  if (vm.count("paper")) {
    const studies::ScalingOptions p = studies::paper_scaling();
    o.L = p.L;
    o.rho = p.rho;
    if (!vm.count("seeds")) o.seeds = p.seeds;
    if (!vm.count("t-end")) o.t_end = p.t_end;
  }
  o.L = values(vm, "L", o.L);
  o.rho = values(vm, "rho", o.rho);
  const auto r = studies::run_scaling(o);
  return finish("scaling-study", cmd.c, vm, r, studies::scaling_table, studies::scaling_json, studies::scaling_plots);
}

const Command kStudyCommands[] = {
    {"accuracy", "error against cost per integrator and dt: granflow accuracy [--full] [--json] [--plots DIR] [--tolerance X]", cmd_accuracy},
    {"restitution", "study: e_n and contact time vs analytic and the paper: granflow restitution [--json] [--plots DIR]", cmd_restitution},
    {"regimes", "study: single-particle regimes A/B/C over sin theta: granflow regimes [--sin-theta LIST] [-o DIR]", cmd_regimes},
    {"phase-diagram", "study: the (sin theta, rho) diagram at L = 20.04: granflow phase-diagram [--quick] [-o DIR]", cmd_phase_diagram},
    {"scaling-study", "study: clustering onset, l, h, beta, L_c over L: granflow scaling-study [--paper] [-o DIR]", cmd_scaling_study},
};

}  // namespace

std::span<const Command> study_commands() { return kStudyCommands; }

}  // namespace granflow::cli
