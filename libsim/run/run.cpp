#include "libsim/run/run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "libsim/core/errors.hpp"
#include "libsim/forces/gravity_term.hpp"
#include "libsim/integrate/stability.hpp"
#include "libsim/run/active_step.hpp"
#include "libsim/scene/initial.hpp"

namespace granflow::sim {

std::string_view to_string(RunEnd e) {
  switch (e) {
    case RunEnd::running: return "running";
    case RunEnd::completed: return "completed";
    case RunEnd::stopped_above: return "stopped: mean E above stop.mean_E_above";
    case RunEnd::stopped_below: return "stopped: mean E below stop.mean_E_below";
    case RunEnd::failed: return "failed";
  }
  return "?";
}

Run::Run(const Scene& scene, DtPolicy dt_policy) : scene_(scene) {
  if (dt_policy == DtPolicy::refuse) {
    const DtCheck check = check_dt(scene_);
    if (check.verdict == DtVerdict::unstable) throw InputError(check.refusal());
  }
  place_initial(scene_, state_);
  const std::size_t n = state_.size();
  accel_.resize(n, state_.has_spin());
  composition_ = compose(scene_);
  composition_.integrator->bind(channels(), n);
  start_integrator();
  jump_ = scene_.free_flight == FreeFlightMode::jump;
  if (jump_) {
    FreeFlight::Setup f;
    f.dt = scene_.dt;
    f.L = scene_.L();
    f.x_f = scene_.flux_plane();
    f.skin = scene_.skin;
    f.base = composition_.base != nullptr;
    f.base_spacing = scene_.base().spacing();
    const GravityTerm* gravity = composition_.gravity;
    f.g = {gravity ? gravity->g_x() : 0.0, gravity ? gravity->g_y() : 0.0};
    if (state_.has_spin()) f.g.push_back(0.0);  // nothing turns a free disk
    flight_.bind(f, &state_, &accel_, composition_.integrator.get(), composition_.pair_list);
  }
  energy_.tracked = scene_.track;
  crossings_.x_f = scene_.flux_plane();
  crossings_.L = scene_.L();
  x_prev_.resize(n);
  x_corrected_.resize(n);
}

std::vector<Channel> Run::channels() {
  std::vector<Channel> c{{state_.x.data(), state_.vx.data(), accel_.ax.data()},
                         {state_.y.data(), state_.vy.data(), accel_.ay.data()}};
  if (state_.has_spin()) c.push_back({state_.phi.data(), state_.omega.data(), accel_.alpha.data()});
  return c;
}

std::vector<NamedArray> Run::checkpoint_arrays() {
  std::vector<NamedArray> out{{"state/x", &state_.x}, {"state/y", &state_.y}, {"state/vx", &state_.vx},
                              {"state/vy", &state_.vy}};
  if (state_.has_spin()) {
    out.push_back({"state/phi", &state_.phi});
    out.push_back({"state/omega", &state_.omega});
  }
  for (auto& [name, array] : composition_.integrator->own_arrays()) out.push_back({"integrator/" + name, array});
  if (jump_) flight_.collect_arrays(out);
  if (composition_.base) composition_.base->collect_arrays(out, "base/");
  if (composition_.pairs) composition_.pairs->collect_arrays(out, "pairs/");
  out.push_back({"energy/step", &energy_.step});
  out.push_back({"energy/time", &energy_.time});
  out.push_back({"energy/mean_E", &energy_.mean_E});
  out.push_back({"energy/E_tracked", &energy_.E_tracked});
  out.push_back({"crossings/step", &crossings_.step});
  out.push_back({"crossings/time", &crossings_.time});
  out.push_back({"crossings/particle", &crossings_.particle});
  out.push_back({"crossings/direction", &crossings_.direction});
  return out;
}

void Run::rebind_after_restore() {
  // The integrator keeps pointers into the state; its own arrays were filled in place.
  const std::size_t n = state_.size();
  auto own = composition_.integrator->own_arrays();
  std::vector<std::vector<double>> saved;
  for (auto& [name, array] : own) saved.push_back(*array);
  composition_.integrator->bind(channels(), n);
  own = composition_.integrator->own_arrays();
  for (std::size_t k = 0; k < own.size(); ++k) *own[k].second = saved[k];
  x_prev_.resize(n);
  x_corrected_.resize(n);
  if (jump_) flight_.restore();
  view_step_ = -1;
}

void Run::start_integrator() {
  // Accelerations at the current state. This evaluation must not advance any
  // contact history, so histories are put back after it.
  for (auto& t : composition_.terms) t->save_history();
  compute_forces(state_.step);
  for (auto& t : composition_.terms) t->restore_history();
  composition_.integrator->start();
}

void Run::adopt(const State& other) {
  if (other.size() != state_.size()) throw InputError("adopt: the other run has a different number of disks");
  state_.x = other.x;
  state_.y = other.y;
  state_.vx = other.vx;
  state_.vy = other.vy;
  if (state_.has_spin() && other.has_spin()) {
    state_.phi = other.phi;
    state_.omega = other.omega;
  }
  state_.step = other.step;
  start_integrator();
  if (jump_) flight_.reset();
  view_step_ = -1;
}

const State& Run::state() const {
  if (!jump_) return state_;
  if (view_step_ != state_.step) {
    flight_.fill_view(view_, state_.step);
    view_step_ = state_.step;
  }
  return view_;
}

void Run::compute_forces(std::int64_t step_index) {
  // Gravity, the first term, sets the sums' start (0 + g is g: the same bits as zeroing and adding it).
  if (composition_.gravity) {
    composition_.gravity->assign(accel_);
  } else {
    std::fill(accel_.ax.begin(), accel_.ax.end(), 0.0);
    std::fill(accel_.ay.begin(), accel_.ay.end(), 0.0);
  }
  std::fill(accel_.alpha.begin(), accel_.alpha.end(), 0.0);
  for (auto& t : composition_.terms)
    if (t.get() != composition_.gravity) t->add(state_, accel_, step_index);
}

void Run::step_to(std::int64_t limit) {
  // Nothing between steps needs the run loop before `limit` (its samples,
  // checks and checkpoints are all at the multiples `limit` stops at), so the
  // steps up to it are taken here, in either mode: a step of a few disks, or
  // of a small box stepped whole, costs little more than the loop's own
  // bookkeeping (the next multiple of each interval) did.
  if (!jump_) {
    step_all_until(limit, [](std::int64_t) { return true; }, [](std::int64_t) { return true; });
    return;
  }
  do step_active(limit);
  while (state_.step < limit);
}

void Run::step() {
  step_to(state_.step + 1);
  if (jump_) state();  // the view a caller may hold, brought up to date
}

template <class AfterForces, class Between>
void Run::step_all_until(std::int64_t last, AfterForces&& after_forces, Between&& between) {
  // Where nothing between two steps reads the state, a step's corrector and
  // the next step's predictor are one pass: the same operations on the same
  // values as the separate passes, in another order across disks only.
  Integrator& integrator = *composition_.integrator;
  const bool fuses = integrator.fuses_steps();
  const double dt = scene_.dt, L = scene_.L();
  bool predicted = false;
  while (state_.step < last) {
    const std::int64_t next = state_.step + 1;
    if (!predicted) {
      x_prev_ = state_.x;
      integrator.predict(dt);
    }
    compute_forces(next);
    state_.step = next;
    const bool unread = after_forces(next);
    predicted = fuses && unread && next < last;
    if (predicted) {
      integrator.correct_wrap_predict(dt, L, x_corrected_.data());
      cross(x_corrected_, next);
      x_prev_.swap(x_corrected_);
    } else {
      integrator.correct(dt);
      wrap_and_cross(next);
    }
    if (!between(next)) return;
  }
}

void Run::wrap_and_cross(std::int64_t step) {
  // x back into [0, L), noting whether any disk changed side of x_f (crossed
  // it, or wrapped at 0 / L): without the call inside, GCC vectorises the
  // pass. The crossings themselves, rare, in a second pass in index order.
  double* __restrict x = state_.x.data();
  const double* __restrict x_prev = x_prev_.data();
  const double x_f = crossings_.x_f, L = scene_.L();
  const std::size_t n = state_.size();
  unsigned changed_side = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = into_box(x[i], L);
    x[i] = xi;
    changed_side |= (x_prev[i] < x_f) != (xi < x_f);
  }
  if (changed_side) report_crossings(x, step);
}

