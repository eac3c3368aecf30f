#include "libsim/io/run_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "libsim/core/errors.hpp"
#include "libsim/core/units.hpp"
#include "libsim/core/version.hpp"
#include "libsim/io/checkpoint.hpp"
#include "libsim/io/h5_rows.hpp"
#include "libsim/scene/initial.hpp"

namespace granflow::sim {

namespace fs = std::filesystem;

namespace {

constexpr hsize_t kChunk = 1024;

// Scene values typed as a reader expects them: whole numbers as integers,
// other numbers as doubles, the rest as text.
void write_typed_attr(hid_t obj, const std::string& name, const std::string& text) {
  std::int64_t i = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  if (auto r = std::from_chars(b, e, i); r.ec == std::errc() && r.ptr == e && !text.empty()) {
    h5::write_attr(obj, name, i);
    return;
  }
  double d = 0.0;
  if (auto r = std::from_chars(b, e, d); r.ec == std::errc() && r.ptr == e && !text.empty()) {
    h5::write_attr(obj, name, d);
    return;
  }
  h5::write_attr(obj, name, text);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// Units of the datasets, in H5MD's notation (space-separated factors with
// exponents) over the run's unit system d, m, tau (root attribute `units`).
constexpr const char* kUnitTime = "tau";
constexpr const char* kUnitLength = "d";
constexpr const char* kUnitVelocity = "d tau-1";
constexpr const char* kUnitAngle = "rad";
constexpr const char* kUnitAngularVelocity = "rad tau-1";
constexpr const char* kUnitEnergy = "m d+2 tau-2";

void set_unit(hid_t loc, const std::string& dataset, const char* unit) {
  h5::Handle d(H5Dopen2(loc, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) throw std::runtime_error("HDF5: cannot open dataset " + dataset + " to set its unit");
  h5::write_attr(d, "unit", std::string(unit));
}

// An H5MD time-dependent element: step, time and value [F, n(, dim)].
void time_series_group(hid_t particles, const char* name, std::size_t n, std::size_t dim, hid_t type,
                       const char* unit) {
  h5::Handle g = h5::create_group(particles, name);
  h5::Appendable(g, "step", H5T_NATIVE_INT64, {}, 64);
  h5::Appendable(g, "time", H5T_NATIVE_DOUBLE, {}, 64);
  std::vector<hsize_t> row{static_cast<hsize_t>(n)};
  if (dim > 1) row.push_back(dim);
  h5::Appendable(g, "value", type, row, 1);
  set_unit(g, "time", kUnitTime);
  if (unit) set_unit(g, "value", unit);
}

void write_int32_dataset(hid_t loc, const std::string& name, const std::vector<std::int32_t>& v) {
  const hsize_t dims[1] = {static_cast<hsize_t>(v.size())};
  h5::Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  h5::Handle d(H5Dcreate2(loc, name.c_str(), H5T_NATIVE_INT32, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!space.valid() || !d.valid() || (!v.empty() && H5Dwrite(d, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0))
    throw std::runtime_error("HDF5: cannot write dataset " + name);
}

// The H5MD box of a particles group: x periodic with edge L, y open.
void write_box(hid_t particles, double L) {
  h5::Handle box = h5::create_group(particles, "box");
  h5::write_attr(box, "dimension", std::int64_t{2});
  h5::write_attr(box, "boundary", std::vector<std::string>{"periodic", "none"});
  h5::write_dataset(box, "edges", std::vector<double>{L, 0.0});  // y is open: its edge is unused
  set_unit(box, "edges", kUnitLength);
}

// Frames hold only moving disks; a viewer also needs the glued ones, which
// never move, so they are stored once (H5MD's time-independent elements).
void write_base_group(hid_t particles, const Scene& sc) {
  h5::Handle base = h5::create_group(particles, "base");
  write_box(base, sc.L());
  const RoughBase b = sc.base();
  std::vector<double> xy;
  for (int k = 0; k < b.n_s; ++k) {
    xy.push_back(k * b.spacing());
    xy.push_back(0.0);
  }
  h5::write_dataset(base, "position", xy, {static_cast<hsize_t>(b.n_s), 2});
  h5::write_dataset(base, "radius", std::vector<double>(static_cast<std::size_t>(b.n_s), kRadius));
  set_unit(base, "position", kUnitLength);
  set_unit(base, "radius", kUnitLength);
}

constexpr std::size_t kPendingLimit = 64u << 20;  // bytes of snapshots held before an early flush

}  // namespace

RunFileWriter::RunFileWriter(std::string path, Run& run, bool force)
    : path_(std::move(path)), partial_(partial_path(path_)), run_(run) {
  if (!force && fs::exists(path_))
    throw InputError("'" + path_ + "' exists; granflow never overwrites a result unless asked (--force)");
  if (!force && fs::exists(partial_))
    throw InputError("'" + partial_ + "' exists (a run in progress, or a killed one: granflow run --resume " + path_ +
                     "); remove it or pass --force");
  fs::remove(checkpoint_path(path_));  // a stale checkpoint must never be resumed into this new run
  images_ = ImageCounter(run.state().x, run.scene().flux_plane());
  // Laid out under another name and renamed: a .partial is never half a header.
  create_layout(partial_ + ".new");
  fs::rename(partial_ + ".new", partial_);
}

RunFileWriter::RunFileWriter(std::string path, Run& run, const CheckpointInfo& from, const std::string& source)
    : path_(std::move(path)), partial_(partial_path(path_)), run_(run) {
  const std::string& frames_from = source.empty() ? partial_ : source;
  const std::string fresh = partial_ + ".resume";
  {
    State start;  // the image counts start from the scene's own initial condition
    place_initial(run.scene(), start);
    images_ = ImageCounter(start.x, run.scene().flux_plane());
  }
  create_layout(fresh);
  // Snapshot frames up to the checkpoint, from the killed run's file, a block at a time.
  if (from.frames > 0) {
    h5::Handle out = h5::open_file_rw(fresh);
    read_snapshot_frames(frames_from, run.scene(), from.frames, [&](const SnapshotBlock& b) {
      h5::Handle dst = h5::open_group(out, "particles/all/" + b.group);
      if (b.first == 0) {
        h5::Appendable(dst, "step", H5T_NATIVE_INT64).append(b.steps.data(), b.steps.size());
        h5::Appendable(dst, "time", H5T_NATIVE_DOUBLE).append(b.times.data(), b.times.size());
      }
      h5::Appendable(dst, "value", b.type).append(b.values.data(), b.count);
    });
  }
  frames_ = from.frames;
  if (run.scene().thermo_every > 0) take_thermo_rows(frames_from);
  flush(fresh);  // the restored series, all of them
  fs::rename(fresh, partial_);
}

namespace {

constexpr const char* kThermoDoubles[] = {"time", "mean_E", "mean_vx", "mean_vy", "T_gran"};

std::vector<double>* thermo_column(ThermoSeries& t, std::string_view name) {
  if (name == "time") return &t.time;
  if (name == "mean_E") return &t.mean_E;
  if (name == "mean_vx") return &t.mean_vx;
  if (name == "mean_vy") return &t.mean_vy;
  return &t.T_gran;
}

// Every series in the file (mean E, tracked E, crossings) keeps its own step
// and time columns; its new rows, m from row a on, go into both at once so the
// two stay the same length.
void append_step_time(hid_t g, const std::vector<std::int64_t>& step, const std::vector<double>& time, std::size_t a,
                      std::size_t m) {
  h5::Appendable(g, "step", H5T_NATIVE_INT64).append(step.data() + a, m);
  h5::Appendable(g, "time", H5T_NATIVE_DOUBLE).append(time.data() + a, m);
}

}  // namespace

// The rows of the run being continued up to the step it continues from:
// a function of the state, they are what this run would have written.
void RunFileWriter::take_thermo_rows(const std::string& source) {
  const Scene& sc = run_.scene();
  const auto most = static_cast<hsize_t>(sc.total_steps() / sc.every_steps(sc.thermo_every) + 1);
  h5::Handle f = h5::open_file(source);
  try {
    if (!h5::exists(f, "thermo")) throw InputError("has no thermo/ group though its scene sets output.thermo_every");
    h5::Handle g = h5::open_group(f, "thermo");
    ThermoSeries t;
    t.step = h5::read_ints(g, "step", {{}, most});
    t.contacts = h5::read_ints(g, "contacts", {{}, most});
    for (const char* name : kThermoDoubles) *thermo_column(t, name) = h5::read_doubles(g, name, {{}, most});
    std::size_t keep = 0;
    while (keep < t.step.size() && t.step[keep] <= run_.state().step) ++keep;
    for (const char* name : kThermoDoubles)
      if (thermo_column(t, name)->size() < keep) throw InputError(std::string("thermo/") + name + " is shorter than thermo/step");
    if (t.contacts.size() < keep) throw InputError("thermo/contacts is shorter than thermo/step");
    for (std::size_t i = 0; i < keep; ++i)
      pending_thermo_.push({t.step[i], t.time[i], t.mean_E[i], t.mean_vx[i], t.mean_vy[i], t.T_gran[i], t.contacts[i]});
  } catch (const InputError& e) {
    throw InputError("'" + source + "': " + e.what());
  }
}

void RunFileWriter::sample(const State& s, double time) {
  const ThermoRow row = thermo_row(run_.scene(), s, time);
  pending_thermo_.push(row);
  if (on_thermo) on_thermo(row);
}

void RunFileWriter::create_layout(const std::string& file) {
  const Scene& sc = run_.scene();
  const std::size_t n = run_.state().size();
  h5::Handle f = h5::create_file(file, /*swmr_format=*/true);

  // Root: provenance, units, every scene key.
  h5::write_attr(f, "format_version", std::int64_t{kRunFileFormat});
  h5::write_attr(f, "format_minor", std::int64_t{kRunFileMinor});
  h5::write_attr(f, "granflow_version", std::string(kVersion));
  h5::write_attr(f, "git_commit", std::string(kGitCommit));
  h5::write_attr(f, "units", std::string(kUnitsNote));
  h5::write_attr(f, "created", utc_now());  // differs between identical runs: an attribute, never a dataset
  h5::write_attr(f, "scene_text", scene_text(sc));
  h5::write_attr(f, "composition", run_.description());
  for (const auto& k : keywords()) write_typed_attr(f, std::string(k.section) + "." + std::string(k.key), k.get(sc));
  h5::write_attr(f, "L", sc.L());
  h5::write_attr(f, "rho", sc.rho());
  h5::write_attr(f, "completed", std::int64_t{0});
  h5::write_attr(f, "end", std::string("running"));

  // H5MD header, so H5MD readers open the particles group.
  {
    h5::Handle g = h5::create_group(f, "h5md");
    h5::write_attr(g, "version", std::vector<std::int64_t>{1, 1});
    h5::Handle author = h5::create_group(g, "author");
    h5::write_attr(author, "name", std::string("granflow"));
    h5::Handle creator = h5::create_group(g, "creator");
    h5::write_attr(creator, "name", std::string("granflow"));
    h5::write_attr(creator, "version", std::string(kVersion));
  }
  {
    h5::Handle particles = h5::create_group(f, "particles");
    h5::Handle all = h5::create_group(particles, "all");
    write_box(all, sc.L());
    time_series_group(all, "position", n, 2, H5T_NATIVE_DOUBLE, kUnitLength);
    time_series_group(all, "image", n, 2, H5T_NATIVE_INT32, nullptr);
    time_series_group(all, "velocity", n, 2, H5T_NATIVE_DOUBLE, kUnitVelocity);
    if (run_.state().has_spin()) {
      time_series_group(all, "angle", n, 1, H5T_NATIVE_DOUBLE, kUnitAngle);
      time_series_group(all, "angular_velocity", n, 1, H5T_NATIVE_DOUBLE, kUnitAngularVelocity);
    }
    h5::write_dataset(all, "radius", std::vector<double>(n, kRadius));
    set_unit(all, "radius", kUnitLength);
    if (sc.effects.base) write_base_group(particles, sc);
  }
  {
    h5::Handle obs = h5::create_group(f, "observables");
    h5::Handle e = h5::create_group(obs, "mean_E");
    h5::Appendable(e, "step", H5T_NATIVE_INT64, {}, kChunk);
    h5::Appendable(e, "time", H5T_NATIVE_DOUBLE, {}, kChunk);
    h5::Appendable(e, "value", H5T_NATIVE_DOUBLE, {}, kChunk);
    set_unit(e, "time", kUnitTime);
    set_unit(e, "value", kUnitEnergy);
    h5::Handle t = h5::create_group(obs, "E_tracked");
    h5::write_attr(t, "particles", sc.track);
    h5::Appendable(t, "step", H5T_NATIVE_INT64, {}, kChunk);
    h5::Appendable(t, "time", H5T_NATIVE_DOUBLE, {}, kChunk);
    h5::Appendable(t, "value", H5T_NATIVE_DOUBLE, {static_cast<hsize_t>(sc.track.size())}, kChunk);
    set_unit(t, "time", kUnitTime);
    set_unit(t, "value", kUnitEnergy);
  }
  if (sc.thermo_every > 0) {  // 1.2
    h5::Handle t = h5::create_group(f, "thermo");
    h5::write_attr(t, "every", sc.thermo_every);
    h5::Appendable(t, "step", H5T_NATIVE_INT64, {}, kChunk);
    for (const char* name : kThermoDoubles) h5::Appendable(t, name, H5T_NATIVE_DOUBLE, {}, kChunk);
    h5::Appendable(t, "contacts", H5T_NATIVE_INT64, {}, kChunk);
    set_unit(t, "time", kUnitTime);
    set_unit(t, "mean_E", kUnitEnergy);
    set_unit(t, "mean_vx", kUnitVelocity);
    set_unit(t, "mean_vy", kUnitVelocity);
    set_unit(t, "T_gran", kUnitEnergy);
  }
  {
    h5::Handle c = h5::create_group(f, "crossings");
    h5::write_attr(c, "x_f", sc.flux_plane());
    h5::write_attr(c, "direction_meaning", std::string("+1 down the slope (increasing x), -1 up"));
    h5::Appendable(c, "step", H5T_NATIVE_INT64, {}, kChunk);
    h5::Appendable(c, "time", H5T_NATIVE_DOUBLE, {}, kChunk);
    h5::Appendable(c, "particle", H5T_NATIVE_INT32, {}, kChunk);
    h5::Appendable(c, "direction", H5T_NATIVE_INT8, {}, kChunk);
    set_unit(c, "time", kUnitTime);
  }
}

RunFileWriter::~RunFileWriter() {
  // An exception left the run unfinished: keep what it had, readable, as .partial.
  if (!finished_) {
    try {
      flush(partial_);
    } catch (...) {
    }
  }
}

void RunFileWriter::snapshot(const State& s, double time) {
  const std::size_t n = s.size();
  images_.update(run_.crossings());
  pending_step_.push_back(s.step);
  pending_time_.push_back(time);
  for (std::size_t i = 0; i < n; ++i) {
    pending_position_.push_back(s.x[i]);
    pending_position_.push_back(s.y[i]);
    pending_image_.push_back(images_.image(i, s.x[i]));
    pending_image_.push_back(0);  // y is not periodic
    pending_velocity_.push_back(s.vx[i]);
    pending_velocity_.push_back(s.vy[i]);
  }
  if (s.has_spin()) {
    pending_angle_.insert(pending_angle_.end(), s.phi.begin(), s.phi.end());
    pending_omega_.insert(pending_omega_.end(), s.omega.begin(), s.omega.end());
  }
  ++frames_;
  const std::size_t bytes = 8 * (pending_position_.size() + pending_velocity_.size() + pending_omega_.size() +
                                 pending_angle_.size()) +
                            4 * pending_image_.size();
  if (bytes > kPendingLimit) flush(partial_);
}

void RunFileWriter::flush(const std::string& file) {
  h5::Handle f = h5::open_file_rw(file);
  h5::start_swmr_write(f);  // from here on a kill leaves the file consistent
  const EnergySeries& e = run_.energy();
  const std::size_t k = e.tracked.size();
  if (e.size() > energy_written_) {
    const std::size_t a = energy_written_, m = e.size() - a;
    h5::Handle g = h5::open_group(f, "observables/mean_E");
    append_step_time(g, e.step, e.time, a, m);
    h5::Appendable(g, "value", H5T_NATIVE_DOUBLE).append(e.mean_E.data() + a, m);
    h5::Handle t = h5::open_group(f, "observables/E_tracked");
    append_step_time(t, e.step, e.time, a, m);
    if (k) h5::Appendable(t, "value", H5T_NATIVE_DOUBLE).append(e.E_tracked.data() + a * k, m);
    energy_written_ = e.size();
  }
  const CrossingLog& c = run_.crossings();
  if (c.size() > crossings_written_) {
    const std::size_t a = crossings_written_, m = c.size() - a;
    h5::Handle g = h5::open_group(f, "crossings");
    append_step_time(g, c.step, c.time, a, m);
    h5::Appendable(g, "particle", H5T_NATIVE_INT32).append(c.particle.data() + a, m);
    h5::Appendable(g, "direction", H5T_NATIVE_INT8).append(c.direction.data() + a, m);
    crossings_written_ = c.size();
  }
  if (pending_thermo_.size() > 0) {
    const hsize_t m = pending_thermo_.size();
    h5::Handle g = h5::open_group(f, "thermo");
    h5::Appendable(g, "step", H5T_NATIVE_INT64).append(pending_thermo_.step.data(), m);
    for (const char* name : kThermoDoubles)
      h5::Appendable(g, name, H5T_NATIVE_DOUBLE).append(thermo_column(pending_thermo_, name)->data(), m);
    h5::Appendable(g, "contacts", H5T_NATIVE_INT64).append(pending_thermo_.contacts.data(), m);
    pending_thermo_.clear();
  }
  if (!pending_step_.empty()) {
    const hsize_t m = pending_step_.size();
    auto append = [&](const char* group, hid_t type, const void* values) {
      h5::Handle g = h5::open_group(f, std::string("particles/all/") + group);
      h5::Appendable(g, "step", H5T_NATIVE_INT64).append(pending_step_.data(), m);
      h5::Appendable(g, "time", H5T_NATIVE_DOUBLE).append(pending_time_.data(), m);
      h5::Appendable(g, "value", type).append(values, m);
    };
    append("position", H5T_NATIVE_DOUBLE, pending_position_.data());
    append("image", H5T_NATIVE_INT32, pending_image_.data());
    append("velocity", H5T_NATIVE_DOUBLE, pending_velocity_.data());
    if (run_.state().has_spin()) {
      append("angle", H5T_NATIVE_DOUBLE, pending_angle_.data());
      append("angular_velocity", H5T_NATIVE_DOUBLE, pending_omega_.data());
    }
    pending_step_.clear();
    pending_time_.clear();
    pending_position_.clear();
    pending_image_.clear();
    pending_velocity_.clear();
    pending_angle_.clear();
    pending_omega_.clear();
  }
  if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("cannot flush '" + file + "'");
}

void RunFileWriter::checkpoint() {
  // The run file first: the checkpoint then counts only what is safely in it.
  flush(partial_);
  write_checkpoint(checkpoint_path(path_), run_, frames_);
}

void RunFileWriter::finish(double wall_seconds) {
  flush(partial_);
  // Reopened outside SWMR mode to add the final state and the status.
  h5::Handle f = h5::open_file_rw(partial_);
  const State& s = run_.state();
  {
    h5::Handle g = h5::create_group(f, "final_state");
    h5::write_attr(g, "step", s.step);
    h5::write_attr(g, "time", run_.time());
    h5::write_dataset(g, "x", s.x);
    h5::write_dataset(g, "y", s.y);
    h5::write_dataset(g, "vx", s.vx);
    h5::write_dataset(g, "vy", s.vy);
    images_.update(run_.crossings());
    std::vector<std::int32_t> image(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) image[i] = images_.image(i, s.x[i]);
    write_int32_dataset(g, "image_x", image);
    for (const char* name : {"x", "y"}) set_unit(g, name, kUnitLength);
    for (const char* name : {"vx", "vy"}) set_unit(g, name, kUnitVelocity);
    if (s.has_spin()) {
      h5::write_dataset(g, "phi", s.phi);
      h5::write_dataset(g, "omega", s.omega);
      set_unit(g, "phi", kUnitAngle);
      set_unit(g, "omega", kUnitAngularVelocity);
    }
    // The whole engine state (a checkpoint, 1.2): what `--resume RUN --set
    // scene.t_end=T` continues from, bit for bit. A failed run's is useless.
    if (run_.end() != RunEnd::failed) write_engine_group(g, "engine", run_, frames_);
  }
  const RunEnd end = run_.end();
  const bool done = end == RunEnd::completed || end == RunEnd::stopped_above || end == RunEnd::stopped_below;
  h5::write_attr(f, "completed", std::int64_t{done ? 1 : 0});
  h5::write_attr(f, "end", std::string(to_string(end)));
  h5::write_attr(f, "failure", run_.failure());
  h5::write_attr(f, "steps_done", s.step);
  h5::write_attr(f, "t_reached", run_.time());
  h5::write_attr(f, "wall_seconds", wall_seconds);
  f.reset();
  std::error_code ec;
  fs::rename(partial_, path_, ec);  // atomic on one file system
  if (ec) throw std::runtime_error("cannot move '" + partial_ + "' to '" + path_ + "': " + ec.message());
  fs::remove(checkpoint_path(path_), ec);
  finished_ = true;
}

namespace {

std::string number_text(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A typed attribute and the scene_text must say the same: either may have
// been edited, and the sizes below trust the scene.
void agree(const RunData& d, const std::string& key, double want) {
  const auto it = d.scene.find(key);
  if (it == d.scene.end()) throw InputError("missing attribute '" + key + "'");
  double got = 0.0;
  const auto r = std::from_chars(it->second.data(), it->second.data() + it->second.size(), got);
  const bool same = r.ec == std::errc() && r.ptr == it->second.data() + it->second.size() &&
                    std::abs(got - want) <= 1e-12 * std::max(1.0, std::abs(want));
  if (!same)
    throw InputError("attribute '" + key + "' = " + it->second + " contradicts its scene_text (" + number_text(want) +
                     "): a damaged or edited run file");
}

template <class T>
void require_sorted_in(const std::vector<T>& v, T lo, T hi, const std::string& what) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(v[i] >= lo && v[i] <= hi) || (i > 0 && v[i] < v[i - 1]))
      throw InputError(what + " " + std::to_string(i) + " is out of order or outside the run (damaged run file)");
}

}  // namespace

RecordBounds record_bounds(const Scene& sc) {
  const auto steps = static_cast<std::uint64_t>(sc.total_steps());
  const auto e_every = static_cast<std::uint64_t>(sc.every_steps(sc.energy_every));
  const auto s_every = sc.snapshot_every > 0 ? static_cast<std::uint64_t>(sc.every_steps(sc.snapshot_every)) : 0;
  // One sample at step 0, one every `every` steps, one more at the end.
  return {static_cast<std::uint64_t>(sc.n), steps, steps / e_every + 2, s_every ? steps / s_every + 1 : 0, sc.track.size()};
}

RunData read_run_file(const std::string& path) {
  RunData d;
  d.path = path;
  h5::Handle f = h5::open_file(path);
  auto where = [&](const std::string& what) { return "'" + path + "': " + what; };
  try {
    if (!h5::has_attr(f, "format_version")) throw InputError("not a granflow run file (no format_version attribute)");
    d.format_version = h5::read_attr_int(f, "format_version");
    if (d.format_version != kRunFileFormat)
      throw InputError("run-file format " + std::to_string(d.format_version) + ", but this granflow (" + kVersion +
                       ") reads format " + std::to_string(kRunFileFormat));
    for (const auto& k : keywords()) {
      const std::string fk = std::string(k.section) + "." + std::string(k.key);
      if (!h5::has_attr(f, fk)) continue;
      h5::Handle a(H5Aopen(f, fk.c_str(), H5P_DEFAULT), H5Aclose);
      h5::Handle t(H5Aget_type(a), H5Tclose);
      const H5T_class_t cls = H5Tget_class(t);
      if (cls == H5T_INTEGER) d.scene[fk] = std::to_string(h5::read_attr_int(f, fk));
      else if (cls == H5T_FLOAT) d.scene[fk] = number_text(h5::read_attr_double(f, fk));
      else d.scene[fk] = h5::read_attr_string(f, fk);
    }
    d.scene_text = h5::read_attr_string(f, "scene_text");
    Scene sc;
    try {
      sc = parse_recorded_scene(d.scene_text, "its scene_text");
    } catch (const InputError& e) {
      throw InputError(std::string("scene_text is not a valid scene (") + e.what() + ")");
    }
    d.completed = h5::read_attr_int(f, "completed") != 0;
    d.end = h5::read_attr_string(f, "end");
    if (h5::has_attr(f, "failure")) d.failure = h5::read_attr_string(f, "failure");
    d.L = h5::read_attr_double(f, "L");
    d.dt = h5::read_attr_double(f, "scene.dt");
    d.n = h5::read_attr_int(f, "scene.n");
    agree(d, "scene.n", static_cast<double>(sc.n));
    agree(d, "scene.n_s", sc.n_s);
    agree(d, "model.epsilon", sc.epsilon);
    agree(d, "scene.dt", sc.dt);
    agree(d, "scene.t_end", sc.t_end);
    agree(d, "output.energy_every", sc.energy_every);
    agree(d, "output.snapshot_every", sc.snapshot_every);
    if (!(std::abs(d.L - sc.L()) <= 1e-12 * sc.L()))
      throw InputError("attribute 'L' = " + number_text(d.L) + " is not n_s (d + epsilon) = " + number_text(sc.L()) +
                       " of its scene_text: a damaged or edited run file");
    const RecordBounds b = record_bounds(sc);
    if (h5::has_attr(f, "steps_done")) {
      const std::int64_t done = h5::read_attr_int(f, "steps_done");
      if (done < 0 || static_cast<std::uint64_t>(done) > b.steps)
        throw InputError("steps_done = " + std::to_string(done) + " is outside the run's " + std::to_string(b.steps) +
                         " steps (damaged run file)");
    }

    h5::Handle e = h5::open_group(f, "observables/mean_E");
    d.energy_step = h5::read_ints(e, "step", {{}, b.samples});
    d.energy_time = h5::read_doubles(e, "time", {{}, b.samples});
    d.mean_E = h5::read_doubles(e, "value", {{}, b.samples});
    h5::Handle t = h5::open_group(f, "observables/E_tracked");
    d.E_tracked = h5::read_doubles(t, "value", {{static_cast<hsize_t>(b.tracked)}, b.samples});
    {
      h5::Handle a(H5Aopen(t, "particles", H5P_DEFAULT), H5Aclose);
      if (a.valid()) {
        h5::Handle sp(H5Aget_space(a), H5Sclose);
        h5::Handle ty(H5Aget_type(a), H5Tclose);
        const hssize_t k = H5Sget_simple_extent_npoints(sp);
        if (k < 0 || H5Tget_class(ty) != H5T_INTEGER || static_cast<std::size_t>(k) != b.tracked)
          throw InputError("attribute 'particles' of observables/E_tracked does not list the tracked particles");
        d.tracked.resize(static_cast<std::size_t>(k));
        if (!d.tracked.empty() && H5Aread(a, H5T_NATIVE_INT64, d.tracked.data()) < 0)
          throw InputError("cannot read attribute 'particles' of observables/E_tracked");
        if (d.tracked != sc.track)
          throw InputError("attribute 'particles' of observables/E_tracked contradicts its scene_text's output.track");
      } else if (b.tracked != 0) {
        throw InputError("attribute 'particles' of observables/E_tracked is missing");
      }
    }
    h5::Handle c = h5::open_group(f, "crossings");
    d.flux_x = h5::read_attr_double(c, "x_f");
    if (!(std::abs(d.flux_x - sc.flux_plane()) <= 1e-12 * sc.L()))
      throw InputError("attribute 'x_f' of crossings contradicts its scene_text's output.flux_x (damaged run file)");
    // Crossings have no bound from the scene but the file's size (dims_of).
    const h5::Shape any{{}, ~hsize_t{0}};
    d.crossing_step = h5::read_ints(c, "step", any);
    d.crossing_time = h5::read_doubles(c, "time", any);
    d.crossing_particle = h5::read_ints(c, "particle", any);
    d.crossing_direction = h5::read_ints(c, "direction", any);
    h5::Handle p = h5::open_group(f, "particles/all/position");
    d.snapshot_step = h5::read_ints(p, "step", {{}, b.frames});
    d.snapshot_time = h5::read_doubles(p, "time", {{}, b.frames});
    const auto frames = h5::dims_of(p, "value", {{static_cast<hsize_t>(b.n), 2}, b.frames});
    // A writer appends steps, times and then values: a run killed mid-flush
    // leaves the list of steps ahead, and the frames are those with values.
    if (frames[0] < d.snapshot_step.size()) {
      d.snapshot_step.resize(frames[0]);
      d.snapshot_time.resize(std::min<std::size_t>(d.snapshot_time.size(), frames[0]));
    }
    if (h5::exists(f, "final_state")) {
      h5::Handle s = h5::open_group(f, "final_state");
      const h5::Shape per_disk{{}, b.n};
      d.final_x = h5::read_doubles(s, "x", per_disk);
      d.final_y = h5::read_doubles(s, "y", per_disk);
      d.final_vx = h5::read_doubles(s, "vx", per_disk);
      d.final_vy = h5::read_doubles(s, "vy", per_disk);
      if (h5::exists(s, "omega")) d.final_omega = h5::read_doubles(s, "omega", per_disk);
      for (const auto* v : {&d.final_x, &d.final_y, &d.final_vx, &d.final_vy})
        if (v->size() != b.n) throw InputError("final_state does not hold one value per disk (damaged run file)");
    }
    const auto steps = static_cast<std::int64_t>(b.steps);
    require_sorted_in(d.energy_step, std::int64_t{0}, steps, "energy sample");
    require_sorted_in(d.crossing_step, std::int64_t{0}, steps, "crossing");
    require_sorted_in(d.snapshot_step, std::int64_t{0}, steps, "snapshot");
    for (std::size_t i = 0; i < d.crossing_particle.size(); ++i)
      if (d.crossing_particle[i] < 1 || d.crossing_particle[i] > d.n ||
          (i < d.crossing_direction.size() && d.crossing_direction[i] != 1 && d.crossing_direction[i] != -1))
        throw InputError("crossing " + std::to_string(i) + " names no disk or no direction (damaged run file)");
  } catch (const InputError& e) {
    throw InputError(where(e.what()));
  } catch (const std::runtime_error& e) {
    throw InputError(where(std::string("damaged run file (") + e.what() + ")"));
  }
  const std::size_t samples = d.energy_time.size(), crossings = d.crossing_time.size();
  if (d.energy_step.size() != samples || d.mean_E.size() != samples || d.E_tracked.size() != samples * d.tracked.size() ||
      d.crossing_step.size() != crossings || d.crossing_particle.size() != crossings ||
      d.crossing_direction.size() != crossings || d.snapshot_step.size() != d.snapshot_time.size())
    throw InputError(where("inconsistent series lengths (damaged run file)"));
  return d;
}

void read_snapshot_frames(const std::string& path, const Scene& sc, std::int64_t frames,
                          const std::function<void(const SnapshotBlock&)>& take) {
  if (frames <= 0) return;
  const RecordBounds b = record_bounds(sc);
  const auto k = static_cast<hsize_t>(frames);
  if (k > b.frames)
    throw InputError("'" + path + "': " + std::to_string(frames) + " snapshot frames asked, more than the run writes");
  h5::Handle old = h5::open_file(path);
  struct Group {
    const char* name;
    std::vector<hsize_t> row;
    hid_t type;
  };
  std::vector<Group> groups{{"position", {b.n, 2}, H5T_NATIVE_DOUBLE},
                            {"image", {b.n, 2}, H5T_NATIVE_INT32},
                            {"velocity", {b.n, 2}, H5T_NATIVE_DOUBLE}};
  if (sc.effects.spin_active()) {
    groups.push_back({"angle", {b.n}, H5T_NATIVE_DOUBLE});
    groups.push_back({"angular_velocity", {b.n}, H5T_NATIVE_DOUBLE});
  }
  try {
    for (const auto& g : groups) {
      if (!h5::exists(old, std::string("particles/all/") + g.name))
        throw InputError(std::string("has no particles/all/") + g.name +
                         " (written by a granflow before run-file format 1.1): resume it with that granflow, or start it again");
      h5::Handle src = h5::open_group(old, std::string("particles/all/") + g.name);
      SnapshotBlock block{g.name, g.type, h5::read_ints(src, "step", {{}, b.frames}),
                          h5::read_doubles(src, "time", {{}, b.frames}), 0, 0, {}};
      const auto dims = h5::dims_of(src, "value", {g.row, b.frames});
      if (block.steps.size() < k || block.times.size() < k || dims[0] < k)
        throw InputError(std::string("holds fewer ") + g.name + " frames than its checkpoint counts; cannot resume");
      block.steps.resize(k);
      block.times.resize(k);
      for (hsize_t first = 0; first < k; first += 256) {
        block.first = first;
        block.count = std::min<hsize_t>(256, k - first);
        block.values = h5::read_rows(src, "value", g.type, first, block.count);
        take(block);
      }
    }
  } catch (const InputError& e) {
    throw InputError("'" + path + "': " + e.what());
  }
}

std::vector<double> read_snapshot_positions(const std::string& path, std::size_t frame) {
  h5::Handle f = h5::open_file(path);
  try {
    h5::Handle p = h5::open_group(f, "particles/all/position");
    return h5::read_double_rows(p, "value", frame, 1);
  } catch (const InputError& e) {
    throw InputError("'" + path + "': " + e.what());  // as read_run_file: the message names the file
  }
}

}  // namespace granflow::sim
