#pragma once
// Free flight in one jump. In dilute flow almost every disk touches nothing
// almost all the time, and a disk that touches nothing moves on a parabola
// under gravity: stepping it is wasted work. The schedule keeps each disk
// either active (stepped by the integrator as always) or free: its state
// arrays then hold its position and velocity at the step it was freed
// (`since`), and it is carried along the parabola only when something needs it.
//
// A disk is freed when it touched nothing this step, its integrator state is
// that of free flight (Integrator::in_free_flight) and nothing can touch it for
// at least kMinHorizon steps. Its wake step is the first of:
//   - it would leave its half of the box ([0, x_f) or [x_f, L)): crossings of
//     x_f and wraps at 0 / L are then detected by stepping, as always;
//   - it could touch a glued disk of the base (first_base_touch: a
//     conservative advancement, never later than the touch);
//   - it could have moved skin/2 from where the pair list was built (in the
//     list's drifting frame): then its reference moves, or the list is rebuilt;
//   - it would come within d of another free disk: two free disks under the
//     same gravity move in a straight line relative to each other, so that time
//     is the root of a quadratic.
// Every step, each active disk checks its listed neighbours that are free and
// wakes any that is within a margin of it (a few steps of their closing speed),
// unless its guard proves that none can be (Guard, below).
// A woken disk is stepped from then on, so every contact is integrated exactly
// as without the schedule; what differs is round-off on the parabolas.
//
// Same scene and seed give the same bits: every decision depends on the state
// and the step only (never on the wall clock), disks are visited in index
// order, and the schedule's arrays go into checkpoints.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iterator>
#include <limits>
#include <span>
#include <vector>

#include "libsim/core/units.hpp"
#include "libsim/forces/force_term.hpp"
#include "libsim/integrate/integrator.hpp"
#include "libsim/neighbor/pair_list.hpp"
#include "libsim/state/named_array.hpp"
#include "libsim/state/state.hpp"

namespace granflow::sim {

// Why a free disk was woken: what ended its flight. The bench prints these so
// a user sees which bound keeps disks stepped.
enum class WakeCause : std::uint8_t {
  base,         // came down to the bumps' envelope, or could have covered the gap to a bump
  half_box,     // leaves its half of the box (crossing of x_f, wrap at 0 / L)
  list,         // could have moved skin/2 from the pair list's build position (the list is rebuilt, no wake)
  free_pair,    // could touch another free disk
  near_active,  // an active disk came within the margin
  rebuild,      // nothing free left after a rebuild of the pair list
  dense,        // most disks active: every disk is stepped for a while (FreeFlight::kDenseSteps)
  count
};
inline constexpr const char* kWakeCauseNames[] = {"base",        "half_box", "list", "free_pair",
                                                  "near_active", "rebuild",  "dense"};
static_assert(std::size(kWakeCauseNames) == static_cast<std::size_t>(WakeCause::count));

struct FlightCounters {
  std::int64_t active_disk_steps = 0;   // disk-steps integrated by stepping
  std::int64_t contact_disk_steps = 0;  // of those, disk-steps in contact (outside dense windows)
  // Inside a dense window contact is read only on every
  // Run::kWindowContactEvery-th step (Run::step_active says why).
  std::int64_t window_disk_steps = 0;          // of active_disk_steps, inside dense windows
  std::int64_t window_sampled_disk_steps = 0;  // of those, on the steps contact was read
  std::int64_t window_sampled_contact_disk_steps = 0;
  // Disk-steps in contact since `before` (a copy taken earlier): counted
  // outside dense windows, estimated inside them from the steps sampled.
  double contact_disk_steps_since(const FlightCounters& before) const {
    const auto sampled = static_cast<double>(window_sampled_disk_steps - before.window_sampled_disk_steps);
    const double window =
        sampled > 0 ? static_cast<double>(window_disk_steps - before.window_disk_steps) *
                          static_cast<double>(window_sampled_contact_disk_steps - before.window_sampled_contact_disk_steps) / sampled
                    : 0.0;
    return static_cast<double>(contact_disk_steps - before.contact_disk_steps) + window;
  }
  std::int64_t frees = 0, wakes = 0;    // transitions
  std::int64_t clock_jumps = 0;         // jumps of the clock with no disk active
  std::int64_t active_steps = 0;        // steps taken with at least one disk stepped
  std::int64_t whole_steps = 0;         // of those, of one or two disks taken whole (run/active_step.hpp)
  std::int64_t tries = 0;               // attempts to free a disk (a plan of its flight each)
  std::int64_t tries_blocked = 0;       // of those, failed: an active disk close by, or a limit already passed
  std::int64_t tries_short = 0;         // failed: the flight would end within kMinHorizon steps
  std::int64_t list_builds = 0;         // rebuilds of the pair list by the schedule
  std::int64_t list_moves = 0;          // list events met by moving one disk's reference instead
  std::int64_t queue_pushes = 0;        // events queued (a wake set or moved earlier, a refill after a rebuild)
  std::int64_t queue_rearms = 0;        // stale events put back at their disk's later wake
  std::int64_t wakes_by[static_cast<std::size_t>(WakeCause::count)] = {};
};

class FreeFlight {
 public:
  static constexpr std::int64_t kMinHorizon = 16;  // freeing costs about as much as this many steps
  // A disk that could not be freed is tried again at the next multiple of
  // kRetryAfter steps, or of 2 kRetryAfter when an active disk close by
  // blocked it (that one mostly stays a while). The multiples are a clock
  // common to all disks, so two disks that have just parted are tried at the
  // same step, where horizon() lets the one tried first pass the other (it
  // can fly now too). Each retried s + 8 on its own clock, they mostly missed
  // each other: in the clustered fig4 state 85% of the blocked tries were a
  // partner in free flight whose retry was not yet due (docs/performance.md).
  static constexpr std::int64_t kRetryAfter = 8;
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max() / 4;
  // A dense flow: when more than a third of the disks are active (a measured
  // break-even, docs/performance.md), the schedule costs more than it saves (an active disk is stepped through index lists, checked
  // against its free neighbours and tried again and again, where stepping every
  // disk runs in vectorised loops). Every disk is then woken and none is tried
  // before the next multiple of kDenseSteps, which retry_ holds: no state of
  // its own to checkpoint. kDenseMin: below this many disks, stepping all costs
  // about what stepping the active ones does, and a single disk must stay free.
  static constexpr std::int64_t kDenseSteps = 2048;
  static constexpr std::size_t kDenseMin = 8;

