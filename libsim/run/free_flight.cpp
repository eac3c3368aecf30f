#include "libsim/run/free_flight.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "libsim/core/errors.hpp"
#include "libsim/core/units.hpp"
#include "libsim/run/flight_bounds.hpp"

namespace granflow::sim {

void FreeFlight::bind(const Setup& setup, State* state, const Accel* accel, Integrator* integrator, PairList* list) {
  setup_ = setup;
  state_ = state;
  accel_ = accel;
  integrator_ = integrator;
  list_ = list;
  reset();
}

void FreeFlight::reset() {
  const std::size_t n = state_->size();
  free_.assign(n, 0);
  since_.assign(n, 0);
  wake_.assign(n, kNever);
  pair_wake_.assign(n, kNever);
  is_active_.assign(n, 1);
  touched_.assign(n, 0);
  retry_.assign(n, 0);
  tries_from_ = 0;
  cause_of_.assign(n, 0);
  own_wake_.assign(n, kNever);
  own_cause_.assign(n, WakeCause::base);
  guard_.assign(n, Guard{});
  n_free_ = 0;
  queue_.clear();
  full_rebuild_ = true;
  rebuild_active();
  set_frame(0.0, 0.0, state_->step);
  if (list_) {
    list_->build(*state_);
    rebuild_adjacency();
  }
}

void FreeFlight::set_frame(double ux, double uy, std::int64_t s) {
  frame_u_.assign({ux, uy});
  frame_step_.assign({s});
}

[[gnu::always_inline]] inline void FreeFlight::displacement(std::size_t i, double x, double y, std::int64_t s, double& ex, double& ey) const {
  // x - x_ref lies in (-L, L) and the folded drift in [-L/2, L/2]: one wrap each way.
  double sx, sy;
  frame_shift(s, sx, sy);
  ex = wrap_dx(x - list_->x_ref()[i] - sx, setup_.L);
  ey = y - list_->y_ref()[i] - sy;
}

// Inlined where it is asked every step for every active disk (after_step):
// most of them touched something, and the call cost more than the test.
[[gnu::always_inline]] inline bool FreeFlight::can_try(std::size_t i, std::int64_t s) const {
  if (touched_[i] || free_[i] || !is_active_[i] || s < retry_[i]) return false;  // the cheap tests first
  return integrator_->in_free_flight(i, setup_.g, setup_.dt);
}

void FreeFlight::restore() {
  const std::size_t n = state_->size();
  if (retry_.size() != n) retry_.assign(n, 0);
  tries_from_ = 0;  // a window restored lives on in retry_ alone: every try is looked at, and fails until its end
  own_wake_.assign(n, kNever);
  own_cause_.assign(n, WakeCause::base);
  guard_.assign(n, Guard{});
  const std::int64_t now = state_->step;
  for (std::size_t i = 0; i < n; ++i) {  // a damaged checkpoint must not send a disk back in time
    if (free_[i] != 0 && free_[i] != 1)
      throw InputError("flight/free[" + std::to_string(i) + "] = " + std::to_string(free_[i]) + " is not 0 or 1 (damaged checkpoint)");
    if (free_[i] && (cause_of_[i] < 0 || cause_of_[i] >= static_cast<std::int8_t>(WakeCause::count)))
      throw InputError("flight/cause[" + std::to_string(i) + "] = " + std::to_string(cause_of_[i]) +
                       " names no cause of a wake (damaged checkpoint)");
    if (free_[i] && (since_[i] < 0 || since_[i] > now || wake_[i] < now))
      throw InputError("flight/since or flight/wake of disk " + std::to_string(i + 1) +
                       " lies outside the run's present (damaged checkpoint)");
  }
  if (pair_wake_.size() != n)
    throw InputError("flight/pair_wake holds " + std::to_string(pair_wake_.size()) + " values for " +
                     std::to_string(n) + " disks (damaged checkpoint)");
  for (std::size_t i = 0; i < n; ++i)  // a wake is no later than its pairs' least
    if (free_[i] && pair_wake_[i] < wake_[i])
      throw InputError("flight/pair_wake of disk " + std::to_string(i + 1) +
                       " is before its wake (damaged checkpoint)");
  if (frame_u_.size() != 2 || frame_step_.size() != 1 || !std::isfinite(frame_u_[0]) ||
      !std::isfinite(frame_u_[1]) || frame_step_[0] < 0 || frame_step_[0] > now)
    throw InputError("flight/frame or flight/frame_step is not a drift velocity and a past step (damaged checkpoint)");
  is_active_.assign(n, 1);
  touched_.assign(n, 0);
  n_free_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!free_[i]) continue;
    own_limit(i, since_[i]);  // from the state it was first computed from
    is_active_[i] = 0;
    ++n_free_;
  }
  refill_queue();
  full_rebuild_ = true;
  rebuild_active();
  if (list_) rebuild_adjacency();
}

