#include "cli/safe_read.hpp"

#include "libsim/io/probe.hpp"

namespace granflow::cli {

sim::RunData read_run_file_safely(const std::string& path) {
  sim::probe_read(path, [&] { (void)sim::read_run_file(path); });
  return sim::read_run_file(path);
}

sim::CheckpointInfo read_checkpoint_info_safely(const std::string& path, const std::string& group) {
  sim::probe_read(path, [&] { (void)sim::read_checkpoint_info(path, group); });
  return sim::read_checkpoint_info(path, group);
}

void check_resume_frames_safely(const std::string& partial, const sim::Scene& scene, std::int64_t frames) {
  sim::probe_read(partial, [&] { sim::read_snapshot_frames(partial, scene, frames, [](const sim::SnapshotBlock&) {}); });
}

void restore_checkpoint_safely(const std::string& path, sim::Run& run, const std::string& group) {
  sim::probe_read(path, [&] { sim::restore_checkpoint(path, run, group); });  // the child's copy of run
  sim::restore_checkpoint(path, run, group);
}

}  // namespace granflow::cli
