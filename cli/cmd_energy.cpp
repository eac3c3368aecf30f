// granflow energy: mean E at chosen times, one column per run file.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "cli/safe_read.hpp"

namespace po = boost::program_options;

namespace granflow::cli {

int cmd_energy(const std::vector<std::string>& args) {
  po::options_description opts("granflow energy RUN.h5 [RUN.h5 ...] [options]\n\nOptions");
  std::vector<std::string> runs;
  std::string at = "1,10,100,1000,10000";
  opts.add_options()("help,h", "this help")("at", po::value(&at), "comma-separated times (default 1,10,100,1000,10000)");
  po::options_description hidden;
  hidden.add_options()("run", po::value(&runs)->composing());
  po::positional_options_description pos;
  pos.add("run", -1);
  const po::variables_map vm = parse_command_line(args, opts, hidden, pos);
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  if (runs.empty()) throw sim::InputError("no run file given");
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
  std::printf("%10s", "t");
  for (const auto& d : data) {
    const auto it = d.scene.find("scene.name");
    std::printf("  %14s", (it != d.scene.end() ? it->second : d.path).substr(0, 14).c_str());
  }
  std::printf("\n%10s", "");
  for (const auto& d : data) std::printf("  %8s %5.3f", "rho", static_cast<double>(d.n) / d.L);
  std::printf("\n");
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
  return 0;
}

}  // namespace granflow::cli