void FreeFlight::collect_arrays(std::vector<NamedArray>& out) {
  out.push_back({"flight/free", &free_});
  out.push_back({"flight/frame", &frame_u_});
  out.push_back({"flight/frame_step", &frame_step_});
  out.push_back({"flight/since", &since_});
  out.push_back({"flight/wake", &wake_});
  out.push_back({"flight/pair_wake", &pair_wake_});
  out.push_back({"flight/retry", &retry_});
  out.push_back({"flight/cause", &cause_of_});
}

void FreeFlight::rebuild_active() {
  // The list stays in index order (the order forces are summed in). After a
  // step only a few disks changed: drop the freed ones, merge the woken ones.
  if (!active_dirty_ && !woken_.empty()) active_dirty_ = true;
  if (full_rebuild_) {
    active_.clear();
    for (std::size_t i = 0; i < free_.size(); ++i)
      if (!free_[i]) active_.push_back(static_cast<std::uint32_t>(i));
  } else {
    std::erase_if(active_, [&](std::uint32_t i) { return free_[i] != 0; });
    std::sort(woken_.begin(), woken_.end());
    const std::size_t mid = active_.size();
    for (std::uint32_t i : woken_)
      if (!free_[i]) active_.push_back(i);
    std::inplace_merge(active_.begin(), active_.begin() + static_cast<std::ptrdiff_t>(mid), active_.end());
    active_.erase(std::unique(active_.begin(), active_.end()), active_.end());
  }
  woken_.clear();
  full_rebuild_ = false;
  active_dirty_ = false;
  ++active_version_;
}

