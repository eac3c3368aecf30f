// Fuzz target: bytes -> a file -> the readers of what `granflow run` writes:
// read_run_file (granflow energy, analyze, --resume of a killed run),
// read_snapshot_positions, read_snapshot_frames (what --resume copies),
// FrameReader (export, snapshot, movie), and the checkpoint path of --resume
// (read_checkpoint_info, parse_scene_text of its scene, restore_checkpoint, a
// step). HDF5 itself is not instrumented: what is fuzzed is what granflow does
// with whatever HDF5 hands back.
//
// Findings: a crash, a hang, a sanitizer report, an exception other than
// InputError (or RunFailure from the step: a restored state that goes bad is
// refused the way `granflow run` refuses it), an InputError of read_run_file
// that does not name the file (docs/run-file.md promises it), and an HDF5
// object left open (a leak, and the next open of the same path would see the
// old file).
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <variant>

#include "libsim/core/errors.hpp"
#include "libsim/io/checkpoint.hpp"
#include "libsim/io/frames.hpp"
#include "libsim/io/h5.hpp"
#include "libsim/io/run_file.hpp"
#include "libsim/run/run.hpp"
#include "libsim/scene/scene.hpp"

namespace sim = granflow::sim;

namespace {

[[noreturn]] void finding(const std::string& what) { throw std::logic_error("fuzz_run_file: " + what); }

// One scratch file per process, rewritten for every input, removed at exit.
const std::string& scratch_path() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() /
                           ("granflow-fuzz-" + std::to_string(::getpid()) + ".h5")).string();
    sim::h5::silence_errors();
    return p;
  }();
  static const bool registered = [] { return std::atexit([] { std::remove(scratch_path().c_str()); }) == 0; }();
  (void)registered;
  return path;
}

void write_bytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write the scratch file " + path);
  if (size > 0 && std::fwrite(data, 1, size, f) != size) {
    std::fclose(f);
    throw std::runtime_error("cannot write the scratch file " + path);
  }
  std::fclose(f);
}

void expect_names_file(const sim::InputError& e, const std::string& path, const char* reader) {
  if (std::string(e.what()).find(path) == std::string::npos)
    finding(std::string(reader) + ": the message does not name the file: " + e.what());
}

void expect_no_open_objects(const char* after) {
  const ssize_t open = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (open != 0) finding("HDF5 objects left open after " + std::string(after) + ": " + std::to_string(open));
}

void try_run_file(const std::string& path) {
  sim::RunData d;
  try {
    d = sim::read_run_file(path);
  } catch (const sim::InputError& e) {
    expect_names_file(e, path, "read_run_file");
    return;
  }
  if (!d.snapshot_step.empty()) {
    for (std::size_t frame : {d.snapshot_step.size() - 1, d.snapshot_step.size()}) {  // the last, one past it
      try {
        (void)sim::read_snapshot_positions(path, frame);
      } catch (const sim::InputError& e) {
        expect_names_file(e, path, "read_snapshot_positions");
      }
    }
  }
  // The exports, pictures and movies read frames through FrameReader.
  try {
    const sim::FrameReader frames(path);
    if (frames.frames() > 0) {
      (void)frames.frame(0);
      (void)frames.frame(frames.frames() - 1);
    }
  } catch (const sim::InputError& e) {
    expect_names_file(e, path, "FrameReader");
  }
  // --resume of a killed run before its first checkpoint starts over from this;
  // after one, it copies the frames the checkpoint counts.
  try {
    const sim::Scene sc = sim::parse_scene_text(d.scene_text, "'" + path + "'");
    try {
      sim::read_snapshot_frames(path, sc, static_cast<std::int64_t>(d.snapshot_step.size()), [](const sim::SnapshotBlock&) {});
    } catch (const sim::InputError& e) {
      expect_names_file(e, path, "read_snapshot_frames");
    }
  } catch (const sim::InputError&) {
  }
}

void try_checkpoint(const std::string& path) {
  sim::CheckpointInfo info;
  try {
    info = sim::read_checkpoint_info(path);
  } catch (const sim::InputError&) {
    return;
  }
  sim::Scene scene;
  try {
    scene = sim::parse_scene_text(info.scene_text, "the checkpoint");
  } catch (const sim::InputError&) {
    return;
  }
  if (scene.n > 64) return;  // a big scene is only slower to build, not different
  try {
    sim::Run run(scene);
    sim::restore_checkpoint(path, run);
    // A step, unless a restored value is far beyond anything a run reaches:
    // from there one step carries x past the range of the engine's unchecked
    // float-to-int64 cast in RoughBase::left_of (UB; reported, not ours to fix),
    // and every run would stop on that one known finding.
    for (const auto& a : run.checkpoint_arrays())
      if (auto* const* v = std::get_if<std::vector<double>*>(&a.ref))
        if (a.name.starts_with("state/") || a.name.starts_with("integrator/"))
          for (double x : **v)
            if (!(std::fabs(x) < 1e6)) return;
    run.advance(1);
  } catch (const sim::InputError&) {
  } catch (const sim::RunFailure&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch_path();
  write_bytes(path, data, size);
  try_run_file(path);
  expect_no_open_objects("read_run_file");
  try_checkpoint(path);
  expect_no_open_objects("the checkpoint readers");
  return 0;
}