  struct Setup {
    double dt = 1e-4, L = 1.0, x_f = 0.5, skin = 0.3;
    bool base = true;                  // is there a base to come down on
    double base_spacing = 1.0;         // of its glued disks (at x = k spacing, y = 0)
    std::vector<double> g;             // free acceleration per integrator channel (x, y, phi)
  };

  void bind(const Setup& setup, State* state, const Accel* accel, Integrator* integrator, PairList* list);
  // Everything active (start of a run, adopt()).
  void reset();

  std::span<const std::uint32_t> active() const { return active_; }
  // Changes whenever the active list may have (a wake, a freeing, a reset):
  // while it does not, a caller may keep the list's span from one step to the next.
  std::uint64_t active_version() const { return active_version_; }
  const Setup& setup() const { return setup_; }
  std::size_t free_count() const { return n_free_; }
  // Inside a dense window at step s: every disk active, no try looked at.
  bool in_dense_window(std::int64_t s) const { return s < tries_from_ && n_free_ == 0; }
  // The first step after the dense window (tries are looked at again there).
  std::int64_t dense_window_end() const { return tries_from_; }
  const std::uint8_t* is_active() const { return is_active_.data(); }
  std::uint8_t* touched() { return touched_.data(); }
  bool is_free(std::size_t i) const { return free_[i] != 0; }
  // The earliest wake step among free disks (kNever if none).
  std::int64_t next_wake();

  // Disk i's position and velocity at step s (free: on its parabola; active: its arrays).
  void kinematics(std::size_t i, std::int64_t s, double& x, double& y, double& vx, double& vy) const;
  // Every disk at step s, written into `view` (a copy of the state).
  void fill_view(State& view, std::int64_t s) const;

  // Rebuilds the pair list with every disk at step s, then every free disk's wake.
  void rebuild_list(std::int64_t s);