void FreeFlight::rebuild_adjacency() {
  // The list holds each pair once, under the smaller index; the schedule needs
  // every disk's neighbours on both sides.
  const std::size_t n = state_->size();
  // Each disk's row comes out in increasing index: the owners below it (met
  // in the list's order), then its own row. One loop over the entries, not
  // one per row: rows hold a few entries each, and a loop per row branched
  // on every row's length.
  const std::size_t pairs = list_->neighbour().size();
  const std::uint32_t* __restrict nbr = list_->neighbour().data();
  const std::uint32_t* __restrict own = list_->owner().data();
  adj_start_.assign(n + 1, 0);
  guard_.assign(n, Guard{});  // new neighbours
  if (list_->row_start().size() != n + 1 || list_->owner().size() != pairs) return;
  for (std::size_t e = 0; e < pairs; ++e) {
    ++adj_start_[own[e] + 1];
    ++adj_start_[nbr[e] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) adj_start_[i + 1] += adj_start_[i];
  adj_.resize(adj_start_[n]);
  scratch_.assign(adj_start_.begin(), adj_start_.end() - 1);
  for (std::size_t e = 0; e < pairs; ++e) {
    adj_[scratch_[own[e]]++] = nbr[e];
    adj_[scratch_[nbr[e]]++] = own[e];
  }
  list_builds_seen_ = list_->builds();
}

[[gnu::always_inline]] inline void FreeFlight::kinematics(std::size_t i, std::int64_t s, double& x, double& y, double& vx, double& vy) const {
  x = state_->x[i];
  y = state_->y[i];
  vx = state_->vx[i];
  vy = state_->vy[i];
  if (!free_[i]) return;
  const double tau = static_cast<double>(s - since_[i]) * setup_.dt;
  parabola(x, vx, setup_.g[0], tau);  // the same expression as the wake's jump
  parabola(y, vy, setup_.g[1], tau);
}

void FreeFlight::fill_view(State& view, std::int64_t s) const {
  view = *state_;
  view.step = s;
  if (n_free_ == 0) return;
  const bool spin = view.has_spin();
  for (std::size_t i = 0; i < free_.size(); ++i) {
    if (!free_[i]) continue;
    kinematics(i, s, view.x[i], view.y[i], view.vx[i], view.vy[i]);
    if (spin) {
      const double tau = static_cast<double>(s - since_[i]) * setup_.dt;
      double omega = view.omega[i];
      parabola(view.phi[i], omega, 0.0, tau);
    }
  }
}

[[gnu::always_inline]] inline double FreeFlight::list_reach(double speed) const {
  return list_reach_of(0.5 * setup_.skin, setup_.dt, speed);
}

bool FreeFlight::list_due() const {
  if (!list_) return false;
  const ListCheck c = list_check(state_->step);
  if (!c.valid) return true;  // a list of other disks, or one built since the neighbour table
  const double *x = state_->x.data(), *y = state_->y.data(), *vx = state_->vx.data(), *vy = state_->vy.data();
  for (std::uint32_t i : active_)
    if (c.outside(i, x[i], y[i], vx[i], vy[i])) return true;
  return false;
}

void FreeFlight::rebuild_list(std::int64_t s) {
  State& view = view_;
  fill_view(view, s);
  // The list's frame drifts with the mean velocity: what invalidates a list is
  // disks moving relative to one another, and in a flow they move together.
  double ux = 0.0, uy = 0.0;
  for (std::size_t i = 0; i < view.size(); ++i) {
    ux += view.vx[i];
    uy += view.vy[i];
  }
  const double n = static_cast<double>(std::max<std::size_t>(view.size(), 1));
  set_frame(ux / n, uy / n, s);
  list_->build(view);
  ++counters_.list_builds;
  rebuild_adjacency();
  // Every free disk's wake afresh: its own limits are kept, the list's is new,
  // and of its pairs only those new to the list are solved (a pair limit
  // depends on the two parabolas alone, so the others in pair_wake_ hold).
  // The queue is refilled after the pass: one event per free disk, at its new wake.
  blocked_.assign(free_.size(), 0);
  for (std::size_t i = 0; i < free_.size(); ++i)
    if (free_[i]) wake_[i] = kNever;
  // Pass 1: the pairs new to the list with a free disk i in them. A pair of
  // free disks is solved once, from the lower index; a pair with an active
  // disk j is looked at as a try would: j close by blocks i, unless j can fly
  // now too. Each pair's outcome is a min or a mark, so their order is free.
  const auto& from = list_->continued_from();
  const std::uint32_t* own = list_->owner().data();
  const std::uint32_t* nbr = list_->neighbour().data();
  for (std::size_t e = 0; e < from.size(); ++e) {
    if (from[e] >= 0) continue;  // listed before: guarded or limited already
    const std::uint32_t lo = own[e], hi = nbr[e];
    if (!free_[lo] && !free_[hi]) continue;
    const std::uint32_t i = free_[lo] ? lo : hi, j = free_[lo] ? hi : lo;
    const double rx = wrap_dx(view.x[j] - view.x[i], setup_.L), ry = view.y[j] - view.y[i];
    const std::int64_t k = pair_steps(rx, ry, view.vx[j] - view.vx[i], view.vy[j] - view.vy[i]);
    const std::int64_t w = k >= kNever ? kNever : s + k;
    if (!free_[j]) {
      const double speed = std::sqrt(view.vx[i] * view.vx[i] + view.vy[i] * view.vy[i]);
      const double gap = std::sqrt(rx * rx + ry * ry) - kDiameter;
      if (gap >= 2.0 * margin(j, speed)) continue;
      if (!can_try(j, s)) {
        blocked_[i] = 1;
        continue;
      }
      pair_wake_[i] = std::min(pair_wake_[i], w);
      continue;
    }
    pair_wake_[i] = std::min(pair_wake_[i], w);
    pair_wake_[j] = std::min(pair_wake_[j], w);
  }
  // Pass 2: each free disk's wake, the same precedence of causes as a try.
  defer_queue_ = true;
  for (std::size_t i = 0; i < free_.size(); ++i) {
    if (!free_[i]) continue;
    std::int64_t w = own_wake_[i];
    WakeCause why = own_cause_[i];
    const std::int64_t k_list = list_steps(i, view.x[i], view.y[i], view.vx[i], view.vy[i], s);
    if (k_list < kNever && s + k_list < w) {
      w = s + k_list;
      why = WakeCause::list;
    }
    if (pair_wake_[i] < w) {
      w = pair_wake_[i];
      why = WakeCause::free_pair;
    }
    if (blocked_[i] || w <= s) {  // due now: woken below with the others
      set_wake(i, s, WakeCause::rebuild);
      continue;
    }
    set_wake(i, w, why);
  }
  defer_queue_ = false;
  refill_queue();
  for (std::size_t i = 0; i < free_.size(); ++i)
    if (free_[i] && wake_[i] <= s) wake(i, s, cause_of(i));
}

bool FreeFlight::move_list_ref(std::size_t i, std::int64_t s) {
  if (list_->rows() != state_->size() || list_builds_seen_ != list_->builds() || adj_start_.empty()) return false;
  const double L = setup_.L;
  double x, y, vx, vy, sx, sy;
  kinematics(i, s, x, y, vx, vy);
  frame_shift(s, sx, sy);
  double xr = x - sx;  // where the frame puts it at the build
  xr -= L * std::floor(xr / L);
  const double yr = y - sy;
  if (!(xr >= 0.0 && xr < L) || !std::isfinite(yr)) return false;
  const double c2 = list_->cutoff() * list_->cutoff();
  const double *__restrict X = list_->x_ref().data(), *__restrict Y = list_->y_ref().data();
  // A reference within the cutoff that i is not listed with: a rebuild lists it.
  const auto* b = adj_.data() + adj_start_[i];
  const auto* e = adj_.data() + adj_start_[i + 1];
  auto unlisted = [&](std::uint32_t j) {
    const double dx = wrap_dx(xr - X[j], L), dy = yr - Y[j];
    return j != i && dx * dx + dy * dy < c2 && std::find(b, e, j) == e;
  };
  if (list_->indexes_refs()) {  // many disks: only those in the columns near xr
    bool found = false;
    list_->for_each_ref_near(xr, [&](std::uint32_t j) { found = found || unlisted(j); });
    if (found) return false;
  } else {
    // Few disks: first only how many references lie that near (a branch-free
    // pass, it vectorises), mostly none but i's own.
    const std::size_t n = state_->size();
    std::size_t near = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = wrap_dx(xr - X[j], L), dy = yr - Y[j];
      near += dx * dx + dy * dy < c2;
    }
    {  // i's own reference (it moved skin/2 at most) is among them
      const double dx = wrap_dx(xr - X[i], L), dy = yr - Y[i];
      near -= dx * dx + dy * dy < c2;
    }
    if (near > static_cast<std::size_t>(e - b)) return false;  // more than it has listed: one is not
    if (near > 0)
      for (std::uint32_t j = 0; j < n; ++j)
        if (unlisted(j)) return false;
  }
  list_->move_ref(i, xr, yr);
  ++counters_.list_moves;
  return true;
}

