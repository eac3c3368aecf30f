#include "libanalysis/report/read_run.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "libsim/core/errors.hpp"
#include "libsim/io/h5.hpp"
#include "libsim/core/format.hpp"
#include "libsim/io/run_file.hpp"

namespace granflow::analysis::report {

namespace {

double scene_number(const sim::RunData& d, const std::string& key, double fallback) {
  const auto it = d.scene.find(key);
  if (it == d.scene.end()) return fallback;
  double v = fallback;
  const auto [ptr, ec] = std::from_chars(it->second.data(), it->second.data() + it->second.size(), v);
  return (ec == std::errc() && ptr == it->second.data() + it->second.size()) ? v : fallback;
}

}  // namespace

void check_run_geometry(const sim::RunData& d) {
  // The base of n_s glued disks 2 epsilon apart fixes L: a file whose L
  // disagrees was not written by this scene, and every length and rate
  // derived from it (rho, v_c = L / T) would be wrong.
  const double n_s = scene_number(d, "scene.n_s", 0.0);
  const double eps = scene_number(d, "model.epsilon", RunInput::nan);
  if (n_s > 0.0 && std::isfinite(eps)) {
    const double expect_L = n_s * (1.0 + 2.0 * eps);
    if (!(std::fabs(d.L - expect_L) <= 1e-9 * expect_L))
      throw sim::InputError("'" + d.path + "': L = " + sim::format_number(d.L) + " is not (1 + 2 epsilon) n_s = " +
                            sim::format_number(expect_L) + " (n_s = " + sim::format_number(n_s) +
                            ", epsilon = " + sim::format_number(eps) + "): inconsistent run file");
  }
}

std::vector<std::string> run_flags(const sim::RunData& d) {
  std::vector<std::string> f;
  if (d.completed) return f;
  if (d.end == "failed")
    f.push_back("FAILED RUN" + (d.failure.empty() ? std::string() : ": " + d.failure) +
                " (analysed up to its last finite sample)");
  else if (d.end.rfind("stopped", 0) != 0)
    f.push_back("INCOMPLETE RUN: it ended as '" + d.end +
                "' (still running, or killed); everything here is about the part written so far");
  return f;
}

RunInput read_run(const std::string& path) { return run_input(sim::read_run_file(path)); }

RunInput run_input(sim::RunData d) {
  const std::string path = d.path;
  auto damaged = [&](const std::string& what) { return sim::InputError("'" + path + "': " + what + " (damaged run file)"); };
  RunInput r;
  r.path = path;
  const auto name = d.scene.find("scene.name");
  r.name = name != d.scene.end() && !name->second.empty() ? name->second : std::filesystem::path(path).stem().string();
  r.n = d.n;
  r.n_s = static_cast<std::int64_t>(scene_number(d, "scene.n_s", 0.0));
  r.L = d.L;
  r.sin_theta = scene_number(d, "scene.sin_theta", RunInput::nan);
  r.t_end = scene_number(d, "scene.t_end", RunInput::nan);
  r.stop_mean_E_below = scene_number(d, "stop.mean_E_below", 0.0);
  r.completed = d.completed;
  r.end = d.end;
  r.failure = d.failure;
  if (!(r.L > 0.0) || r.n < 1) throw damaged("L or n is not positive");
  check_run_geometry(d);
  r.flags = run_flags(d);

  r.energy_time = std::move(d.energy_time);
  r.mean_E = std::move(d.mean_E);
  if (!std::is_sorted(r.energy_time.begin(), r.energy_time.end())) throw damaged("energy times are not increasing");
  // A failed run may end on a NaN sample: the record ends before it.
  std::size_t finite = 0;
  while (finite < r.mean_E.size() && std::isfinite(r.mean_E[finite]) && std::isfinite(r.energy_time[finite])) ++finite;
  r.energy_time.resize(finite);
  r.mean_E.resize(finite);
  if (!r.energy_time.empty()) r.t_reached = r.energy_time.back();
  // E_1 when particle 1 is tracked, else the first tracked particle.
  const std::size_t k = d.tracked.size();
  if (k > 0 && d.E_tracked.size() >= k * r.energy_time.size()) {
    const auto one = std::find(d.tracked.begin(), d.tracked.end(), std::int64_t{1});
    const std::size_t col = one != d.tracked.end() ? static_cast<std::size_t>(one - d.tracked.begin()) : 0;
    r.tracked_particle = d.tracked[col];
    r.E_tracked.resize(r.energy_time.size());
    for (std::size_t i = 0; i < r.E_tracked.size(); ++i) r.E_tracked[i] = d.E_tracked[i * k + col];
  }

  r.flux_x = d.flux_x;
  r.crossing_time = std::move(d.crossing_time);
  if (d.crossing_direction.size() != r.crossing_time.size() || d.crossing_particle.size() != r.crossing_time.size())
    throw damaged("crossing times, particles and directions differ in length");
  // Checked on the stored 64-bit values: narrowing first would turn 2^32 + 1 into 1.
  for (std::size_t i = 0; i < r.crossing_time.size(); ++i) {
    const std::string which = "crossing " + std::to_string(i) + " (t = " + sim::format_number(r.crossing_time[i]) + ")";
    if (!std::isfinite(r.crossing_time[i])) throw damaged(which + " has a non-finite time");
    // Within one recorded step the log holds its crossings in disk order, each
    // at its interpolated time: those may be out of time order (by less than
    // the step); across steps they may not.
    const bool same_step = d.crossing_step.size() == r.crossing_time.size() && d.crossing_step[i] == d.crossing_step[i - (i > 0)];
    if (i > 0 && r.crossing_time[i] < r.crossing_time[i - 1] && !same_step)
      throw damaged(which + " comes before crossing " + std::to_string(i - 1) + " (t = " +
                    sim::format_number(r.crossing_time[i - 1]) + "): crossing times are not sorted");
    if (d.crossing_direction[i] != 1 && d.crossing_direction[i] != -1)
      throw damaged(which + " has direction " + std::to_string(d.crossing_direction[i]) + ", not +1 or -1");
    if (d.crossing_particle[i] < 1 || d.crossing_particle[i] > r.n)
      throw damaged(which + " names particle " + std::to_string(d.crossing_particle[i]) + ", not one of 1.." +
                    std::to_string(r.n));
  }
  // The analysis takes the crossings in time order: sorted (stably, so that
  // ties keep the log's order and the result its bits).
  std::vector<std::size_t> order(r.crossing_time.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return r.crossing_time[a] < r.crossing_time[b]; });
  std::vector<double> sorted_time(order.size());
  r.crossing_particle.resize(order.size());
  r.crossing_direction.resize(order.size());
  for (std::size_t j = 0; j < order.size(); ++j) {
    sorted_time[j] = r.crossing_time[order[j]];
    r.crossing_particle[j] = static_cast<int>(d.crossing_particle[order[j]]);
    r.crossing_direction[j] = static_cast<int>(d.crossing_direction[order[j]]);
  }
  r.crossing_time = std::move(sorted_time);
  if (!r.crossing_time.empty()) r.t_reached = std::max(r.t_reached, r.crossing_time.back());

