#pragma once
// Verlet list of disk pairs closer than d + skin, rebuilt only when some disk
// has moved more than skin/2 since the last build (then no pair outside the
// list can have come into contact).
//
// The build bins disks into columns of x (width >= d + skin, periodic) and
// sorts each column by y: memory is O(n) whatever the heights, so a disk that
// leaps to y = 1e4 costs nothing (no grid that grows with the highest one),
// and the cost is linear in n up to the per-column sort.
//
// Each pair (i < j) is stored once under i, rows in increasing j, so the pair
// loop visits contacts in a fixed order and sums forces in that order. Data kept
// per pair (a law's tangential history) belongs to whoever keeps it (a
// PairStore, the pair term); the list only tells each attached store, at every
// rebuild, which old entry each new one continues, so pairs that stay in the
// list keep their data.
#include <cstdint>
#include <utility>
#include <vector>

#include "libsim/state/named_array.hpp"
#include "libsim/state/state.hpp"

namespace granflow::sim {

// r_j - r_i in x of two disks in [0, L) to the nearest image (half = L / 2):
// the one fold every pair loop takes, so each finds the same r_ij to the bit.
[[gnu::always_inline]] inline double min_image_x(double rx, double half, double L) {
  rx = rx > half ? rx - L : rx;
  return rx < -half ? rx + L : rx;
}

// Per-pair data that follows the pairs through a rebuild.
class PairStore {
 public:
  virtual ~PairStore() = default;
  // from[e]: the old entry the new entry e continues, -1 for a new pair.
  virtual void carry(const std::vector<std::int64_t>& from) = 0;
};

class PairList {
 public:
  PairList(double L, double skin);
  // The store is told of every rebuild from now on (it must outlive the list's use).
  void attach(PairStore* store) { stores_.push_back(store); }

  // Whether some disk is more than skin/2 from its reference (or the disks
  // are not those of the last build): then an unlisted pair might touch.
  bool needs_rebuild(const State& s) const;
  void build(const State& s);
  // For tests: the pairs found one candidate at a time even where the lanes
  // are (the two give the same list; a test compares them).
  void use_lanes(bool on) { lanes_ = on; }
  // Counts every change of the pairs or the references (a build, a moved
  // reference, arrays handed out for a restore): what is derived from them
  // (ClosePairs) is stale when it differs.
  std::uint64_t version() const { return version_; }

  std::size_t rows() const { return row_start_.empty() ? 0 : row_start_.size() - 1; }
  const std::vector<std::uint32_t>& row_start() const { return row_start_; }
  const std::vector<std::uint32_t>& neighbour() const { return neighbour_; }
  const std::vector<std::uint32_t>& owner() const { return owner_; }  // i of each entry
  std::size_t stores() const { return stores_.size(); }
  // Of the last build: the entry of the list before it that each entry
  // continues, -1 for a pair new to the list (every pair, if there was none).
  const std::vector<std::int64_t>& continued_from() const { return from_; }
  std::int64_t builds() const { return builds_; }
  double L() const { return L_; }
  double skin() const { return skin_; }
  int columns() const { return columns_; }
  // Positions at the last build (the rebuild rule measures displacements from them).
  const std::vector<double>& x_ref() const { return x_ref_; }
  const std::vector<double>& y_ref() const { return y_ref_; }
  double cutoff() const { return cutoff_; }
  // The list holds while every unlisted pair's reference positions are at
  // least d + skin apart and every disk is within skin/2 of its own (in a
  // frame common to all): the two together keep such a pair apart. Disk i may
  // so take a new reference (x, y) in [0, L) x R, without a rebuild, if every
  // disk whose reference lies within d + skin of it is listed with i: the
  // caller (the free-flight schedule) checks that.
  void move_ref(std::size_t i, double x, double y);
  // Whether the references are kept by column (for_each_ref_near): not for
  // a few disks, which a caller scans faster in one branch-free pass (fig2's
  // 20 disks ran 4.5% slower with the columns), nor for one column.
  static constexpr std::size_t kIndexFrom = 128;
  bool indexes_refs() const { return columns_ >= 3 && x_ref_.size() >= kIndexFrom; }
  // Calls f(j) for every disk j whose reference could lie within the cutoff
  // of x (in x alone, to the nearest image): those in x's column and its two
  // neighbours (a column is at least a cutoff wide), or every disk where
  // there is one column. The order is not fixed: callers ask whether any
  // such j passes a test, never in what order. The schedule asks this for
  // every reference it moves, thousands of times per unit of time in a
  // clustered flow, where a scan of every disk took 5% of the run.
  template <class F>
  void for_each_ref_near(double x, F&& f) {
    const std::size_t n = x_ref_.size();
    if (!indexes_refs()) {
      for (std::uint32_t j = 0; j < n; ++j) f(j);
      return;
    }
    if (refs_dirty_) index_refs();
    const int c = column_of(x);
    for (int d = -1; d <= 1; ++d) {
      const auto cc = static_cast<std::size_t>((c + d + columns_) % columns_);
      // The build's column, less the references moved since; then those moved into it.
      for (std::uint32_t k = column_start_[cc]; k < column_start_[cc + 1]; ++k)
        if (moved_at_[slots_[k].i] != builds_) f(slots_[k].i);
      if (moved_stamp_[cc] == builds_)
        for (std::int32_t j = moved_head_[cc]; j >= 0; j = moved_next_[static_cast<std::size_t>(j)])
          f(static_cast<std::uint32_t>(j));
    }
  }