  // Any x difference folded into [-L/2, L/2] (a frame's drift may exceed L).
  // Within (-L/2, L/2) the quotient rounds to at most 1/2 in size and
  // nearbyint to 0, so dx itself is the fold to the bit: no division there
  // (most calls, one a step).
  static double fold_dx(double dx, double L) {
    return std::abs(dx) < 0.5 * L ? dx : dx - L * std::nearbyint(dx / L);
  }
  // An x difference of two disks in (-L, L) to the nearest image.
  static double wrap_dx(double dx, double L) {
    dx = dx > 0.5 * L ? dx - L : dx;
    return dx < -0.5 * L ? dx + L : dx;
  }
  // Displacement from the build positions up to which the list stays valid for
  // the step after this one: skin/2 less a few steps' motion.
  static double list_reach_of(double half_skin, double dt, double speed) {
    return half_skin - 4.0 * speed * dt - 1e-3 * kDiameter;
  }
  // The test of the pair list's validity for the active disks at step s,
  // made in the caller's own pass over them (the step's wrap pass): valid is
  // false when there is no list to test, or it is due a rebuild anyway.
  struct ListCheck {
    bool valid = false;
    double L = 0, sx = 0, sy = 0, ux = 0, uy = 0, half_skin = 0, dt = 0;
    const double *xr = nullptr, *yr = nullptr;
    // Disk i (at x, y with v) has left the list's reach, or its numbers are bad.
    bool outside(std::size_t i, double x, double y, double vx, double vy) const {
      if (!valid) return false;
      const double dx = wrap_dx(x - xr[i] - sx, L), dy = y - yr[i] - sy;
      const double speed = std::abs(vx - ux) + std::abs(vy - uy);  // >= |v - u|: no square root per disk
      const double reach = list_reach_of(half_skin, dt, speed);
      return !(dx * dx + dy * dy < reach * reach) || reach <= 0.0;  // NaN too
    }
  };
  ListCheck list_check(std::int64_t s) const;  // inline below: the stepping loop asks it every step
  // What the caller's pass found: unknown (after_step tests the list itself),
  // an active disk out of the list's reach, or every one within it.
  enum class ListState { unknown, out, within };

  // After the step to s: wake free disks that an active one approaches, then
  // those whose wake step has come, then free the active disks that can fly.
  void after_step(std::int64_t s, ListState list = ListState::unknown);
  // after_step when no disk is free and every disk touched something: only
  // the neighbour table follows the pair term's own rebuilds.
  void follow_list();
  // All free disks (wakes with no active disk), up to step s.
  void wake_due(std::int64_t s) {
    // Every free disk has an event queued no later than its wake, so a top
    // after s (stale or not) means nothing is due: most steps stop at this
    // compare, made inline (out of line, the call cost fig2 1.4%).
    if (!queue_.empty() && queue_.top().step <= s) wake_events_due(s);
    if (active_dirty_) rebuild_active();
  }
  void wake(std::size_t i, std::int64_t s, WakeCause why);
  // Most disks active: wake every free one, and try none before the next multiple of kDenseSteps.
  void step_all_for_a_while(std::int64_t s);

  // For tests: the active disks whose guard holds at step s (the state's
  // step), and of their free neighbours those the check it skips would wake.
  struct GuardAudit {
    std::size_t held = 0, missed = 0;
  };
  GuardAudit audit_guards() const;
  // For tests: the pairs of free disks (all pairs, listed or not) that could
  // touch, on their parabolas, before either is woken.
  std::size_t audit_free_pairs() const;

  // For tests: events queued now (stale ones included).
  std::size_t queued() const { return queue_.heap.size(); }
  const FlightCounters& counters() const { return counters_; }
  FlightCounters& counters() { return counters_; }
  void collect_arrays(std::vector<NamedArray>& out);
  // After collect_arrays' vectors were filled from a checkpoint.
  void restore();