[[gnu::always_inline]] inline double FreeFlight::margin(std::size_t a, double speed_free) const {
  // How near an active disk may come to a free one before the free one is
  // stepped: four steps of their closing speed and of the active disk's
  // acceleration, and at least 1e-4 d.
  const double dt = setup_.dt;
  // 1-norms: no smaller than the speeds, and no square root per neighbour.
  const double va = std::abs(state_->vx[a]) + std::abs(state_->vy[a]);
  const double aa = std::abs(accel_->ax[a]) + std::abs(accel_->ay[a]);
  return 1e-4 * kDiameter + 4.0 * dt * (va + speed_free) + 4.0 * dt * dt * aa;
}

namespace {
std::int64_t to_steps(double time, double dt) {
  const double k = std::floor(time / dt) - 1.0;  // one step short: round-off at the limit
  return k > 1e15 ? FreeFlight::kNever : static_cast<std::int64_t>(k);
}
}  // namespace

void FreeFlight::own_limit(std::size_t i, std::int64_t s, double base_until) {
  // The disk's own limits, which no other disk changes: its half of the box
  // (crossings and wraps are found by stepping) and the base. Kept for its
  // flight, so a rebuild of the pair list recomputes only the pair limits.
  // The base's is looked for up to base_until at most: the search ends at
  // its limit (the same bound) or, past it, with none.
  const double dt = setup_.dt, g_x = setup_.g[0], g_y = setup_.g[1];
  double x, y, vx, vy;
  kinematics(i, s, x, y, vx, vy);
  const double x_f = setup_.x_f;
  const double lo = x < x_f ? 0.0 : x_f, hi = x < x_f ? x_f : setup_.L;
  double t = std::min(first_root(0.5 * g_x, vx, x - lo), first_root(-0.5 * g_x, -vx, hi - x));
  own_cause_[i] = WakeCause::half_box;
  if (setup_.base) {  // the first possible touch of a glued disk, looked for within the box limit
    const double t_base = first_base_touch(x, y, vx, vy, g_x, g_y, setup_.base_spacing, dt, std::min(t, base_until));
    if (t_base < t) {
      t = t_base;
      own_cause_[i] = WakeCause::base;
    }
  }
  const std::int64_t k_own = to_steps(t, dt);
  own_wake_[i] = k_own >= kNever ? kNever : s + k_own;
}