  // Checkpoint support: the list and the positions of the last build.
  void collect_arrays(std::vector<NamedArray>& out, const std::string& prefix) {
    refs_dirty_ = true;  // the references may be written through these
    ++version_;
    out.push_back({prefix + "row_start", &row_start_});
    out.push_back({prefix + "neighbour", &neighbour_});
    out.push_back({prefix + "owner", &owner_});
    out.push_back({prefix + "x_ref", &x_ref_});
    out.push_back({prefix + "y_ref", &y_ref_});
  }
  void set_builds(std::int64_t b) {
    builds_ = b;
    refs_dirty_ = true;  // the moves' stamps are counted in builds
    ++version_;
  }

  // A disk as the build sorts it: its position beside its index, so the pair
  // search reads one array.
  struct Slot {
    double x, y;
    std::uint32_t i, c;  // the disk, its column
  };

 private:
  double L_, skin_, cutoff_;
  int columns_;
  std::int64_t builds_ = 0;
  std::uint64_t version_ = 0;
  std::vector<std::uint32_t> row_start_, neighbour_, owner_;
  std::vector<PairStore*> stores_;
  std::vector<std::int64_t> from_;  // what build() tells the stores
  std::vector<double> x_ref_, y_ref_;
  // The references by column (for_each_ref_near): those of the last build
  // in its own columns (column_start_, slots_), and those moved since
  // (moved_at_[i] == builds_) in a linked list per column (valid where
  // moved_stamp_[c] == builds_), so neither a build nor a move pays more
  // than its own disks. After a restore (refs_dirty_) the columns are made
  // again from the references.
  bool refs_dirty_ = true;
  std::vector<std::int64_t> moved_at_, moved_stamp_;
  std::vector<std::int32_t> moved_head_, moved_next_, moved_prev_;
  std::vector<std::uint32_t> moved_column_;
  int column_of(double x) const;  // of a position, folded into [0, L)
  void sort_into_columns(const std::vector<double>& x, const std::vector<double>& y);
  // The pairs within the cutoff into pairs_ (their count returned), from the
  // sorted slots: one candidate at a time, or (C >= 3) eight at a time where
  // the CPU has the lanes, the same pairs.
  std::size_t find_pairs_scalar();
  std::size_t find_pairs_by_columns();
  // slots_, grouped by column, sorted in place if that moves few slots; false
  // if not done (slots_ then still grouped by column).
  bool sorted_by_insertion();
  void index_refs();
  // Scratch kept between builds so a rebuild allocates nothing once warm.
  std::vector<std::uint32_t> column_start_, column_of_, fill_;
  std::vector<std::uint32_t> spare_row_start_, spare_neighbour_, spare_owner_;
  std::vector<Slot> slots_;  // the disks column by column, each column by height
  std::vector<Slot> last_slots_;  // the last sort's, read for its order
  std::vector<double> sx_, sy_;   // slots_ as arrays, for the lanes
  std::vector<std::uint32_t> si_;
  bool lanes_ = true;  // find_pairs_by_columns where C >= 3 (use_lanes)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;  // (i, j), i < j, as found
  std::vector<std::pair<std::uint32_t, std::uint32_t>> by_j_;   // the same, by j
};

// Whether any of n disks at (x, y) is more than `limit` from its reference
// (xr, yr), x periodic with period L (a displacement lies in (-L, L)): an OR
// of compares, which GCC 12 vectorises in a function of restrict parameters
// that is not inlined (a running std::max stayed scalar). The same answer as
// the largest displacement against the limit, 0 included; a NaN displacement
// is passed over (the health check catches it), a NaN limit is "moved".
bool any_moved_beyond(const double* __restrict x, const double* __restrict y, const double* __restrict xr,
                      const double* __restrict yr, std::size_t n, double L, double limit);
// The same test against two sets of references in one pass: bit 0 set if a
// disk is more than limit_a from (xa, ya), bit 1 if more than limit_b from (xb, yb).
unsigned any_moved_beyond(const double* __restrict x, const double* __restrict y, const double* __restrict xa,
                          const double* __restrict ya, double limit_a, const double* __restrict xb,
                          const double* __restrict yb, double limit_b, std::size_t n, double L);

}  // namespace granflow::sim
