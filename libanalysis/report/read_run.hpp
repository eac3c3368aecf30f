#pragma once
// The one reader module of the report: a granflow run file (HDF5, read by
// libsim's reader) turned into a RunInput.

#include <string>
#include <vector>

#include "libanalysis/report/run_input.hpp"

namespace granflow::sim {
struct RunData;
}

namespace granflow::analysis::report {

/// Throws sim::InputError when L is not (1 + 2 epsilon) n_s (both in the
/// scene): the file does not describe the geometry it claims.
void check_run_geometry(const sim::RunData& d);

/// Why a run is not a good, finished one (failed; running or killed): one
/// line each, empty for a completed run or one that stopped on its own
/// stop criterion. Every output of such a run shows them.
[[nodiscard]] std::vector<std::string> run_flags(const sim::RunData& d);

/// Throws sim::InputError naming the file for a file that is not a granflow
/// run file or is damaged (the message of sim::read_run_file); the snapshot
/// loader throws the same for a frame that cannot be read.
[[nodiscard]] RunInput read_run(const std::string& path);

/// The same from data already read (d.path names it in messages): every
/// check of read_run but the file's own integrity.
[[nodiscard]] RunInput run_input(sim::RunData d);

}  // namespace granflow::analysis::report