std::int64_t FreeFlight::pair_steps(double rx, double ry, double wx, double wy) const {
  // Two free disks under one gravity: straight lines relative to each other.
  constexpr double reach2 = (kDiameter + 1e-6) * (kDiameter + 1e-6);
  return to_steps(first_root(wx * wx + wy * wy, 2.0 * (rx * wx + ry * wy), rx * rx + ry * ry - reach2), setup_.dt);
}

std::int64_t FreeFlight::list_steps(std::size_t i, double x, double y, double vx, double vy, std::int64_t s) const {
  // The pair list's validity: a bound on the displacement from the build
  // position relative to the list's frame (|e + w h + g h^2 / 2| with w the
  // velocity relative to the frame).
  const double g = std::sqrt(setup_.g[0] * setup_.g[0] + setup_.g[1] * setup_.g[1]);
  double ex, ey;
  displacement(i, x, y, s, ex, ey);
  const double d0 = std::sqrt(ex * ex + ey * ey);
  const double wx = vx - frame_u_[0], wy = vy - frame_u_[1], w = std::sqrt(wx * wx + wy * wy);
  return to_steps(first_root(-0.5 * g, -w, list_reach(w) - d0), setup_.dt);
}

void FreeFlight::limit_pair(std::size_t j, std::int64_t w) {
  pair_wake_[j] = std::min(pair_wake_[j], w);
  set_wake(j, w, WakeCause::free_pair);
}

std::int64_t FreeFlight::horizon(std::size_t i, std::int64_t s, bool& blocked) {
  // The last step up to which disk i, flying freely from step s, touches
  // nothing and needs nothing; pair limits with free neighbours go to scratch_
  // as (j, steps) for the caller to apply to j as well, and their least (with
  // those of active neighbours that can fly now) to pair_k_.
  scratch_.clear();
  blocked = false;
  pair_k_ = kNever;
  double x, y, vx, vy;
  kinematics(i, s, x, y, vx, vy);
  const bool listed = list_ && !adj_start_.empty();
  const double L = setup_.L, speed = std::sqrt(vx * vx + vy * vy);
  // Neighbours first: an active one close by blocks the flight, and that is
  // the usual reason a try fails, so the base's limit is not looked for then.
  std::int64_t k_pairs = kNever;
  if (listed) {
    for (std::uint32_t e = adj_start_[i]; e < adj_start_[i + 1]; ++e) {
      const std::uint32_t j = adj_[e];
      double xj, yj, vxj, vyj;
      kinematics(j, s, xj, yj, vxj, vyj);
      const double rx = wrap_dx(xj - x, L), ry = yj - y;
      if (!free_[j]) {
        const double gap = std::sqrt(rx * rx + ry * ry) - kDiameter;
        if (gap >= 2.0 * margin(j, speed)) continue;  // twice the waking margin: no flapping
        // Close to an active disk. If that one can fly now too (two disks
        // just parted), the pair's relative motion is a straight line as for
        // two free disks; should it stay active, the per-step check guards.
        if (!can_try(j, s)) {
          blocked = true;
          return s;
        }
      }
      const std::int64_t kij = pair_steps(rx, ry, vxj - vx, vyj - vy);
      k_pairs = std::min(k_pairs, kij);
      if (!free_[j]) continue;  // its own try takes this pair's limit from i
      scratch_.push_back(j);
      scratch_.push_back(static_cast<std::uint32_t>(std::min<std::int64_t>(kij, 0xffffffffLL)));
    }
  }
  pair_k_ = k_pairs;
  // The pair list's validity: a bound on the displacement from the build
  // position relative to the list's frame (|e + w h + g h^2 / 2| with w the
  // velocity relative to the frame).
  const std::int64_t k_list = listed ? list_steps(i, x, y, vx, vy, s) : kNever;
  if (!free_[i]) {  // a free disk keeps the one from its freeing
    // A try that its pairs or the list already make short fails whatever its
    // own limits; of those it needs only whether they end the flight at once
    // (then the try is blocked), that is within a step: the base is looked
    // for up to two. The base's search (conservative advancement, up to 48
    // passes) was the costliest part of such a try. An active disk's own
    // limits are read only by its try, so the short look leaves nothing stale.
    const bool fails = std::min(k_list, k_pairs) < kMinHorizon;
    own_limit(i, s, fails ? 2.0 * setup_.dt : std::numeric_limits<double>::infinity());
  }
  cause_ = own_cause_[i];
  std::int64_t k = own_wake_[i] >= kNever ? kNever : own_wake_[i] - s;
  if (listed) {
    if (k_list < k) {
      k = k_list;
      cause_ = WakeCause::list;
    }
    if (k_pairs < k) {
      k = k_pairs;
      cause_ = WakeCause::free_pair;
    }
  }
  if (k < 0) {
    blocked = true;
    return s;
  }
  return k >= kNever ? kNever : s + k;
}