 private:
  struct Event {
    std::int64_t step;
    std::uint32_t disk;
    bool operator>(const Event& o) const { return step != o.step ? step > o.step : disk > o.disk; }
  };
  // Sets cause_ to the bound that ends the flight, pair_k_ to its pairs' least.
  std::int64_t horizon(std::size_t i, std::int64_t s, bool& blocked);
  // Steps before a pair of free disks at r = (rx, ry) apart with relative
  // velocity w could touch; steps before free disk i (at x, y with v at step s)
  // could leave the list's reach.
  std::int64_t pair_steps(double rx, double ry, double wx, double wy) const;
  std::int64_t list_steps(std::size_t i, double x, double y, double vx, double vy, std::int64_t s) const;
  // A flight just planned by horizon(i, s) ending at w: i's wake and pairs'
  // least, and its pair limits to the free neighbours (scratch_). queued: i
  // has an event queued already, which re-arms at w.
  void take_plan(std::size_t i, std::int64_t s, std::int64_t w, bool queued);
  // A pair limit w (a step) for free disk j: into its pairs' least and its wake.
  void limit_pair(std::size_t j, std::int64_t w);
  // Disk i's own limit (own_wake_, own_cause_) flying from its state at step
  // s, the base's looked for up to the time base_until.
  void own_limit(std::size_t i, std::int64_t s, double base_until = std::numeric_limits<double>::infinity());
  // Disk i is active, touched nothing this step, is due a try and flies freely.
  bool can_try(std::size_t i, std::int64_t s) const;
  // Frees disk i (can_try(i, s) holds) if nothing can reach it for kMinHorizon steps.
  void try_free(std::size_t i, std::int64_t s);
  void set_wake(std::size_t i, std::int64_t w, WakeCause why);
  // wake_due once the queue's top is due at s: every due event, in queue order.
  void wake_events_due(std::int64_t s);
  // Brings the queue's top to a due event of a free disk; false if none is left.
  bool settle_top();
  bool list_due() const;
  // A free disk at the list's reach: its reference moves to where it is (in
  // the list's frame) if no disk unlisted with it has its reference within
  // d + skin of there; false if one has (then the list is rebuilt). Listing
  // such a disk instead was measured slower: the list's rows and the
  // neighbour table are then rebuilt for every move.
  bool move_list_ref(std::size_t i, std::int64_t s);
  double list_reach(double speed) const;
  // The pair list is valid while every disk is within list_reach of its build
  // position moved with the frame: x_ref + u (s - frame_step) dt. Any drift u
  // common to all disks keeps that true (pair distances change only by the
  // disks' displacements relative to one another).
  void set_frame(double ux, double uy, std::int64_t s);
  // The frame's displacement at step s (x folded into [-L/2, L/2]).
  void frame_shift(std::int64_t s, double& sx, double& sy) const;  // inline below
  struct Shift {
    std::int64_t step = -1, frame_step = -1;
    double ux = 0, uy = 0, sx = 0, sy = 0;
  };
  mutable Shift shift_;  // frame_shift's last answer
  void displacement(std::size_t i, double x, double y, std::int64_t s, double& ex, double& ey) const;
  void rebuild_adjacency();
  void rebuild_active();
  // Step 2 of after_step for one active disk: wake the free neighbours it
  // comes near (and set its guard), unless its guard shows none can be near.
  bool guard_holds(std::uint32_t a, std::int64_t s) const;
  // How near a free disk (|v|_1 = v1_free) may come to an active one with this margin before it is woken.
  double waking_reach(double margin_a, double v1_free) const;
  [[gnu::noinline]] void check_free_neighbours(std::uint32_t a, std::int64_t s);
  double margin(std::size_t active_disk, double speed_free) const;

