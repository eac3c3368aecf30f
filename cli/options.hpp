#pragma once
// Command-line parsing shared by the subcommands: Boost.Program_options with
// its errors turned into InputError (exit 2) naming the bad option.
#include <boost/program_options.hpp>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "libsim/core/errors.hpp"

namespace granflow::cli {

inline boost::program_options::variables_map parse_command_line(
    const std::vector<std::string>& args, const boost::program_options::options_description& visible,
    const boost::program_options::options_description& hidden = {},
    const boost::program_options::positional_options_description& positional = {}) {
  namespace po = boost::program_options;
  po::options_description all;
  all.add(visible).add(hidden);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(all).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw sim::InputError(e.what());
  }
  return vm;
}

// A subcommand whose one positional argument is a run file (export, snapshot,
// movie): parses into `run_path`; on --help prints `visible` and returns
// nullopt (the command then returns 0).
inline std::optional<boost::program_options::variables_map> parse_run_command(
    const std::vector<std::string>& args, const boost::program_options::options_description& visible,
    std::string& run_path) {
  namespace po = boost::program_options;
  po::options_description hidden;
  hidden.add_options()("run", po::value(&run_path));
  po::positional_options_description pos;
  pos.add("run", 1);
  po::variables_map vm = parse_command_line(args, visible, hidden, pos);
  if (vm.count("help")) {
    std::cout << visible;
    return std::nullopt;
  }
  return vm;
}

// A subcommand reading one or more run files (analyze, energy): collects them
// into `runs`; on --help prints `visible` and then `help_tail` and returns
// nullopt (the command then returns 0). Without a run file it refuses.
inline std::optional<boost::program_options::variables_map> parse_runs_command(
    const std::vector<std::string>& args, const boost::program_options::options_description& visible,
    std::vector<std::string>& runs, const char* help_tail = "") {
  namespace po = boost::program_options;
  po::options_description hidden;
  hidden.add_options()("run", po::value(&runs)->composing());
  po::positional_options_description pos;
  pos.add("run", -1);
  po::variables_map vm = parse_command_line(args, visible, hidden, pos);
  if (vm.count("help")) {
    std::cout << visible << help_tail;
    return std::nullopt;
  }
  if (runs.empty()) throw sim::InputError("no run file given");
  return vm;
}

}  // namespace granflow::cli
