#pragma once
#include <string>
#include <vector>

namespace granflow::cli {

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

// The studies (cli/cmd_studies.cpp and cli/cmd_accuracy.cpp, logic in studies/; built with GRANFLOW_WITH_STUDIES).
int cmd_accuracy(const std::vector<std::string>& args);
int cmd_restitution(const std::vector<std::string>& args);
int cmd_regimes(const std::vector<std::string>& args);
int cmd_phase_diagram(const std::vector<std::string>& args);
int cmd_scaling_study(const std::vector<std::string>& args);

}  // namespace granflow::cli