  Setup setup_;
  State* state_ = nullptr;
  const Accel* accel_ = nullptr;
  Integrator* integrator_ = nullptr;
  PairList* list_ = nullptr;
  std::int64_t list_builds_seen_ = -1;
  std::vector<std::int8_t> free_;     // 1: in free flight (checkpointed)
  std::vector<std::int64_t> since_;   // step of the free disk's stored state (checkpointed)
  std::vector<std::int64_t> wake_;    // step after which it must be stepped (checkpointed)
  // The least limit (a step) of the pairs a free disk's flight was planned
  // against: a pair limit depends on the two parabolas alone, so a rebuild
  // of the list solves only the pairs new to it (checkpointed).
  std::vector<std::int64_t> pair_wake_;
  std::vector<std::int64_t> retry_;   // step of the next attempt to free it (checkpointed)
  // No try can succeed before this step: the end of a dense window, which
  // every retry_ holds too. Not checkpointed (0 after a restore: the tries
  // are only looked at, and fail, until the window's end).
  std::int64_t tries_from_ = 0;
  std::vector<double> frame_u_{0.0, 0.0};        // the pair list's frame: drift velocity (checkpointed)
  std::vector<std::int64_t> frame_step_{0};      // and the step it was set (checkpointed)
  // What sets wake_ (a WakeCause; checkpointed: a list event rebuilds the list
  // where any other wakes the disk).
  std::vector<std::int8_t> cause_of_;
  WakeCause cause_of(std::size_t i) const { return static_cast<WakeCause>(cause_of_[i]); }
  // A free disk's own limit (its half of the box, the base) as a step, kept
  // from its freeing; not checkpointed: restore() computes it again from the
  // state at `since`, which is the state it was computed from.
  std::vector<std::int64_t> own_wake_;
  std::vector<WakeCause> own_cause_;
  WakeCause cause_ = WakeCause::base;
  std::vector<std::uint8_t> is_active_, touched_;
  std::vector<std::uint32_t> active_;
  std::uint64_t active_version_ = 0;
  std::size_t n_free_ = 0;
  bool active_dirty_ = false, full_rebuild_ = true;
  std::vector<std::uint32_t> woken_;  // since the active list was last brought up to date
  // An active disk's guard: from its check of every free neighbour at step
  // `step` (its position then, the least clearance |r| - d and the largest
  // |v|_1 among them), the clearance left is bounded below by the clearance
  // then less its own displacement and the free ones' travel on their
  // parabolas. While that bound exceeds the waking reach the check cannot
  // wake anything and is skipped: the same wakes at the same steps, without
  // gathering every free neighbour every step. step < 0: no guard (its free
  // neighbours changed). Not checkpointed: it only skips checks that would
  // find nothing. Kept as the bound's terms in tau, the time since `step`
  // (left_0 - (rate + curve tau) tau, less the disk's margin then), since
  // the test is made every step for every active disk (doubling it cost fig2
  // 8.6%); left_0 infinite: no free neighbour, nothing to test.
  struct Guard {
    std::int64_t step = -1;
    double x = 0, y = 0, left_0 = 0, rate = 0, curve = 0;
  };
  std::vector<Guard> guard_;
  std::vector<std::uint32_t> adj_start_, adj_;  // both directions of the pair list
  // A binary heap of events, earliest first (ties by disk). It may hold stale
  // events (settle_top drops or re-arms them); a rebuild of the pair list,
  // which moves most free disks' wakes later, refills it instead: one event
  // per free disk, heapified in O(n), where re-arming each stale event would
  // cost a pop and a push (measured: ten re-arms per event in a clustered flow).
  struct WakeQueue {
    std::vector<Event> heap;
    bool empty() const { return heap.empty(); }
    const Event& top() const { return heap.front(); }
    void push(Event e) {
      heap.push_back(e);
      std::push_heap(heap.begin(), heap.end(), std::greater<Event>{});
    }
    void pop() {
      std::pop_heap(heap.begin(), heap.end(), std::greater<Event>{});
      heap.pop_back();
    }
    void clear() { heap.clear(); }
    // Exactly one event per free disk, at its wake.
    void refill(const std::vector<std::int8_t>& free, const std::vector<std::int64_t>& wake) {
      heap.clear();
      for (std::size_t i = 0; i < free.size(); ++i)
        if (free[i]) heap.push_back({wake[i], static_cast<std::uint32_t>(i)});
      std::make_heap(heap.begin(), heap.end(), std::greater<Event>{});
    }
  };
  WakeQueue queue_;
  void queue_event(std::int64_t step, std::size_t i);  // a push, counted
  void refill_queue();                                 // a refill, counted
  std::vector<std::uint32_t> scratch_;
  // rebuild_list's scratch: the free disks an active one blocks, the view of
  // every disk at the step.
  std::vector<std::uint8_t> blocked_;
  State view_;
  std::int64_t pair_k_ = kNever;  // horizon's least pair limit (steps)
  bool defer_queue_ = false;            // set_wake leaves the queue to its caller
  FlightCounters counters_;
};

// Inline, as the stepping loop (Run::step_active) asks them every step: out
// of line, their calls were 2% of fig2.
inline void FreeFlight::frame_shift(std::int64_t s, double& sx, double& sy) const {
  // Asked for every step and by every plan of a flight: kept for the last step
  // asked (a division and a rounding less each time), keyed by the frame too.
  if (s != shift_.step || frame_step_[0] != shift_.frame_step || frame_u_[0] != shift_.ux || frame_u_[1] != shift_.uy) {
    const double tau = static_cast<double>(s - frame_step_[0]) * setup_.dt;
    shift_ = {s, frame_step_[0], frame_u_[0], frame_u_[1], fold_dx(frame_u_[0] * tau, setup_.L), frame_u_[1] * tau};
  }
  sx = shift_.sx;
  sy = shift_.sy;
}

inline FreeFlight::ListCheck FreeFlight::list_check(std::int64_t s) const {
  ListCheck c;
  if (!list_ || list_->rows() != state_->size() || list_builds_seen_ != list_->builds()) return c;
  c.valid = true;
  c.L = setup_.L;
  frame_shift(s, c.sx, c.sy);  // displacement(), its frame shift out of the loop
  c.ux = frame_u_[0];
  c.uy = frame_u_[1];
  c.half_skin = 0.5 * setup_.skin;
  c.dt = setup_.dt;
  c.xr = list_->x_ref().data();
  c.yr = list_->y_ref().data();
  return c;
}

}  // namespace granflow::sim