void Run::cross(const std::vector<double>& x_now, std::int64_t step) {
  const double* __restrict x = x_now.data();
  const double* __restrict x_prev = x_prev_.data();
  const double x_f = crossings_.x_f;
  unsigned changed_side = 0;
  for (std::size_t i = 0, n = state_.size(); i < n; ++i) changed_side |= (x_prev[i] < x_f) != (x[i] < x_f);
  if (changed_side) report_crossings(x, step);
}

void Run::report_crossings(const double* x, std::int64_t step) {
  const double x_f = crossings_.x_f;
  for (std::size_t i = 0, n = state_.size(); i < n; ++i)
    if ((x_prev_[i] < x_f) != (x[i] < x_f)) crossings_.check_move(i, x_prev_[i], x[i], step, scene_.dt);
}

std::int64_t Run::mark_touched() {
  // Contact read off the accelerations: a disk whose forces are not gravity's
  // alone was touched.
  std::uint8_t* touched = flight_.touched();
  const auto& g = flight_.setup().g;
  std::int64_t in_contact = 0;
  const double *ax = accel_.ax.data(), *ay = accel_.ay.data();
  const double g0 = g[0], g1 = g[1];
  for (std::size_t i = 0, n = state_.size(); i < n; ++i) {  // no branch: the loop vectorises
    const std::uint8_t t = static_cast<std::uint8_t>((ax[i] != g0) | (ay[i] != g1));
    touched[i] = t;
    in_contact += t;
  }
  return in_contact;
}

