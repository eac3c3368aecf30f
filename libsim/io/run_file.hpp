#pragma once
// The run file (HDF5; layout in docs/run-file.md). The writer works on
// RUN.h5.partial and renames it over RUN.h5 only at the end, so an existing
// result is replaced atomically and only when asked (--force).
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "libsim/io/h5.hpp"
#include "libsim/observe/images.hpp"
#include "libsim/observe/thermo.hpp"
#include "libsim/run/run.hpp"

namespace granflow::sim {

struct CheckpointInfo;

// Writes the run file as the run goes. The file is open only while it is
// being written: at every checkpoint (and when the snapshots held in memory
// pass 64 MiB) it is opened in SWMR mode, appended to, flushed and closed. So
// between checkpoints `granflow analyze`, h5py and h5dump read it while the
// run goes on; a kill during a flush leaves it consistent (SWMR orders its
// writes) but flagged, which granflow's reader opens in SWMR-read mode and
// `h5clear -s` clears for other tools. Each checkpoint then writes RUN.h5.ckpt
// (io/checkpoint.hpp), which counts only what the run file already holds.
class RunFileWriter final : public RunSink {
 public:
  // A new run. Refuses (InputError) to touch an existing `path` or its
  // .partial unless `force`.
  RunFileWriter(std::string path, Run& run, bool force);
  // Resuming a killed run: `run` was restored from RUN.h5.ckpt; the snapshot
  // frames the checkpoint counted are copied from the old RUN.h5.partial into a
  // fresh one, the series are rewritten from the restored run, and the run goes on.
  // `source`: where those frames are (empty: the old RUN.h5.partial; a
  // finished RUN.h5 when it is being extended).
  RunFileWriter(std::string path, Run& run, const CheckpointInfo& from, const std::string& source = {});
  ~RunFileWriter() override;
  void snapshot(const State& s, double time) override;
  void checkpoint() override;
  // A thermo row (scene output.thermo_every): kept for thermo/, and shown to `on_thermo` if set.
  void sample(const State& s, double time) override;
  std::function<void(const ThermoRow&)> on_thermo;
  // Writes the final state and the run's status, and moves the file into place.
  void finish(double wall_seconds);
  const std::string& path() const { return path_; }
  std::int64_t frames() const { return frames_; }
  static std::string partial_path(const std::string& path) { return path + ".partial"; }
  static std::string checkpoint_path(const std::string& path) { return path + ".ckpt"; }

 private:
  void create_layout(const std::string& file);
  void flush(const std::string& file);
  std::string path_, partial_;
  Run& run_;
  std::size_t energy_written_ = 0, crossings_written_ = 0;
  std::int64_t frames_ = 0;  // frames written to the file plus those pending
  // Snapshots not yet in the file.
  std::vector<std::int64_t> pending_step_;
  std::vector<double> pending_time_, pending_position_, pending_velocity_, pending_omega_, pending_angle_;
  std::vector<std::int32_t> pending_image_;
  ThermoSeries pending_thermo_;
  void take_thermo_rows(const std::string& source);
  ImageCounter images_;
  bool finished_ = false;
};

// What a reader gets back: plain arrays (libanalysis takes these).
struct RunData {
  std::string path;
  std::int64_t format_version = 0;
  std::map<std::string, std::string> scene;  // every scene key, "section.key" -> value text
  std::string scene_text;
  bool completed = false;
  std::string end;  // completed | stopped: ... | failed | running
  std::string failure;
  double L = 0.0, dt = 0.0;
  std::int64_t n = 0;
  // Energy series.
  std::vector<std::int64_t> energy_step;
  std::vector<double> energy_time, mean_E;
  std::vector<std::int64_t> tracked;
  std::vector<double> E_tracked;  // row-major [samples][tracked]
  // Crossings of x_f.
  double flux_x = 0.0;
  std::vector<std::int64_t> crossing_step, crossing_particle, crossing_direction;
  std::vector<double> crossing_time;
  // Snapshot index (frames are read on demand with read_snapshot).
  std::vector<std::int64_t> snapshot_step;
  std::vector<double> snapshot_time;
  // Final state (empty if the run was killed before writing it).
  std::vector<double> final_x, final_y, final_vx, final_vy, final_omega;
};

// The most a run of `sc` writes: n disks, its steps, energy samples and
// snapshot frames, tracked particles. Readers check every size a file declares
// against these before they allocate for it (a scene's own checks bound n and
// the step count).
struct RecordBounds {
  std::uint64_t n, steps, samples, frames;
  std::size_t tracked;
};
RecordBounds record_bounds(const Scene& sc);

// Reads a finished run file, a .partial of a running or killed run (opened in
// SWMR-read mode), or throws InputError with a clear message for a file that is not a granflow
// run file, is truncated, lacks a group, or has another format version.
RunData read_run_file(const std::string& path);
// Snapshot frames [0, frames) of every group a run of `sc` writes, read from
// `path` at most 256 frames at a time, each shape checked against the scene
// first: what --resume copies from a killed run's file (and what its probe
// reads in a child first). `take` sees each block; steps and times hold the
// group's first `frames` entries.
struct SnapshotBlock {
  std::string group;  // position | image | velocity | angle | angular_velocity
  hid_t type;         // of the values: H5T_NATIVE_DOUBLE, or H5T_NATIVE_INT32 for image
  std::vector<std::int64_t> steps;
  std::vector<double> times;
  hsize_t first = 0, count = 0;
  std::vector<unsigned char> values;  // frames [first, first + count), raw values of `type`
};
void read_snapshot_frames(const std::string& path, const Scene& sc, std::int64_t frames,
                          const std::function<void(const SnapshotBlock&)>& take);
// Positions (x, y interleaved, n pairs) of snapshot frame k.
std::vector<double> read_snapshot_positions(const std::string& path, std::size_t frame);

}  // namespace granflow::sim
