// granflow accuracy: what accuracy costs in time, per integrator and dt.
// The study itself is studies/accuracy.cpp; this only parses and prints.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "libsim/core/errors.hpp"
#include "studies/accuracy.hpp"
#include "studies/grid.hpp"

namespace po = boost::program_options;

namespace granflow::cli {

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = std::min(s.find(',', start), s.size());
    if (comma > start) out.push_back(s.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

}  // namespace

int cmd_accuracy(const std::vector<std::string>& args) {
  po::options_description opts(
      "granflow accuracy [options]\n\nError against cost for each integrator and dt: e_n of a free pair and of a disk "
      "on a glued disk (vs analytic), one disk bouncing down the slope (vs a reference run), and the time-averaged mean "
      "E of uniform flow over seeds (vs a reference, with its noise floor and run classes); cost in wall seconds per "
      "unit simulated time and moving-particle-steps per second. docs/accuracy.md has the --full results.\n\nOptions");
  std::string integrators, dts, plots, free_flights;
  double tolerance = 0.0;
  int seeds = 0, jobs = 0;
  double t_flow = 0.0;
  std::string out_dir;
  opts.add_options()("help,h", "this help")("full", "the long study of docs/accuracy.md (15 to 20 minutes on one core)")(
      "json", "print the results as JSON instead of the table")("plots", po::value(&plots),
                                                                 "write a work-precision diagram (gnuplot) into DIR")(
      "tolerance", po::value(&tolerance),
      "report the cheapest integrator and dt meeting this relative error on every measure, and its speed-up over gear3 "
      "at dt 1e-4")("integrators", po::value(&integrators), "comma-separated (default gear3,gear6,verlet)")(
      "free-flight", po::value(&free_flights),
      "comma-separated numerics.free_flight of the points: step, jump (default step: the integrators alone; jump, the "
      "default of a run, adds what the schedule changes and saves)")(
      "dt", po::value(&dts), "time steps: a list as for the studies (default 1e-5,4e-5,1e-4,4e-4,1e-3,2e-3)")(
      "seeds", po::value(&seeds), "seeds of the flow measure (default 4; --full 8)")(
      "t-flow", po::value(&t_flow), "length of each flow run (default 100; --full 400)")(
      "jobs,j", po::value(&jobs), "worker threads of the error runs (default: every core); the timing is one thread")(
      "output,o", po::value(&out_dir), "DIR for a file per finished error run (a rerun reuses them)")(
      "quiet,q", "no progress output");
  const po::variables_map vm = parse_command_line(args, opts);
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  studies::accuracy::AccuracyConfig config = vm.count("full") ? studies::accuracy::full_config() : studies::accuracy::default_config();
  if (!integrators.empty()) config.integrators = split(integrators);
  if (!dts.empty()) config.dts = studies::parse_values(dts, "--dt");  // a dt <= 0 is refused by run_accuracy
  if (!free_flights.empty()) config.free_flights = split(free_flights);
  if (vm.count("seeds")) {
    if (seeds < 2) throw sim::InputError("--seeds: at least 2 (the noise floor needs a spread)");
    config.seeds = seeds;
  }
  if (vm.count("t-flow")) {
    if (!(t_flow > 0.0)) throw sim::InputError("--t-flow: must be positive");
    config.t_flow = t_flow;
    config.t_warm = std::min(config.t_warm, 0.1 * t_flow);
  }
  if (vm.count("tolerance")) {
    if (!(tolerance > 0.0 && tolerance < 1.0)) throw sim::InputError("--tolerance: must be in (0, 1)");
    config.tolerance = tolerance;
  }
  const bool quiet = vm.count("quiet") > 0;
  if (vm.count("jobs") && jobs < 1) throw sim::InputError("--jobs " + std::to_string(jobs) + ": must be at least 1");
  config.jobs = jobs;
  config.dir = out_dir;
  config.quiet = quiet;
  const studies::accuracy::AccuracyReport report = studies::accuracy::run_accuracy(config, [&](const std::string& s) {
    if (!quiet) std::fprintf(stderr, "granflow accuracy: %s\n", s.c_str());
  });
  if (vm.count("json")) std::cout << studies::accuracy::to_json(report).dump();
  else std::cout << studies::accuracy::format_table(report);
  if (!plots.empty()) {
    const std::string what = studies::accuracy::write_plots(report, plots);
    std::fprintf(stderr, "granflow accuracy: %s\n", what.c_str());
  }
  return 0;
}

}  // namespace granflow::cli
