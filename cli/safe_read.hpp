#pragma once
// The programs' readers of files they were handed: each first reads the file
// in a forked child (sim::probe_read), so that a file that crashes HDF5 itself
// or makes it hang or grow is refused with a message instead of ending
// granflow (`granflow analyze` does the same around its own reader).
#include <string>

#include "libsim/io/checkpoint.hpp"
#include "libsim/io/run_file.hpp"

namespace granflow::cli {

sim::RunData read_run_file_safely(const std::string& path);
// `group`: as sim::read_checkpoint_info (empty: the checkpoint file itself).
sim::CheckpointInfo read_checkpoint_info_safely(const std::string& path, const std::string& group = {});
// The killed run's snapshot frames that --resume copies (sim::read_snapshot_frames).
void check_resume_frames_safely(const std::string& partial, const sim::Scene& scene, std::int64_t frames);
void restore_checkpoint_safely(const std::string& path, sim::Run& run, const std::string& group = {});

}  // namespace granflow::cli