void Run::step_active(std::int64_t limit) {
  view_step_ = -1;
  const auto active = flight_.active();
  if (active.empty()) {
    // Nothing touches anything: the clock jumps to the next wake (or the limit).
    const std::int64_t target = std::min(limit, flight_.next_wake());
    state_.step = std::max(target, state_.step + 1);
    ++flight_.counters().clock_jumps;
    flight_.wake_due(state_.step);
    return;
  }
  if (flight_.free_count() == 0) {
    // Every disk active (a dense pile, a dense window, the start of a run):
    // the all-disk step, whose loops vectorise.
    auto& c = flight_.counters();
    const auto n = static_cast<std::int64_t>(state_.size());
    if (flight_.in_dense_window(state_.step + 1)) {
      // A dense window's steps up to its end (or the limit) in one go. No try
      // is looked at before the window's end, so nothing reads which disks
      // touched something: marking them (a wait on the sums just stored) cost
      // 7% of a dense flow. The bench's contact share reads them on a sample
      // of the window's steps. Nor does after_step read positions there (no
      // disk is free), so the steps may be fused (step_all_until).
      step_all_until(
          std::min(limit, flight_.dense_window_end() - 1), [](std::int64_t) { return true; },
          [&](std::int64_t s) {
            ++c.active_steps;
            c.active_disk_steps += n;
            c.window_disk_steps += n;
            if (s % window_contact_every_ == 0) {
              c.window_sampled_disk_steps += n;
              c.window_sampled_contact_disk_steps += mark_touched();
            }
            flight_.after_step(s);
            return true;
          });
      return;
    }
    // Which disks touched something is read off the forces, before the
    // corrector. Every disk touching something (a dense pile): nothing to
    // free, nothing free to wake, and only the list's neighbour table follows
    // (no position read), so such steps go on fused. The first step with a
    // disk untouched ends corrected and goes to the schedule (its tries).
    bool all_touching = false;
    step_all_until(
        limit,
        [&](std::int64_t) {
          ++c.active_steps;
          c.active_disk_steps += n;
          const std::int64_t in_contact = mark_touched();
          c.contact_disk_steps += in_contact;
          all_touching = in_contact == n;
          return all_touching;
        },
        [&](std::int64_t s) {
          if (!all_touching) {
            flight_.after_step(s);
            return false;
          }
          flight_.follow_list();
          return true;
        });
    return;
  }
  // The steps of the active disks, for as long as the schedule keeps the same
  // ones: the list, its pointers and the step's constants stay as they are
  // (a lone disk rolling on the base is 43% of fig2's stepped steps).
  const double dt = scene_.dt, L = scene_.L();
  const DiskRange disks = DiskRange::of(active);
  const std::uint64_t version = flight_.active_version();
  double* x = state_.x.data();
  std::uint8_t* touched = flight_.touched();
  const bool spin = state_.has_spin();
  // The sums start from gravity, as in compute_forces (0 + g is g: the same bits).
  const GravityTerm* gravity = composition_.gravity;
  const double g_x = gravity ? gravity->g_x() : 0.0, g_y = gravity ? gravity->g_y() : 0.0;
  const double x_f = crossings_.x_f;
  const double *y = state_.y.data(), *vx = state_.vx.data(), *vy = state_.vy.data();
  const ActiveDisks on{disks, flight_.is_active(), touched};
  auto& c = flight_.counters();
  // One or two disks (92% of fig2's stepped steps): their step taken whole,
  // the same operations with the values in registers (run/active_step.hpp).
  DiskRange few_disks;
  ActiveStep* const few = disks.count <= 2 && disks.listed(few_disks) && composition_.active_step &&
                                  composition_.active_step->channels() == (spin ? 3u : 2u)
                              ? composition_.active_step.get()
                              : nullptr;
  do {
    const std::int64_t next = state_.step + 1;
    if (few) {
      few->step(few_disks.index, disks.count, next, g_x, g_y, L, accel_, x_prev_.data(), touched);
    } else {
      disks.for_each([&](std::size_t i) {  // one pass: what the step reads fresh
        x_prev_[i] = x[i];
        accel_.ax[i] = g_x;
        accel_.ay[i] = g_y;
        if (spin) accel_.alpha[i] = 0.0;
        touched[i] = 0;
      });
      composition_.integrator->predict(dt, disks);
      for (auto& t : composition_.terms)
        if (t.get() != gravity) t->add_on(state_, accel_, next, on);
      composition_.integrator->correct(dt, disks);
    }
    state_.step = next;
    std::int64_t in_contact = 0;
    // The wrap, the crossings and the schedule's test of the pair list (has an
    // active disk left the list's reach?) in one pass over the stepped disks.
    const FreeFlight::ListCheck list = flight_.list_check(next);
    bool list_out = false;
    disks.for_each([&](std::size_t i) {
      // A whole step wrapped x itself: storing it again would put this pass
      // on the chain to the next step's predictor.
      const double xi = few ? x[i] : into_box(x[i], L);
      if (!few) x[i] = xi;
      if ((x_prev_[i] < x_f) != (xi < x_f)) crossings_.check_move(i, x_prev_[i], xi, next, dt);
      in_contact += touched[i];
      list_out |= list.outside(i, xi, y[i], vx[i], vy[i]);
    });
    ++c.active_steps;
    c.whole_steps += few != nullptr;
    c.active_disk_steps += static_cast<std::int64_t>(disks.count);
    c.contact_disk_steps += in_contact;
    flight_.after_step(next, list.valid ? (list_out ? FreeFlight::ListState::out : FreeFlight::ListState::within)
                                        : FreeFlight::ListState::unknown);
  } while (state_.step < limit && flight_.active_version() == version);
}