void FreeFlight::set_wake(std::size_t i, std::int64_t w, WakeCause why) {
  if (w >= wake_[i]) return;
  wake_[i] = w;
  cause_of_[i] = static_cast<std::int8_t>(why);
  if (!defer_queue_) queue_event(w, i);
}

void FreeFlight::try_free(std::size_t i, std::int64_t s) {
  bool blocked = false;
  const std::int64_t w = horizon(i, s, blocked);
  ++counters_.tries;
  if (blocked || w - s < kMinHorizon) {
    ++(blocked ? counters_.tries_blocked : counters_.tries_short);
    const std::int64_t wait = blocked ? 2 * kRetryAfter : kRetryAfter;
    retry_[i] = (s / wait + 1) * wait;  // on the common clock (kRetryAfter)
    return;
  }
  integrator_->enter_free_flight(i);
  free_[i] = 1;
  since_[i] = s;
  wake_[i] = kNever;
  take_plan(i, s, w, false);
  is_active_[i] = 0;
  ++n_free_;
  active_dirty_ = true;
  ++counters_.frees;
  if (!adj_start_.empty())  // a new free neighbour for each of its neighbours
    for (std::uint32_t e = adj_start_[i]; e < adj_start_[i + 1]; ++e) guard_[adj_[e]].step = -1;
}

void FreeFlight::take_plan(std::size_t i, std::int64_t s, std::int64_t w, bool queued) {
  defer_queue_ = queued;  // an event of i already queued re-arms at w
  set_wake(i, w, cause_);
  defer_queue_ = false;
  pair_wake_[i] = pair_k_ >= kNever ? kNever : s + pair_k_;  // all its pairs, solved afresh
  for (std::size_t k = 0; k + 1 < scratch_.size(); k += 2) limit_pair(scratch_[k], s + scratch_[k + 1]);
}

void FreeFlight::wake(std::size_t i, std::int64_t s, WakeCause why) {
  ++counters_.wakes_by[static_cast<std::size_t>(why)];
  integrator_->advance_free(i, s - since_[i], setup_.dt, setup_.g);
  free_[i] = 0;
  wake_[i] = kNever;
  pair_wake_[i] = kNever;
  is_active_[i] = 1;
  --n_free_;
  woken_.push_back(static_cast<std::uint32_t>(i));
  guard_[i].step = -1;
  active_dirty_ = true;
  ++counters_.wakes;
}

void FreeFlight::queue_event(std::int64_t step, std::size_t i) {
  ++counters_.queue_pushes;
  queue_.push({step, static_cast<std::uint32_t>(i)});
}

void FreeFlight::refill_queue() {
  queue_.refill(free_, wake_);
  counters_.queue_pushes += static_cast<std::int64_t>(queue_.heap.size());
}

