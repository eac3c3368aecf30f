// granflow: one program, a subcommand per job. Thin: parse, call a library, print.
#include <cstdio>
#include <cstring>
#include <exception>
#include <iterator>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "libsim/core/did_you_mean.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/version.hpp"

namespace {

using granflow::cli::Command;

const Command kBefore[] = {
    {"run", "run a scene: granflow run [SCENE.ini] [--set section.key=value ...] -o RUN.h5", granflow::cli::cmd_run},
    {"bench", "engine speed in moving-particle-steps per second: granflow bench [--json]", granflow::cli::cmd_bench},
    {"energy", "mean E at chosen times for run files: granflow energy RUN.h5 ... --at 10,100", granflow::cli::cmd_energy},
    {"export", "frames for ParaView, OVITO, VMD, ASE: granflow export RUN.h5 --format xdmf|lammps-dump|extxyz -o PATH", granflow::cli::cmd_export},
    {"snapshot", "the disks at one time, to scale: granflow snapshot RUN.h5 --t T -o FILE.png|svg", granflow::cli::cmd_snapshot},
    {"movie", "the disks over time: granflow movie RUN.h5 -o FILE.gif|mp4 [--from T --to T --fps N]", granflow::cli::cmd_movie},
#ifdef GRANFLOW_WITH_ANALYZE
    {"analyze", "summarise runs: granflow analyze RUN.h5 ... [--json] [--plots DIR] [--transient T]", granflow::cli::cmd_analyze},
#endif
};
const Command kAfter[] = {
    {"keys", "every scene key with its default and meaning", granflow::cli::cmd_keys},
    {"integrators", "the integrators a scene can choose", granflow::cli::cmd_integrators},
};

// Every command in the order `granflow help` lists them: the studies' own
// table (cli/cmd_studies.cpp) between the run tools and the listings.
std::vector<Command> commands() {
  std::vector<Command> all(std::begin(kBefore), std::end(kBefore));
#ifdef GRANFLOW_WITH_STUDIES
  for (const Command& c : granflow::cli::study_commands()) all.push_back(c);
#endif
  all.insert(all.end(), std::begin(kAfter), std::end(kAfter));
  return all;
}

void usage(std::FILE* to) {
  std::fprintf(to, "granflow %s: dilute granular flow on a rough slope\n\nusage: granflow COMMAND [options]\n\n",
               granflow::kVersion);
  for (const auto& c : commands()) std::fprintf(to, "  %-14s %s\n", c.name, c.summary);
  std::fprintf(to, "  %-14s %s\n", "version", "print the version and commit");
  std::fprintf(to, "\n'granflow COMMAND --help' for a command's options.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(stdout);
    return 0;
  }
  if (name == "version" || name == "--version") {
    std::printf("granflow %s (commit %s, run-file format %d.%d)\n", granflow::kVersion, granflow::kGitCommit,
                granflow::kRunFileFormat, granflow::kRunFileMinor);
    return 0;
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  const std::vector<Command> all = commands();
  for (const auto& c : all) {
    if (name != c.name) continue;
    try {
      return c.run(args);
    } catch (const granflow::sim::InputError& e) {
      std::fprintf(stderr, "granflow %s: error: %s\n", c.name, e.what());
      return 2;
    } catch (const granflow::sim::RunFailure& e) {
      std::fprintf(stderr, "granflow %s: the run went bad: %s\n", c.name, e.what());
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "granflow %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::vector<std::string> names{"version", "help"};
  for (const auto& c : all) names.emplace_back(c.name);
  std::fprintf(stderr, "granflow: unknown command '%s'%s\n\n", name.c_str(), granflow::suggestion(name, names).c_str());
  usage(stderr);
  return 2;
}