void Run::advance(std::int64_t k) {
  const std::int64_t end = state_.step + k;
  while (state_.step < end) step_to(end);
  if (jump_) state();
}

double Run::max_overlap() const {
  double m = 0.0;
  for (const auto& t : composition_.terms) m = std::max(m, t->stats().max_overlap);
  return m;
}

void Run::check_health() {
  const double ov = max_overlap();
  if (ov > 0.5 * kDiameter) {
    std::ostringstream msg;
    msg << "overlap d - |r_ij| = " << ov << " beyond d/2 by t = " << time()
        << ": the contacts are too stiff for dt = " << scene_.dt << " at these speeds";
    failure_ = msg.str();
  } else {
    double sum = 0.0;
    for (std::size_t i = 0; i < state_.size(); ++i) sum += state_.x[i] + state_.y[i] + state_.vx[i] + state_.vy[i];
    for (std::size_t i = 0; i < state_.omega.size(); ++i) sum += state_.omega[i] + state_.phi[i];  // empty without spin
    if (std::isfinite(sum)) return;
    std::ostringstream msg;
    msg << "the state holds NaN or inf at t = " << time();
    failure_ = msg.str();
  }
  end_ = RunEnd::failed;
  throw RunFailure(failure_);
}

RunEnd Run::run(RunSink* sink, const std::function<void(double)>& progress) {
  if (!sink) return run(std::span<RunSink* const>{}, progress);
  RunSink* const one[] = {sink};
  return run(std::span<RunSink* const>(one), progress);
}