  r.snapshot_time = std::move(d.snapshot_time);
  if (!r.snapshot_time.empty()) r.t_reached = std::max(r.t_reached, r.snapshot_time.back());
  const std::size_t expect = 2 * static_cast<std::size_t>(r.n);
  // Frames are read in blocks of 64 rows, one file open per block: analyze
  // walks them in order, and an open per frame cost minutes on 20000 frames.
  // A block that fails to read falls back to the frame alone, so a damaged
  // frame is reported by its own number.
  struct Block {
    std::size_t first = 0, count = 0;
    std::vector<double> rows;
  };
  auto block = std::make_shared<Block>();
  const std::size_t frames = r.snapshot_time.size();
  r.snapshot_positions = [path, expect, block, frames](std::size_t frame) {
    std::vector<double> xy;
    if (!(frame >= block->first && frame < block->first + block->count) && frame < frames && expect > 0) {
      const std::size_t count = std::min<std::size_t>(64, frames - frame);
      try {
        sim::h5::Handle f = sim::h5::open_file(path);
        sim::h5::Handle g = sim::h5::open_group(f, "particles/all/position");
        std::vector<double> rows = sim::h5::read_double_rows(g, "value", frame, count);
        if (rows.size() == count * expect) {
          block->rows = std::move(rows);
          block->first = frame;
          block->count = count;
        }
      } catch (const std::exception&) {
        block->count = 0;  // read the frame alone below, for its own message
      }
    }
    if (frame >= block->first && frame < block->first + block->count) {
      const auto at = block->rows.begin() + static_cast<std::ptrdiff_t>((frame - block->first) * expect);
      xy.assign(at, at + static_cast<std::ptrdiff_t>(expect));
    } else try {
      xy = sim::read_snapshot_positions(path, frame);
    } catch (const sim::InputError& e) {
      const std::string what = e.what();
      // open_file's messages already name the file.
      if (what.find(path) != std::string::npos) throw;
      throw sim::InputError("'" + path + "': snapshot frame " + std::to_string(frame) + ": " + what);
    } catch (const std::runtime_error& e) {
      throw sim::InputError("'" + path + "': snapshot frame " + std::to_string(frame) + ": damaged run file (" +
                            e.what() + ")");
    }
    for (double v : xy)
      if (!std::isfinite(v))
        throw sim::InputError("'" + path + "': snapshot frame " + std::to_string(frame) +
                              " holds a non-finite position (damaged run file)");
    if (xy.size() != expect)
      throw sim::InputError("'" + path + "': snapshot frame " + std::to_string(frame) + " has " +
                            std::to_string(xy.size() / 2) + " positions, expected " + std::to_string(expect / 2) +
                            " (damaged run file)");
    return xy;
  };
  return r;
}

}  // namespace granflow::analysis::report
