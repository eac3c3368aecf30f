// granflow analyze: what each run did, in ten seconds of reading; --json for
// programs; --plots DIR for the paper's figures. The work is in
// libanalysis/report (a library, so tests call it without a shell).
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "libanalysis/report/analyze.hpp"
#include "libanalysis/report/json.hpp"
#include "libanalysis/report/plots.hpp"
#include "libanalysis/report/read_dump.hpp"
#include "libanalysis/report/read_run.hpp"
#include "libanalysis/report/text.hpp"
#include "libsim/io/lammps_dump.hpp"
#include "libsim/io/probe.hpp"
#include "libsim/io/regular_file.hpp"

namespace po = boost::program_options;

namespace granflow::cli {

namespace {
// A scene (INI) handed to analyze: not HDF5, and named .ini or opening with a
// section or a comment. Told apart before the HDF5 reader's generic refusal.
bool looks_like_scene_file(const std::string& path, const std::string& head) {
  if (head.rfind("\x89HDF", 0) == 0) return false;
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".ini") == 0) return true;
  const auto first = head.find_first_not_of(" \t\r\n");
  return first != std::string::npos && (head[first] == '[' || head[first] == '#' || head[first] == ';');
}
}  // namespace

int cmd_analyze(const std::vector<std::string>& args) {
  namespace rep = analysis::report;
  po::options_description opts(
      "granflow analyze RUN.h5|DUMP [RUN.h5|DUMP ...] [options]\n\n"
      "Per run: scene, state of the flow, clustering (red-noise test of the flux\n"
      "spectrum), its onset, T and v_c = L/T, cluster l and h, cluster speed,\n"
      "energy plateaus. With several runs also the survival of uniform flow.\n"
      "DUMP: a LAMMPS text dump (dump custom with id x y vx vy, and type, omegaz, ix,\n"
      "mass, radius when present), in units d = m = g = 1; mean E and the crossings of\n"
      "x = L/2 are derived from its frames.\n\nOptions");
  std::vector<std::string> runs;
  std::string plots;
  rep::AnalyzeOptions ao;
  rep::DumpReading dump;
  opts.add_options()("help,h", "this help")("json", "print JSON instead of text")(
      "plots", po::value(&plots)->value_name("DIR"), "write PNG and SVG figures (gnuplot) into DIR")(
      "force", "overwrite existing plot files in DIR")(
      "transient", po::value(&ao.transient)->value_name("T"), "analyse from t = T on (default min(300, t_end / 4))")(
      "dt-flux", po::value(&ao.dt_flux)->default_value(10.0), "Delta t of the flux Phi(t)")(
      "static-below", po::value(&ao.static_below)->value_name("E"),
      "static when the last mean E is below E (default: the run's stop.mean_E_below, else 1e-4)")(
      "cluster-smoothing", po::value(&ao.cluster.density.smoothing)->default_value(ao.cluster.density.smoothing),
      "sd of the Gaussian smoothing of the density along x (d)")(
      "cluster-threshold", po::value(&ao.cluster.threshold_factor)->default_value(ao.cluster.threshold_factor),
      "a cluster is where the smoothed density exceeds this times n/L")(
      "base-type", po::value(&dump.base_type)->value_name("T"), "LAMMPS dump: atoms of type T are the rough base (default: none)")(
      "dt", po::value(&dump.dt)->value_name("DT"), "LAMMPS dump without ITEM: TIME: the time per timestep")(
      "sin-theta", po::value(&dump.sin_theta)->value_name("S"), "LAMMPS dump: the slope's sin theta, for the report");
  const auto parsed = parse_runs_command(args, opts, runs,
                                         "\nThe figures: P_mean_E, P_flux, P_E1, P_spectrum, P_spacetime (P: the run file's name),\n"
                                         "and survival with several runs. GRANFLOW_GNUPLOT names another gnuplot.\n");
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  if (!(ao.dt_flux > 0.0) || !std::isfinite(ao.dt_flux)) throw sim::InputError("--dt-flux must be a positive number");
  if (vm.count("transient") && !(ao.transient >= 0.0 && std::isfinite(ao.transient)))
    throw sim::InputError("--transient must be a time >= 0");
  if (vm.count("static-below") && !(ao.static_below > 0.0 && std::isfinite(ao.static_below)))
    throw sim::InputError("--static-below must be a positive number");
  if (!(ao.cluster.density.smoothing >= 0.0) || !std::isfinite(ao.cluster.density.smoothing))
    throw sim::InputError("--cluster-smoothing must be a length >= 0");
  if (!(ao.cluster.threshold_factor > 0.0) || !std::isfinite(ao.cluster.threshold_factor))
    throw sim::InputError("--cluster-threshold must be a positive number");
  if (vm.count("force") && plots.empty()) throw sim::InputError("--force only applies with --plots DIR");
  const bool json = vm.count("json") > 0;

  if (vm.count("dt") && !(dump.dt > 0.0 && std::isfinite(dump.dt))) throw sim::InputError("--dt must be a positive time");
  if (vm.count("base-type") && dump.base_type <= 0) throw sim::InputError("--base-type must be a LAMMPS atom type (>= 1)");

  std::vector<rep::RunInput> inputs;
  for (const auto& r : runs) {
    sim::require_regular_file(r);  // before the sniffing read below
    std::string head(64, '\0');
    {
      std::ifstream in(r, std::ios::binary);
      in.read(head.data(), static_cast<std::streamsize>(head.size()));
      head.resize(static_cast<std::size_t>(in.gcount()));
    }
    if (looks_like_scene_file(r, head))
      throw sim::InputError("'" + r + "' is a scene file, not a run: run it first (granflow run " + r +
                            " -o RUN.h5), then granflow analyze RUN.h5");
    if (sim::looks_like_lammps_dump(head)) {  // plain text, no HDF5: no child needed
      inputs.push_back(rep::read_lammps_run(r, dump));
      continue;
    }
    // First in a child (sim::probe_read), with every snapshot frame, which
    // the analysis otherwise loads on demand in-process: a damaged chunk
    // index is found only when its frame is read.
    sim::probe_read(r, [&] {
      const rep::RunInput in = rep::read_run(r);
      if (in.snapshot_positions)
        for (std::size_t k = 0; k < in.snapshot_time.size(); ++k) (void)in.snapshot_positions(k);
    });
    inputs.push_back(rep::read_run(r));
  }

  rep::PlotOptions po_;
  std::vector<std::string> prefixes;
  if (!plots.empty()) {
    po_.dir = plots;
    po_.force = vm.count("force") > 0;
    if (const char* g = std::getenv("GRANFLOW_GNUPLOT"); g && *g) po_.gnuplot = g;
    prefixes = rep::plot_prefixes(runs);
    try {
      rep::prepare_plots(po_, rep::plot_files(prefixes, runs.size() > 1));
    } catch (const rep::PlotFilesExist& e) {
      throw sim::InputError(e.what());
    }
  }

  std::vector<rep::RunReport> reports;
  std::vector<rep::RunSummary> summaries;
  for (const auto& in : inputs) {
    try {
      reports.push_back(rep::analyze_run(in, ao));
    } catch (const std::invalid_argument& e) {
      throw sim::InputError("'" + in.path + "': cannot analyse (" + e.what() + ")");
    }
    summaries.push_back(reports.back().summary);
  }
  rep::EnsembleSummary ensemble;
  const bool several = runs.size() > 1;
  if (several) ensemble = rep::analyze_ensemble(summaries);

  if (json) {
    std::fputs(rep::report_json(summaries, several ? &ensemble : nullptr).c_str(), stdout);
  } else {
    for (std::size_t i = 0; i < summaries.size(); ++i) {
      if (i) std::fputs("\n", stdout);
      std::fputs(rep::format_run(summaries[i]).c_str(), stdout);
    }
    if (several) std::fputs(("\n" + rep::format_ensemble(ensemble)).c_str(), stdout);
  }
  std::fflush(stdout);

  if (!plots.empty()) {
    const rep::PlotResult pr = rep::write_plots(po_, inputs, reports, prefixes, several ? &ensemble : nullptr);
    // With --json stdout stays pure JSON: the list goes to stderr.
    std::FILE* to = json ? stderr : stdout;
    std::fprintf(to, "%splots: %zu files in %s (each .png and .svg):\n", json ? "granflow analyze: " : "\n",
                 pr.written.size(), plots.c_str());
    std::string names;
    for (const auto& f : pr.figures) names += (names.empty() ? "  " : " ") + f;
    std::fprintf(to, "%s\n", names.c_str());
    for (const auto& s : pr.skipped) std::fprintf(to, "  skipped %s\n", s.c_str());
  }
  return 0;
}

}  // namespace granflow::cli
