#pragma once
// Checkpoints: the full state of a run (every array Run::checkpoint_arrays()
// names, the step, the force terms' stats and counters) in an HDF5 file of its
// own. Written to PATH.tmp, flushed to disk and renamed over PATH, so a kill at
// any instant leaves the previous checkpoint whole.
#include <cstdint>
#include <string>

#include <hdf5.h>

#include "libsim/run/run.hpp"

namespace granflow::sim {

struct CheckpointInfo {
  std::string scene_text;
  std::int64_t step = 0;
  std::int64_t frames = 0;  // snapshot frames the run file held at the checkpoint
};

void write_checkpoint(const std::string& path, Run& run, std::int64_t frames);
// The same content as a group of an open file: a finished run file keeps its
// end state so (final_state/engine), which lets it be extended bit for bit.
void write_engine_group(hid_t loc, const std::string& group, Run& run, std::int64_t frames);
// `group` empty: the checkpoint file itself; else that group of the file.
CheckpointInfo read_checkpoint_info(const std::string& path, const std::string& group = {});
// Fills `run` (built from the checkpoint's own scene, or one that differs
// only in t_end) with the saved state.
void restore_checkpoint(const std::string& path, Run& run, const std::string& group = {});

}  // namespace granflow::sim
