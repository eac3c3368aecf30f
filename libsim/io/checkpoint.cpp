#include "libsim/io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "libsim/core/errors.hpp"
#include "libsim/core/version.hpp"
#include "libsim/forces/gravity_term.hpp"
#include "libsim/io/h5.hpp"
#include "libsim/io/run_file.hpp"

namespace granflow::sim {

namespace fs = std::filesystem;

namespace {

// Fault injection for the kill tests: GRANFLOW_FAULT_KILL_IN_CHECKPOINT=k kills
// the process with SIGKILL half-way through writing its k-th checkpoint.
bool kill_now(int& written) {
  static const char* env = std::getenv("GRANFLOW_FAULT_KILL_IN_CHECKPOINT");
  if (!env) return false;
  return ++written == std::atoi(env);
}

template <class T>
hid_t h5_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
  if constexpr (std::is_same_v<T, std::int8_t>) return H5T_NATIVE_INT8;
  if constexpr (std::is_same_v<T, std::uint32_t>) return H5T_NATIVE_UINT32;
}

// Datasets named with '/' live in groups; create those on the way.
void ensure_groups(hid_t file, const std::string& name) {
  for (std::size_t pos = name.find('/'); pos != std::string::npos; pos = name.find('/', pos + 1)) {
    const std::string g = name.substr(0, pos);
    if (!h5::exists(file, g)) h5::create_group(file, g);
  }
}

void fsync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

std::string stats_name(std::size_t k) { return std::string("term").append(std::to_string(k)); }

// The terms that keep statistics: the contact terms, numbered as before gravity
// became a term of its own (so checkpoints keep their attribute names).
std::vector<ForceTerm*> contact_terms(Run& run) {
  std::vector<ForceTerm*> out;
  for (auto& t : run.composition().terms)
    if (t.get() != run.composition().gravity) out.push_back(t.get());
  return out;
}

// The pair list's frame (its drift and the step it was set): a fixed number of
// values among the per-disk flight/ arrays; 0 for any other name.
std::size_t frame_values(const std::string& name) {
  return name == "flight/frame" ? 2 : name == "flight/frame_step" ? 1 : 0;
}

// The engine indexes the restored arrays without checks, so a damaged or crafted
// checkpoint is refused here rather than found out by a step reading past an
// array. What a checkpoint written by write_checkpoint always satisfies, by the
// names Run::checkpoint_arrays() gives them, for a scene of n disks.
void check_restored(Run& run) {
  const std::size_t n = static_cast<std::size_t>(run.scene().n);
  std::map<std::string, std::size_t> size;
  std::map<std::string, const std::vector<std::uint32_t>*> index;
  for (const auto& a : run.checkpoint_arrays()) {
    size[a.name] = std::visit([](auto* v) { return v->size(); }, a.ref);
    if (auto* const* u = std::get_if<std::vector<std::uint32_t>*>(&a.ref)) index[a.name] = *u;
  }
  auto refuse = [&](const std::string& name, const std::string& why) {
    throw InputError(name + " " + why + " (damaged checkpoint)");
  };
  auto expect = [&](const std::string& name, std::size_t want) {
    if (size.count(name) && size[name] != want)
      refuse(name, "holds " + std::to_string(size[name]) + " values where " + std::to_string(want) + " belong");
  };
  for (const auto& entry : size) {
    const std::string& name = entry.first;
    if (const std::size_t k = frame_values(name)) expect(name, k);
    else if (name.starts_with("state/") || name.starts_with("integrator/") || name.starts_with("flight/"))
      expect(name, n);
    if (name.starts_with("base/")) expect(name, 2 * n);  // two contact slots per disk
  }
  expect("pairs/x_ref", n);
  expect("pairs/y_ref", n);
  if (index.count("pairs/row_start")) {  // rows of neighbours j > i, each i's under row_start[i] .. row_start[i + 1]
    const auto& start = *index["pairs/row_start"];
    const auto& nbr = *index["pairs/neighbour"];
    const auto& owner = *index["pairs/owner"];
    expect("pairs/row_start", n + 1);
    expect("pairs/owner", nbr.size());
    expect("pairs/u_t", nbr.size());
    expect("pairs/last_touch", nbr.size());
    if (start.front() != 0 || start.back() != nbr.size()) refuse("pairs/row_start", "does not span pairs/neighbour");
    for (std::size_t i = 0; i < n; ++i) {
      if (start[i] > start[i + 1]) refuse("pairs/row_start", "decreases");
      for (std::size_t e = start[i]; e < start[i + 1]; ++e)
        if (owner[e] != i || nbr[e] <= i || nbr[e] >= n || (e > start[i] && nbr[e] <= nbr[e - 1]))
          refuse("pairs/neighbour", "lists a pair that is not one");
    }
  }
  // Values: what a running state holds (finite; x wrapped into [0, L) after
  // every step). NaN or a position far outside the box would reach the
  // engine's unchecked float-to-integer casts (RoughBase::left_of).
  for (const auto& a : run.checkpoint_arrays()) {
    if (a.name.starts_with("energy/") || a.name.starts_with("crossings/")) continue;  // records, not state
    if (auto* const* v = std::get_if<std::vector<double>*>(&a.ref))
      for (double x : **v)
        if (!std::isfinite(x)) refuse(a.name, "holds NaN or inf");
  }
  for (double x : run.state().x)
    if (!(x >= 0.0 && x < run.scene().L())) refuse("state/x", "holds a position outside [0, L)");
  const std::size_t samples = size["energy/step"], crossings = size["crossings/step"];
  expect("energy/time", samples);
  expect("energy/mean_E", samples);
  expect("energy/E_tracked", samples * run.scene().track.size());
  expect("crossings/time", crossings);
  expect("crossings/particle", crossings);
  expect("crossings/direction", crossings);
}

// The most values an array of a checkpoint of this scene can hold, checked
// before the array is resized to what the file declares; check_restored then
// requires the exact sizes.
std::uint64_t most_values(const std::string& name, const Scene& sc) {
  const RecordBounds b = record_bounds(sc);
  if (const std::size_t k = frame_values(name)) return k;
  if (name.starts_with("state/") || name.starts_with("integrator/") || name.starts_with("flight/") ||
      name == "pairs/x_ref" || name == "pairs/y_ref")
    return b.n;
  if (name.starts_with("base/")) return 2 * b.n;
  if (name == "pairs/row_start") return b.n + 1;
  if (name.starts_with("pairs/")) return b.n * (b.n - 1) / 2;  // one entry per pair at most
  if (name == "energy/E_tracked") return b.samples * b.tracked;
  if (name.starts_with("energy/")) return b.samples;
  return ~std::uint64_t{0};  // crossings: bounded by the file's size alone (dims_of)
}

// Every array and attribute of a checkpoint into `f` (a file's root, or the
// run file's final_state/engine group). kill: the fault injection's moment.
void write_engine(hid_t f, Run& run, std::int64_t frames, bool kill) {
  {
    h5::write_attr(f, "format_version", std::int64_t{kRunFileFormat});
    h5::write_attr(f, "granflow_version", std::string(kVersion));
    h5::write_attr(f, "scene_text", scene_text(run.scene()));
    h5::write_attr(f, "step", run.state().step);
    h5::write_attr(f, "frames", frames);
    const auto terms = contact_terms(run);
    for (std::size_t k = 0; k < terms.size(); ++k) {
      h5::write_attr(f, stats_name(k) + ".contacts", terms[k]->stats().contacts);
      h5::write_attr(f, stats_name(k) + ".max_overlap", terms[k]->stats().max_overlap);
      h5::write_attr(f, stats_name(k) + ".counter", terms[k]->counter());
    }
    const auto arrays = run.checkpoint_arrays();
    for (std::size_t a = 0; a < arrays.size(); ++a) {
      if (kill && a == arrays.size() / 2) {
        H5Fflush(f, H5F_SCOPE_GLOBAL);
        std::raise(SIGKILL);
      }
      ensure_groups(f, arrays[a].name);
      std::visit(
          [&](auto* v) {
            using T = typename std::remove_pointer_t<decltype(v)>::value_type;
            const hsize_t dims[1] = {static_cast<hsize_t>(v->size())};
            h5::Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
            h5::Handle d(H5Dcreate2(f, arrays[a].name.c_str(), h5_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                         H5Dclose);
            if (!d.valid()) throw std::runtime_error("checkpoint: cannot create " + arrays[a].name);
            if (!v->empty() && H5Dwrite(d, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v->data()) < 0)
              throw std::runtime_error("checkpoint: cannot write " + arrays[a].name);
          },
          arrays[a].ref);
    }
    h5::write_attr(f, "complete", std::int64_t{1});  // last: a checkpoint without it is not one
  }
}

// The checkpoint in `path` itself, or in its group `group` (non-empty).
h5::Handle open_engine(const h5::Handle& file, const std::string& path, const std::string& group) {
  if (group.empty()) return h5::open_group(file, "/");
  if (!h5::exists(file, group))
    throw InputError("'" + path + "' holds no " + group +
                     " (written by a granflow before run-file format 1.2, or not finished): it cannot be continued");
  return h5::open_group(file, group);
}

}  // namespace

void write_checkpoint(const std::string& path, Run& run, std::int64_t frames) {
  static int checkpoints_written = 0;
  const std::string tmp = path + ".tmp";
  {
    h5::Handle f = h5::create_file(tmp);
    write_engine(f, run, frames, kill_now(checkpoints_written));
  }
  fsync_path(tmp);
  fs::rename(tmp, path);  // atomic: the old checkpoint stays whole until this instant
  fsync_path(fs::path(path).parent_path().empty() ? std::string(".") : fs::path(path).parent_path().string());
}

void write_engine_group(hid_t loc, const std::string& group, Run& run, std::int64_t frames) {
  h5::Handle g = h5::create_group(loc, group);
  write_engine(g, run, frames, false);
}

CheckpointInfo read_checkpoint_info(const std::string& path, const std::string& group) {
  h5::Handle file = h5::open_file(path);
  h5::Handle f = open_engine(file, path, group);
  if (!h5::has_attr(f, "complete")) throw InputError("'" + path + "' is an incomplete checkpoint");
  try {
    if (h5::read_attr_int(f, "format_version") != kRunFileFormat)
      throw InputError("checkpoint of another granflow format (" + std::to_string(h5::read_attr_int(f, "format_version")) +
                       ")");
    CheckpointInfo info{h5::read_attr_string(f, "scene_text"), h5::read_attr_int(f, "step"), h5::read_attr_int(f, "frames")};
    if (info.step < 0 || info.frames < 0) throw InputError("negative step or frame count (damaged checkpoint)");
    Scene sc;
    try {
      sc = parse_recorded_scene(info.scene_text, "its scene_text");
    } catch (const InputError& e) {
      throw InputError(std::string("scene_text is not a valid scene (") + e.what() + ")");
    }
    const RecordBounds b = record_bounds(sc);
    if (static_cast<std::uint64_t>(info.step) > b.steps)
      throw InputError("step " + std::to_string(info.step) + " is outside the run's " + std::to_string(b.steps) +
                       " steps (damaged checkpoint)");
    if (static_cast<std::uint64_t>(info.frames) > b.frames)
      throw InputError("frames = " + std::to_string(info.frames) + " is more than the run writes (" +
                       std::to_string(b.frames) + ") (damaged checkpoint)");
    return info;
  } catch (const InputError& e) {
    throw InputError("'" + path + "': " + e.what());  // name the file, as the run-file reader does
  }
}

void restore_checkpoint(const std::string& path, Run& run, const std::string& group) {
  h5::Handle file = h5::open_file(path);
  h5::Handle f = open_engine(file, path, group);
  try {
    for (const auto& a : run.checkpoint_arrays()) {
      std::visit(
          [&](auto* v) {
            using T = typename std::remove_pointer_t<decltype(v)>::value_type;
            const auto dims = h5::dims_of(f, a.name);
            if (dims.size() != 1) throw InputError(a.name + " is not a list (damaged checkpoint)");
            if (const std::uint64_t most = most_values(a.name, run.scene()); dims[0] > most)
              throw InputError(a.name + " holds " + std::to_string(dims[0]) + " values where at most " +
                               std::to_string(most) + " belong (damaged checkpoint)");
            v->resize(dims[0]);
            h5::Handle d(H5Dopen2(f, a.name.c_str(), H5P_DEFAULT), H5Dclose);
            if (!v->empty() && H5Dread(d, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v->data()) < 0)
              throw InputError("cannot read " + a.name);
          },
          a.ref);
    }
    check_restored(run);
    run.raw_state().step = h5::read_attr_int(f, "step");
    if (run.state().step < 0 || run.state().step > run.scene().total_steps())
      throw InputError("step " + std::to_string(run.state().step) + " is outside the run (damaged checkpoint)");
    const auto terms = contact_terms(run);
    for (std::size_t k = 0; k < terms.size(); ++k) {
      ContactStats s;
      s.contacts = h5::read_attr_int(f, stats_name(k) + ".contacts");
      s.max_overlap = h5::read_attr_double(f, stats_name(k) + ".max_overlap");
      terms[k]->set_stats(s);
      terms[k]->set_counter(h5::read_attr_int(f, stats_name(k) + ".counter"));
    }
  } catch (const InputError& e) {
    throw InputError("'" + path + "': " + e.what());
  } catch (const std::runtime_error& e) {
    throw InputError("'" + path + "': damaged checkpoint (" + e.what() + ")");
  }
  run.rebind_after_restore();
}

}  // namespace granflow::sim