bool FreeFlight::settle_top() {
  // Each free disk has a queued event no later than its wake: events of disks
  // no longer free, or superseded by an earlier one, are dropped; an event
  // whose disk's wake has moved later goes back in at that wake.
  while (!queue_.empty()) {
    const Event e = queue_.top();
    if (free_[e.disk] && wake_[e.disk] == e.step) return true;
    queue_.pop();
    if (free_[e.disk] && wake_[e.disk] > e.step) {
      ++counters_.queue_rearms;
      queue_event(wake_[e.disk], e.disk);
    }
  }
  return false;
}

std::int64_t FreeFlight::next_wake() { return settle_top() ? queue_.top().step : kNever; }

void FreeFlight::wake_events_due(std::int64_t s) {
  // Stale events are settled only when they come up.
  while (!queue_.empty() && queue_.top().step <= s && settle_top()) {
    const Event e = queue_.top();
    if (e.step > s) break;
    if (cause_of(e.disk) == WakeCause::list && list_) {
      // A free disk about to leave the list's reach. Mostly its reference
      // alone can move, and only its own wake is computed again; else the
      // list is rebuilt (with every disk where it is now) rather than the
      // disk stepped: the rebuild computes every free disk's wake afresh and
      // wakes those it must. Either way the event stays queued: no later than
      // the disk's new wake, it is put back there (or dropped) by settle_top.
      if (move_list_ref(e.disk, s)) {
        wake_[e.disk] = kNever;
        bool blocked = false;
        const std::int64_t w = horizon(e.disk, s, blocked);
        if (blocked || w <= s) {
          queue_.pop();
          wake(e.disk, s, WakeCause::rebuild);
          continue;
        }
        take_plan(e.disk, s, w, true);
        continue;
      }
      rebuild_list(s);
      continue;
    }
    queue_.pop();
    wake(e.disk, s, cause_of(e.disk));
  }
}

void FreeFlight::follow_list() {
  if (list_ && list_builds_seen_ != list_->builds()) {  // built by the pair term's own rule: a frame at rest
    set_frame(0.0, 0.0, state_->step);
    rebuild_adjacency();
  }
}

[[gnu::always_inline]] inline double FreeFlight::waking_reach(double margin_a, double v1_free) const {
  return kDiameter + margin_a + 4.0 * setup_.dt * v1_free;
}

[[gnu::always_inline]] inline bool FreeFlight::guard_holds(std::uint32_t a, std::int64_t s) const {
  const Guard& g = guard_[a];
  if (g.step < 0) return false;
  if (g.left_0 == std::numeric_limits<double>::infinity()) return true;  // no free neighbour to come near
  // Every free neighbour j: |r_aj| >= d + clearance - |dr_a| - |dr_j|, with
  // |dr_j| <= |v_j|_1 tau + |g|_1 tau^2 / 2 on its parabola, and its reach in
  // check_free_neighbours uses |v_j|_1 <= v1 + |g|_1 tau. If what is left
  // exceeds that reach for the largest |v_j|_1, the check would wake nothing.
  const double tau = static_cast<double>(s - g.step) * setup_.dt;
  const double left = g.left_0 - (g.rate + g.curve * tau) * tau - margin(a, 0.0);
  const double dx = wrap_dx(state_->x[a] - g.x, setup_.L), dy = state_->y[a] - g.y;
  return left > 0.0 && dx * dx + dy * dy < (1.0 - 1e-9) * left * left;
}

void FreeFlight::check_free_neighbours(std::uint32_t a, std::int64_t s) {
  const double L = setup_.L;
  const double xa = state_->x[a], ya = state_->y[a];
  const double m_a = margin(a, 0.0);
  Guard& g = guard_[a];
  double least_r2 = std::numeric_limits<double>::infinity(), v1_most = 0.0;
  for (std::uint32_t e = adj_start_[a]; e < adj_start_[a + 1]; ++e) {
    const std::uint32_t j = adj_[e];
    if (!free_[j]) continue;
    double xj, yj, vxj, vyj;
    kinematics(j, s, xj, yj, vxj, vyj);
    const double rx = wrap_dx(xj - xa, L), ry = yj - ya, r2 = rx * rx + ry * ry;
    const double v1 = std::abs(vxj) + std::abs(vyj);  // |v|_1 >= |v|
    const double reach = waking_reach(m_a, v1);
    if (r2 < reach * reach) {
      wake(j, s, WakeCause::near_active);
      continue;
    }
    least_r2 = std::min(least_r2, r2);
    v1_most = std::max(v1_most, v1);
  }
  // The guard's bound (guard_holds): clearance - (v1 + g1 tau / 2) tau - m_a
  // - 4 dt (v1 + g1 tau), waking_reach's terms with m_a the margin then.
  const double clearance = std::sqrt(least_r2) - kDiameter, per_speed = 4.0 * setup_.dt;
  const double g1 = std::abs(setup_.g[0]) + std::abs(setup_.g[1]);
  g = {s, xa, ya, clearance - per_speed * v1_most, v1_most + per_speed * g1, 0.5 * g1};  // wake() above cleared only the woken disks' guards
}

