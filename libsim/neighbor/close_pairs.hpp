#pragma once
// The pairs of a Verlet list that are close now: within d + skin_close of each
// other, skin_close being smaller than the list's skin. The all-disk pair pass
// reads these instead of every listed pair, so a list with a large skin (which
// a dilute scene with jumps rebuilds less often) costs a dense flow, stepped
// whole, no more distances per step than a list of skin_close would.
//
// The set holds while every disk stays within skin_close/2 of where it was at
// the set's refresh and the list itself holds: a pair then closer than d was
// listed and was closer than d + skin_close at the refresh. The list keeps its
// own rule (rebuilt when a disk moved skin/2 from its reference), so it is
// rebuilt at the same steps as without the set, and a rebuild refreshes the
// set. Its test is skipped while it provably cannot fire: every disk is
// within skin_close/2 of its place at the refresh, and was far enough from
// its list reference then. What the set holds changes no sum, and when it
// refreshes changes nothing else: a restored run refreshes it at its first
// step, and nothing of it goes into a checkpoint.
//
// The entries keep the list's order (owner, then increasing neighbour), so a
// pass over them adds the same forces in the same order as a pass over every
// listed pair: the same bits, whatever the list's skin.
#include <cstdint>
#include <vector>

#include "libsim/neighbor/pair_list.hpp"
#include "libsim/state/state.hpp"

namespace granflow::sim {

class ClosePairs {
 public:
  explicit ClosePairs(double skin_close) : skin_(skin_close) {}
  // Whether the set can be smaller than the list at all.
  bool narrower_than(const PairList& list) const { return skin_ < list.skin(); }
  // Brings the list (by its own rule) and the set up to date with the disks
  // at s. Returns whether the set was refreshed.
  bool update(PairList& list, const State& s);
  // The close pairs: each one's list entry and its two disks (i < j).
  const std::vector<std::uint32_t>& entry() const { return entry_; }
  const std::vector<std::uint32_t>& owner() const { return owner_; }
  const std::vector<std::uint32_t>& neighbour() const { return neighbour_; }

 private:
  double skin_;
  bool made_ = false;
  bool list_holds_ = false;  // the list's own test cannot fire before the set's (update())
  std::uint64_t list_version_ = 0;  // the list's version() at the refresh
  std::vector<double> x_ref_, y_ref_;  // the disks at the refresh
  std::vector<std::uint32_t> entry_, owner_, neighbour_;
};

}  // namespace granflow::sim
