// granflow energy: mean E at chosen times, one column per run file.
#include <boost/program_options.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "cli/run_notes.hpp"
#include "cli/safe_read.hpp"
#ifdef GRANFLOW_WITH_ANALYZE
#include "libanalysis/report/read_run.hpp"
#endif

namespace po = boost::program_options;

namespace granflow::cli {

int cmd_energy(const std::vector<std::string>& args) {
  po::options_description opts(
      "granflow energy RUN.h5 [RUN.h5 ...] [options]\n\n"
      "A failed or incomplete run (killed, or still running) is marked: a '# WARNING' line, its column's\n"
      "status FAILED or INCOMPLETE, a note on stderr, and exit 3 once the table is printed.\n\nOptions");
  std::vector<std::string> runs;
  std::string at = "1,10,100,1000,10000";
  opts.add_options()("help,h", "this help")("at", po::value(&at), "comma-separated times (default 1,10,100,1000,10000)");
  if (!parse_runs_command(args, opts, runs)) return 0;
  std::vector<double> times;
  for (std::size_t start = 0; start <= at.size();) {
    const std::size_t comma = std::min(at.find(',', start), at.size());
    const std::string item = at.substr(start, comma - start);
    std::size_t used = 0;
    double t = 0;
    try {
      t = std::stod(item, &used);
    } catch (...) {
      used = 0;
    }
    if (used != item.size() || item.empty() || !std::isfinite(t)) throw sim::InputError("--at: '" + item + "' is not a time");
    times.push_back(t);
    start = comma + 1;
  }
  std::vector<sim::RunData> data;
  for (const auto& r : runs) data.push_back(read_run_file_safely(r));
  // A failed or unfinished run is shown, never silently tabulated as a good one.
  std::vector<std::string> warnings;
  bool any_bad = false;
  for (const auto& d : data) {
    const bool good = d.completed || d.end.rfind("stopped", 0) == 0;
    any_bad = any_bad || !good;
    if (!good) note_run_state(stderr, "energy", d.path, d.end);
#ifdef GRANFLOW_WITH_ANALYZE
    analysis::report::check_run_geometry(d);
    for (const std::string& f : analysis::report::run_flags(d)) warnings.push_back(d.path + ": " + f);
#else
    if (!d.completed && d.end.rfind("stopped", 0) != 0)
      warnings.push_back(d.path + ": " + (d.end == "failed" ? "FAILED RUN" : "INCOMPLETE RUN (" + d.end + ")"));
#endif
    if (!std::is_sorted(d.energy_time.begin(), d.energy_time.end()))
      throw sim::InputError("'" + d.path + "': energy times are not increasing (damaged run file)");
  }
  for (const std::string& w : warnings) std::printf("# WARNING %s\n", w.c_str());
  std::printf("%10s", "t");
  for (const auto& d : data) {
    const auto it = d.scene.find("scene.name");
    std::printf("  %14s", (it != d.scene.end() ? it->second : d.path).substr(0, 14).c_str());
  }
  std::printf("\n%10s", "");
  for (const auto& d : data) std::printf("  %8s %5.3f", "rho", static_cast<double>(d.n) / d.L);
  std::printf("\n");
  if (any_bad) {  // the mark sits in the table itself, so a copied column keeps it
    std::printf("%10s", "status");
    for (const auto& d : data)
      std::printf("  %14s", d.completed || d.end.rfind("stopped", 0) == 0 ? "ok" : d.end == "failed" ? "FAILED" : "INCOMPLETE");
    std::printf("\n");
  }
  for (double t : times) {
    std::printf("%10g", t);
    for (const auto& d : data) {
      // The sample at the last recorded time <= t (series are sampled at energy_every).
      std::size_t k = 0;
      while (k + 1 < d.energy_time.size() && d.energy_time[k + 1] <= t + 1e-9) ++k;
      if (d.energy_time.empty() || d.energy_time[k] > t + 1e-9 || (k + 1 == d.energy_time.size() && t > d.energy_time[k] + 1e-9))
        std::printf("  %14s", "-");
      else
        std::printf("  %14.4g", d.mean_E[k]);
    }
    std::printf("\n");
  }
  return any_bad ? 3 : 0;
}

}  // namespace granflow::cli
