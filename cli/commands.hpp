#pragma once
#include <span>
#include <string>
#include <vector>

namespace granflow::cli {

// A subcommand: its name, its line in `granflow help`, and what runs it.
struct Command {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>&);
};

// Each subcommand takes its own arguments (without the subcommand name) and
// returns the process exit code: 0 ok, 1 a run that went bad, 2 bad input.
int cmd_run(const std::vector<std::string>& args);
int cmd_bench(const std::vector<std::string>& args);
int cmd_energy(const std::vector<std::string>& args);
int cmd_keys(const std::vector<std::string>& args);
int cmd_integrators(const std::vector<std::string>& args);
int cmd_export(const std::vector<std::string>& args);
int cmd_snapshot(const std::vector<std::string>& args);  // pictures: cli/cmd_picture.cpp
int cmd_movie(const std::vector<std::string>& args);
int cmd_analyze(const std::vector<std::string>& args);  // built with libanalysis (GRANFLOW_WITH_ANALYZE)

// The studies' commands, one row each (cli/cmd_studies.cpp; their logic in
// studies/; built with GRANFLOW_WITH_STUDIES): a new study adds its row there
// and nothing here or in main.cpp.
std::span<const Command> study_commands();
int cmd_accuracy(const std::vector<std::string>& args);  // cli/cmd_accuracy.cpp

}  // namespace granflow::cli
