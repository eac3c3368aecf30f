#pragma once
// A force term adds its accelerations to Accel. The engine holds the terms a
// scene calls for (base, pairs) and calls each once per step: one virtual call
// per step, none per contact; inside a term the contact law is a template
// parameter and what it does not use is compiled away.
#include <cstdint>
#include <memory>
#include <string>

#include "libsim/state/disk_range.hpp"
#include "libsim/state/named_array.hpp"
#include "libsim/state/state.hpp"

namespace granflow::sim {

// The disks being stepped while the others are in free flight: a force term
// acts on these only, and on a pair only when both of its disks are here (a disk
// in free flight touches nothing: the free-flight schedule guarantees it).
// Every disk a term finds in contact is marked in `touched`.
struct ActiveDisks {
  DiskRange disks;
  const std::uint8_t* is_active = nullptr;  // per disk, 1 if in `disks`
  std::uint8_t* touched = nullptr;          // per disk, set to 1 on contact
};

struct ContactStats {
  std::int64_t contacts = 0;       // touching contacts evaluated
  double max_overlap = 0.0;        // largest d - |r_ij| seen since the last reset
  void reset() { *this = ContactStats{}; }
};

class ForceTerm {
 public:
  virtual ~ForceTerm() = default;
  virtual std::string name() const = 0;
  // `step` is the index of the step being computed: a history entry last
  // touched at step - 1 is a contact that goes on; anything older has ended.
  virtual void add(const State& s, Accel& a, std::int64_t step) = 0;
  // The same on the active disks only; the arithmetic per contact is that of add().
  virtual void add_on(const State& s, Accel& a, std::int64_t step, const ActiveDisks& active) = 0;
  virtual const ContactStats& stats() const = 0;
  virtual void reset_stats() = 0;
  // Histories saved and put back around an evaluation that must not advance
  // them (the integrator's start-up), and for checkpoints.
  virtual void save_history() = 0;
  virtual void restore_history() = 0;
  // Everything the term carries from step to step, for checkpoints.
  virtual void collect_arrays(std::vector<NamedArray>& out, const std::string& prefix) = 0;
  virtual void set_stats(const ContactStats& s) = 0;
  // Scalars not held in arrays (e.g. the pair list's build count).
  virtual std::int64_t counter() const { return 0; }
  virtual void set_counter(std::int64_t) {}
};

}  // namespace granflow::sim