RunEnd Run::run(std::span<RunSink* const> sinks, const std::function<void(double)>& progress) {
  const bool sink = !sinks.empty();
  const std::int64_t total = scene_.total_steps();
  const std::int64_t e_every = scene_.every_steps(scene_.energy_every);
  const std::int64_t s_every = scene_.snapshot_every > 0 ? scene_.every_steps(scene_.snapshot_every) : 0;
  const std::int64_t c_every = scene_.checkpoint_every > 0 ? scene_.every_steps(scene_.checkpoint_every) : 0;
  const std::int64_t t_every = scene_.thermo_every > 0 ? scene_.every_steps(scene_.thermo_every) : 0;
  constexpr std::int64_t kHealthEvery = 1000;
  constexpr std::int64_t kClockEvery = 4096;  // the wall clock is read at these multiples only
  const std::int64_t below_from = std::llround(scene_.stop_below_after / scene_.dt);
  const double wall_every = scene_.checkpoint_wall;
  auto last_report = std::chrono::steady_clock::now(), last_checkpoint = last_report;

  if (state_.step == 0) {
    energy_.record(state(), 0.0);
    for (RunSink* k : sinks) {
      if (s_every) k->snapshot(state(), 0.0);
      if (t_every) k->sample(state(), 0.0);
    }
  }
  end_ = RunEnd::running;
  // The next step at which something is due: a jump of the clock stops there.
  const auto next_multiple = [](std::int64_t s, std::int64_t every) {
    return every > 0 ? (s / every + 1) * every : std::numeric_limits<std::int64_t>::max();
  };
  while (state_.step < total) {
    const std::int64_t before = state_.step;
    const std::int64_t limit =
        std::min({total, next_multiple(before, e_every), next_multiple(before, s_every), next_multiple(before, c_every),
                  next_multiple(before, kHealthEvery), next_multiple(before, t_every), next_multiple(before, kClockEvery)});
    step_to(limit);
    const std::int64_t s = state_.step;
    if (s % kHealthEvery == 0 || s == total) check_health();
    if (s % e_every == 0 || s == total) {
      energy_.record(state(), time());
      const double E = energy_.mean_E.back();
      if (scene_.stop_mean_E_above > 0.0 && E > scene_.stop_mean_E_above) end_ = RunEnd::stopped_above;
      if (scene_.stop_mean_E_below > 0.0 && s >= below_from && E < scene_.stop_mean_E_below) end_ = RunEnd::stopped_below;
    }
    for (RunSink* k : sinks) {
      if (s_every && s % s_every == 0) k->snapshot(state(), time());
      if (t_every && s % t_every == 0) k->sample(state(), time());
    }
    if (end_ != RunEnd::running) break;
    bool checkpoint_now = sink && c_every && s % c_every == 0;
    if (s % kClockEvery == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (progress && now - last_report > std::chrono::milliseconds(500)) {
        progress(static_cast<double>(s) / static_cast<double>(total));
        last_report = now;
      }
      if (sink && wall_every > 0.0 && std::chrono::duration<double>(now - last_checkpoint).count() >= wall_every)
        checkpoint_now = true;
    }
    if (checkpoint_now) {
      for (RunSink* k : sinks) k->checkpoint();
      last_checkpoint = std::chrono::steady_clock::now();
    }
  }
  check_health();
  if (end_ == RunEnd::running) end_ = RunEnd::completed;
  if (energy_.step.empty() || energy_.step.back() != state_.step) energy_.record(state(), time());
  if (progress) progress(1.0);
  if (jump_) state();
  return end_;
}

std::string Run::description() const {
  std::string d = "integrator=" + std::string(composition_.integrator->name()) + "; law " + composition_.law_name + "; terms:";
  for (const auto& t : composition_.terms) {  // appended piece by piece: GCC 12 warns (-Wrestrict, wrongly) on " " + string&&
    d += ' ';
    d += t->name();
  }
  return d;
}

}  // namespace granflow::sim
