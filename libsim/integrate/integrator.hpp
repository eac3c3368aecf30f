#pragma once
// An integrator advances every degree of freedom of the moving disks: x and y,
// and the rotation angle when the scene simulates spin. The engine calls
// predict() (which leaves in State the positions and velocities at which the
// forces are to be evaluated), evaluates the forces, then correct(). One
// virtual call each per step; the loops inside run over plain arrays.
//
// Adding an integrator is a new file with a class like these (its overrides
// declared by GRANFLOW_INTEGRATOR_OVERRIDES) and one line in the table of
// integrate/registry.cpp.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "libsim/state/disk_range.hpp"
#include "libsim/state/state.hpp"

namespace granflow::sim {

// One degree of freedom over all disks: coordinate q, its rate v, and the
// acceleration the force terms computed for it.
struct Channel {
  double* q;
  double* v;
  const double* a;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string_view name() const = 0;
  virtual int nominal_order() const = 0;
  // Allocates the integrator's own arrays for these channels.
  virtual void bind(std::span<const Channel> channels, std::size_t n) = 0;
  // Initial accelerations (already in the channels' a) at t = 0.
  virtual void start() = 0;
  virtual void predict(double dt) = 0;
  virtual void correct(double dt) = 0;
  // The same on some disks only (the others are in free flight and untouched).
  // Per disk the arithmetic is that of the all-disk calls.
  virtual void predict(double dt, const DiskRange& disks) = 0;
  virtual void correct(double dt, const DiskRange& disks) = 0;
  // Optional: correct() of one step, x (channel 0) put back into [0, L)
  // (into_box), and predict() of the next step, in one pass over every disk:
  // half the loads and stores of the three passes, and per disk the same
  // arithmetic, so the same bits. The corrected, wrapped x is written to
  // x_corrected (the arrays then hold the predicted state). An integrator
  // without the pass keeps fuses_steps() false and is never asked.
  virtual bool fuses_steps() const { return false; }
  virtual void correct_wrap_predict(double /*dt*/, double /*L*/, double* /*x_corrected*/) {}
  // True when disk i's own integrator state is that of free flight under the
  // constant accelerations g (one per channel), up to round-off: its
  // acceleration is g and what its higher derivatives would add to it over a
  // step is below 1e-15 (a few units in the last place of g). A step then moves
  // it on the parabola q + dt v + dt^2 g / 2. gear3 gets there two steps after
  // a contact ends (its da/dt is zero but for round-off), Verlet one step
  // after, gear6 once its higher derivatives have decayed.
  virtual bool in_free_flight(std::size_t i, std::span<const double> g, double dt) const = 0;
  // Sets the higher derivatives of disk i to their free-flight values (zero):
  // the round-off left in them would move q by less than 1e-25 per step.
  virtual void enter_free_flight(std::size_t i) = 0;
  // Disk i advanced k free-flight steps in one jump: the exact parabola (equal
  // to k steps up to round-off), on q and v of every channel.
  void advance_free(std::size_t i, std::int64_t k, double dt, std::span<const double> g);
  // The integrator's own state, for checkpoints: named arrays, one per channel and derivative.
  virtual std::vector<std::pair<std::string, std::vector<double>*>> own_arrays() = 0;

 protected:
  std::vector<Channel> channels_;
};

// The overrides every integrator of the registry declares, written once (its
// .cpp defines them; name() and nominal_order() stay in the class, beside the
// arrays it owns).
#define GRANFLOW_INTEGRATOR_OVERRIDES                                                     \
  void bind(std::span<const Channel> channels, std::size_t n) override;                   \
  void start() override;                                                                  \
  void predict(double dt) override;                                                       \
  void correct(double dt) override;                                                       \
  void predict(double dt, const DiskRange& disks) override;                               \
  void correct(double dt, const DiskRange& disks) override;                               \
  bool in_free_flight(std::size_t i, std::span<const double> g, double dt) const override; \
  void enter_free_flight(std::size_t i) override;                                         \
  std::vector<std::pair<std::string, std::vector<double>*>> own_arrays() override

// Free flight from (q, v) for a time tau under constant acceleration g.
inline void parabola(double& q, double& v, double g, double tau) {
  q += tau * v + 0.5 * tau * tau * g;
  v += tau * g;
}

struct IntegratorEntry {
  std::string_view name;
  std::string_view description;
  std::unique_ptr<Integrator> (*make)();
};

// The table the scene parser, --help and error messages all read.
std::span<const IntegratorEntry> integrators();
std::unique_ptr<Integrator> make_integrator(std::string_view name);  // nullptr if unknown

}  // namespace granflow::sim