FreeFlight::GuardAudit FreeFlight::audit_guards() const {
  GuardAudit out;
  if (!list_ || adj_start_.empty()) return out;
  const std::int64_t s = state_->step;
  for (std::uint32_t a : active_) {
    if (!is_active_[a] || !guard_holds(a, s)) continue;
    ++out.held;
    const double m_a = margin(a, 0.0);
    for (std::uint32_t e = adj_start_[a]; e < adj_start_[a + 1]; ++e) {
      const std::uint32_t j = adj_[e];
      if (!free_[j]) continue;
      double xj, yj, vxj, vyj;
      kinematics(j, s, xj, yj, vxj, vyj);
      const double rx = wrap_dx(xj - state_->x[a], setup_.L), ry = yj - state_->y[a];
      const double reach = waking_reach(m_a, std::abs(vxj) + std::abs(vyj));
      out.missed += rx * rx + ry * ry < reach * reach;
    }
  }
  return out;
}

std::size_t FreeFlight::audit_free_pairs() const {
  const std::int64_t s = state_->step;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < free_.size(); ++i) {
    if (!free_[i]) continue;
    double xi, yi, vxi, vyi;
    kinematics(i, s, xi, yi, vxi, vyi);
    for (std::size_t j = i + 1; j < free_.size(); ++j) {
      if (!free_[j]) continue;
      double xj, yj, vxj, vyj;
      kinematics(j, s, xj, yj, vxj, vyj);
      const double rx = wrap_dx(xj - xi, setup_.L), ry = yj - yi, wx = vxj - vxi, wy = vyj - vyi;
      const double t = first_root(wx * wx + wy * wy, 2.0 * (rx * wx + ry * wy), rx * rx + ry * ry - kDiameter * kDiameter);
      if (!(t < 1e15)) continue;
      const std::int64_t last_before = s + static_cast<std::int64_t>(std::floor(t / setup_.dt));
      bad += std::min(wake_[i], wake_[j]) > last_before;
    }
  }
  return bad;
}

void FreeFlight::after_step(std::int64_t s, ListState list) {
  // 1. The pair list, with every disk where it is now. With every disk active
  // the pair term keeps it by its own rule (skin/2); only the neighbour table
  // follows.
  if (n_free_ == 0 && list_) {
    follow_list();
  } else if (list == ListState::out || (list == ListState::unknown && list_due())) {
    rebuild_list(s);
  }
  // 2. Free disks an active one comes near.
  if (n_free_ > 0 && list_ && !adj_start_.empty())
    for (std::uint32_t a : active_)
      if (is_active_[a] && !guard_holds(a, s)) check_free_neighbours(a, s);
  // 3. Wakes that are due.
  wake_due(s);
  // 4. Active disks that can fly (none inside a dense window: each one's retry is its end).
  if (s >= tries_from_)
    for (std::uint32_t i : active_)
      if (can_try(i, s)) try_free(i, s);
  if (active_dirty_) rebuild_active();
  // 5. A dense flow is cheaper stepped whole.
  const std::size_t n = free_.size();
  if (n_free_ > 0 && n >= kDenseMin && 3 * active_.size() > n) step_all_for_a_while(s);
}

void FreeFlight::step_all_for_a_while(std::int64_t s) {
  for (std::size_t i = 0; i < free_.size(); ++i)
    if (free_[i]) wake(i, s, WakeCause::dense);
  const std::int64_t next = (s / kDenseSteps + 1) * kDenseSteps;
  for (auto& r : retry_) r = std::max(r, next);
  tries_from_ = next;
  rebuild_active();
}

}  // namespace granflow::sim
