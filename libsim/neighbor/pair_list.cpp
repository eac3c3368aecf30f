#include "libsim/neighbor/pair_list.hpp"

#include "libsim/core/lanes.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace granflow::sim {

PairList::PairList(double L, double skin) : L_(L), skin_(skin), cutoff_(1.0 + skin) {
  columns_ = static_cast<int>(std::floor(L_ / cutoff_));
  // With fewer than three columns "the next column" would also be the previous
  // one and pairs would be found twice: use one column and min-image pairs.
  if (columns_ < 3) columns_ = 1;
}

bool PairList::needs_rebuild(const State& s) const {
  if (x_ref_.size() != s.size()) return true;
  return any_moved_beyond(s.x.data(), s.y.data(), x_ref_.data(), y_ref_.data(), s.size(), L_, 0.5 * skin_);
}

[[gnu::noinline]] bool any_moved_beyond(const double* __restrict x, const double* __restrict y,
                                        const double* __restrict xr, const double* __restrict yr, std::size_t n,
                                        double L, double limit) {
  const double limit2 = limit * limit, half = 0.5 * L;
  unsigned out = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double dx = x[i] - xr[i];
    dx = dx > half ? dx - L : dx;  // x wraps at L between builds
    dx = dx < -half ? dx + L : dx;
    const double dy = y[i] - yr[i];
    out |= dx * dx + dy * dy > limit2;
  }
  return out != 0 || !(0.0 <= limit2);
}

[[gnu::noinline]] unsigned any_moved_beyond(const double* __restrict x, const double* __restrict y,
                                            const double* __restrict xa, const double* __restrict ya, double limit_a,
                                            const double* __restrict xb, const double* __restrict yb, double limit_b,
                                            std::size_t n, double L) {
  const double la2 = limit_a * limit_a, lb2 = limit_b * limit_b, half = 0.5 * L;
  unsigned out_a = 0, out_b = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double dxa = x[i] - xa[i], dxb = x[i] - xb[i];
    dxa = dxa > half ? dxa - L : dxa;
    dxa = dxa < -half ? dxa + L : dxa;
    dxb = dxb > half ? dxb - L : dxb;
    dxb = dxb < -half ? dxb + L : dxb;
    const double dya = y[i] - ya[i], dyb = y[i] - yb[i];
    out_a |= dxa * dxa + dya * dya > la2;
    out_b |= dxb * dxb + dyb * dyb > lb2;
  }
  return (out_a != 0 || !(0.0 <= la2) ? 1u : 0u) | (out_b != 0 || !(0.0 <= lb2) ? 2u : 0u);
}

namespace {

// Sorts [b, e) by less: insertion for up to 16 elements, std::sort past
// that. Most columns and rows hold one to a few entries, for which std::sort's
// set-up costs more than the sort, and a rebuild sorts every column and row.
template <class T, class Less>
void sort_short(T* b, T* e, Less less) {
  if (e - b > 16) {
    std::sort(b, e, less);
    return;
  }
  for (T* k = b + 1; k < e; ++k) {
    const T v = *k;
    T* m = k;
    for (; m > b && less(v, m[-1]); --m) *m = m[-1];
    *m = v;
  }
}

}  // namespace

int PairList::column_of(double x) const {
  const double L = L_, inv_L = 1.0 / L_;
  double xw = x - L * std::floor(x * inv_L);
  if (!(xw >= 0.0 && xw < L)) xw = 0.0;  // NaN (the run fails on it elsewhere) or rounding at L
  return std::clamp(static_cast<int>(xw * columns_ * inv_L), 0, columns_ - 1);
}

void PairList::sort_into_columns(const std::vector<double>& x, const std::vector<double>& y) {
  // The disks in the order (column of the wrapped x, height, index): a
  // counting sort by column, then each column by height. The counting sort
  // takes the disks in the last sort's order, so each column comes out
  // nearly sorted already (a disk moves less than skin/2 between builds) and
  // one insertion pass over all of them costs about a compare per disk;
  // where it would move many slots (the first build, a reshuffle) each
  // column is sorted on its own. Either way the one order there is.
  const std::size_t n = x.size();
  const int C = columns_;
  column_start_.assign(C + 1, 0);
  column_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int c = column_of(x[i]);
    column_of_[i] = static_cast<std::uint32_t>(c);
    ++column_start_[c + 1];
  }
  for (int c = 0; c < C; ++c) column_start_[c + 1] += column_start_[c];
  const bool from_last = slots_.size() == n && n > 0;
  last_slots_.swap(slots_);
  slots_.resize(n);
  fill_.assign(column_start_.begin(), column_start_.end() - 1);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = from_last ? last_slots_[k].i : static_cast<std::uint32_t>(k);
    const std::uint32_t c = column_of_[i];
    slots_[fill_[c]++] = {x[i], y[i], i, c};
  }
  if (!from_last || !sorted_by_insertion()) {
    const auto by_height = [](const Slot& p, const Slot& q) { return p.y < q.y || (p.y == q.y && p.i < q.i); };
    for (int c = 0; c < C; ++c)
      sort_short(slots_.data() + column_start_[c], slots_.data() + column_start_[c + 1], by_height);
  }
  // No reference moved since: the moves' stamps are values of builds_, which
  // the build about to count (or a restore's) has not reached, so they need
  // clearing only where builds_ was set from outside (a restore makes the
  // references dirty) or the disks are new.
  if (refs_dirty_ || moved_at_.size() != n) {
    moved_at_.assign(n, -1);
    moved_stamp_.assign(static_cast<std::size_t>(C), -1);
    moved_head_.resize(static_cast<std::size_t>(C));
    moved_next_.resize(n);
    moved_prev_.resize(n);
    moved_column_.resize(n);
  }
}

bool PairList::sorted_by_insertion() {
  Slot* a = slots_.data();
  const std::size_t n = slots_.size();
  // Without short cuts: whether a disk shares its predecessor's column is a
  // coin toss in a dilute flow, and a branch on it would be mispredicted.
  const auto before = [](const Slot& p, const Slot& q) {
    return (p.c < q.c) | ((p.c == q.c) & ((p.y < q.y) | ((p.y == q.y) & (p.i < q.i))));
  };
  std::size_t budget = 4 * n + 64;  // moves of one slot, about what sorting each column costs
  for (std::size_t k = 1; k < n; ++k) {
    if (!before(a[k], a[k - 1])) continue;
    const Slot v = a[k];
    std::size_t m = k;
    do {
      a[m] = a[m - 1];
      --m;
      if (--budget == 0) {
        a[m] = v;  // still the disks grouped by column, for the caller's sort of each
        return false;
      }
    } while (m > 0 && before(v, a[m - 1]));
    a[m] = v;
  }
  return true;
}

void PairList::index_refs() {
  sort_into_columns(x_ref_, y_ref_);
  refs_dirty_ = false;
}

void PairList::move_ref(std::size_t i, double x, double y) {
  x_ref_[i] = x;
  y_ref_[i] = y;
  ++version_;
  if (refs_dirty_ || !indexes_refs()) return;  // for_each_ref_near indexes them afresh, or scans every disk
  if (moved_at_[i] == builds_) {  // moved before: out of its list
    const std::int32_t p = moved_prev_[i], q = moved_next_[i];
    if (p >= 0) moved_next_[static_cast<std::size_t>(p)] = q;
    else moved_head_[moved_column_[i]] = q;
    if (q >= 0) moved_prev_[static_cast<std::size_t>(q)] = p;
  }
  moved_at_[i] = builds_;
  const auto c = static_cast<std::uint32_t>(column_of(x));
  if (moved_stamp_[c] != builds_) {
    moved_stamp_[c] = builds_;
    moved_head_[c] = -1;
  }
  moved_column_[i] = c;
  moved_prev_[i] = -1;
  moved_next_[i] = moved_head_[c];
  if (moved_head_[c] >= 0) moved_prev_[static_cast<std::size_t>(moved_head_[c])] = static_cast<std::int32_t>(i);
  moved_head_[c] = static_cast<std::int32_t>(i);
}

std::size_t PairList::find_pairs_scalar() {
  // Every candidate is written and the cursor moves on by the test: whether a
  // candidate is in reach follows no pattern, and inside a run (not in a warm
  // loop over one state) the branch it replaces was mispredicted often.
  const int C = columns_;
  const double L = L_, inv_L = 1.0 / L_, rc2 = cutoff_ * cutoff_;
  const Slot* slot = slots_.data();
  std::size_t m = 0;
  auto room = [&](std::size_t more) {
    if (pairs_.size() < m + more) pairs_.resize(std::max(2 * pairs_.size(), m + more));
  };
  auto consider = [&](const Slot& a, const Slot& b) {
    double dx = b.x - a.x;
    dx -= L * std::nearbyint(dx * inv_L);
    const double dy = b.y - a.y;
    pairs_[m] = {std::min(a.i, b.i), std::max(a.i, b.i)};
    m += dx * dx + dy * dy < rc2;
  };
  for (int c = 0; c < C; ++c) {
    const std::uint32_t b0 = column_start_[c], b1 = column_start_[c + 1];
    const int cn = (c + 1) % C;
    const std::uint32_t n0 = column_start_[cn], n1 = column_start_[cn + 1];
    std::uint32_t from = n0;  // the next column's first disk in reach, moving up with ya
    for (std::uint32_t ka = b0; ka < b1; ++ka) {
      const double ya = slot[ka].y;
      room(b1 - ka);
      for (std::uint32_t kb = ka + 1; kb < b1 && slot[kb].y - ya < cutoff_; ++kb) consider(slot[ka], slot[kb]);
      if (C == 1) continue;
      // The first kb with y >= ya - cutoff (the lower bound of it); ya only grows along the column.
      const double low = ya - cutoff_;
      while (from < n1 && slot[from].y < low) ++from;
      room(n1 - from);
      for (std::uint32_t kb = from; kb < n1 && slot[kb].y < ya + cutoff_; ++kb) consider(slot[ka], slot[kb]);
    }
  }
  return m;
}

#if GRANFLOW_LANES8
std::size_t PairList::find_pairs_by_columns() {
  // find_pairs_scalar's candidates and tests, eight candidates at a time: a
  // column's candidates for one disk are a run of slots (the column is sorted
  // by height), which one block of eight mostly holds whole, so the loops
  // that followed each run to its end one slot at a time (and mispredicted
  // where it ended) become one block per run. The lanes do the scalar
  // test's IEEE operations (nearbyint is rounding to nearest, ties to even),
  // so the same pairs come out. C >= 3.
  static_assert(sizeof(std::pair<std::uint32_t, std::uint32_t>) == 8);
  const int C = columns_;
  const std::size_t n = slots_.size();
  sx_.resize(n);
  sy_.resize(n);
  si_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    sx_[k] = slots_[k].x;
    sy_[k] = slots_[k].y;
    si_[k] = slots_[k].i;
  }
  const double* __restrict sx = sx_.data();
  const double* __restrict sy = sy_.data();
  const std::uint32_t* __restrict si = si_.data();
  const __m512d L = _mm512_set1_pd(L_), inv_L = _mm512_set1_pd(1.0 / L_), rc2 = _mm512_set1_pd(cutoff_ * cutoff_);
  const __m512d cutoff = _mm512_set1_pd(cutoff_);
  std::size_t m = 0;
  // The lanes of slots k .. k+7 below `end`.
  const auto below = [&](std::uint32_t k, std::uint32_t end) -> __mmask8 {
    return k >= end ? 0 : first_lanes(std::min<std::size_t>(end - k, 8)).m;
  };
  // The candidates `cand` of slots kb .. kb+7 against the disk (xa, ya, ia): those in reach, as (lo, hi).
  const auto emit = [&](__m512d xa, __m512d ya, __m512i ia, std::uint32_t kb, __mmask8 cand) {
    const __m512d xb = _mm512_maskz_loadu_pd(cand, sx + kb), yb = _mm512_maskz_loadu_pd(cand, sy + kb);
    __m512d dx = _mm512_sub_pd(xb, xa);
    // The maskz forms throughout: GCC 12 warns of the plain ones' undefined
    // source (-Wmaybe-uninitialized); every lane is set either way.
    const __m512d wraps =
        _mm512_maskz_roundscale_pd(0xff, _mm512_mul_pd(dx, inv_L), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    dx = _mm512_sub_pd(dx, _mm512_mul_pd(L, wraps));
    const __m512d dy = _mm512_sub_pd(yb, ya);
    const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    const __mmask8 in = _mm512_mask_cmp_pd_mask(cand, r2, rc2, _CMP_LT_OQ);
    const __m512i ib = _mm512_maskz_cvtepu32_epi64(0xff, _mm256_maskz_loadu_epi32(cand, si + kb));
    const __m512i lo = _mm512_maskz_min_epu64(0xff, ia, ib), hi = _mm512_maskz_max_epu64(0xff, ia, ib);
    const __m512i packed = _mm512_or_si512(lo, _mm512_maskz_slli_epi64(0xff, hi, 32));
    if (pairs_.size() < m + 8) pairs_.resize(std::max(2 * pairs_.size(), m + 8));
    _mm512_storeu_si512(pairs_.data() + m, _mm512_maskz_compress_epi64(in, packed));
    m += static_cast<std::size_t>(__builtin_popcount(in));
  };
  for (int c = 0; c < C; ++c) {
    const std::uint32_t b0 = column_start_[c], b1 = column_start_[c + 1];
    const int cn = (c + 1) % C;
    const std::uint32_t n1 = column_start_[cn + 1];
    std::uint32_t from = column_start_[cn];  // the next column's first disk in reach, moving up with ya
    for (std::uint32_t ka = b0; ka < b1; ++ka) {
      const double ya_s = sy[ka];
      const __m512d xa = _mm512_set1_pd(sx[ka]), ya = _mm512_set1_pd(ya_s);
      const __m512i ia = _mm512_set1_epi64(si[ka]);
      // The same column: slots above ka while y - ya < cutoff (a run: y grows along the column).
      for (std::uint32_t kb = ka + 1;; kb += 8) {
        const __mmask8 live = below(kb, b1);
        const __m512d y = _mm512_maskz_loadu_pd(live, sy + kb);
        const __mmask8 cand = _mm512_mask_cmp_pd_mask(live, _mm512_sub_pd(y, ya), cutoff, _CMP_LT_OQ);
        if (cand) emit(xa, ya, ia, kb, cand);
        if (cand != 0xff) break;
      }
      // The next column: past the slots with y < ya - cutoff, then those with y < ya + cutoff.
      const __m512d low = _mm512_set1_pd(ya_s - cutoff_), high = _mm512_set1_pd(ya_s + cutoff_);
      for (;;) {
        const __mmask8 live = below(from, n1);
        const __mmask8 under = _mm512_mask_cmp_pd_mask(live, _mm512_maskz_loadu_pd(live, sy + from), low, _CMP_LT_OQ);
        from += static_cast<std::uint32_t>(__builtin_popcount(under));
        if (under != 0xff) break;
      }
      for (std::uint32_t kb = from;; kb += 8) {
        const __mmask8 live = below(kb, n1);
        const __mmask8 cand = _mm512_mask_cmp_pd_mask(live, _mm512_maskz_loadu_pd(live, sy + kb), high, _CMP_LT_OQ);
        if (cand) emit(xa, ya, ia, kb, cand);
        if (cand != 0xff) break;
      }
    }
  }
  return m;
}
#else
std::size_t PairList::find_pairs_by_columns() { return find_pairs_scalar(); }
#endif

void PairList::build(const State& s) {
  const std::size_t n = s.size();
  if (n >= (1ULL << 32)) throw std::length_error("pair list: more than 2^32 disks");

  // 1. The disks by column, each column by height.
  sort_into_columns(s.x, s.y);

  // 2. Pairs within the cutoff: same column, then the next column (periodic).
  // Each unordered pair is met once (C >= 3, or one column), as (lo, hi), in
  // an order of no consequence: step 3 sorts them.
  const std::size_t found = columns_ >= 3 && lanes_ ? find_pairs_by_columns() : find_pairs_scalar();

  // 3. CSR rows by a counting sort on i, each row then by j: the order of a
  // sort of the (i, j) pairs. The new list is built in the spare buffers and
  // swapped in, so a warm rebuild allocates nothing.
  std::vector<std::uint32_t>& row_start = spare_row_start_;
  std::vector<std::uint32_t>& neighbour = spare_neighbour_;
  std::vector<std::uint32_t>& owner = spare_owner_;
  // Two counting sorts, by j and then (stable) by i, give each row its j in
  // increasing order without comparing: the per-row insertion sort it
  // replaces branched on every entry.
  row_start.assign(n + 1, 0);
  fill_.assign(n + 1, 0);
  for (std::size_t k = 0; k < found; ++k) {
    ++row_start[pairs_[k].first + 1];
    ++fill_[pairs_[k].second + 1];
  }
  for (std::size_t i = 0; i < n; ++i) {
    row_start[i + 1] += row_start[i];
    fill_[i + 1] += fill_[i];
  }
  by_j_.resize(found);
  for (std::size_t k = 0; k < found; ++k) by_j_[fill_[pairs_[k].second]++] = pairs_[k];
  fill_.assign(row_start.begin(), row_start.end() - 1);
  neighbour.resize(found);
  owner.resize(found);
  for (const auto& [i, j] : by_j_) {
    const std::uint32_t e = fill_[i]++;
    neighbour[e] = j;
    owner[e] = i;
  }

  // Which old entry each new one continues: one merge of the two lists, both
  // in (i, j) order. Most pairs carry on from one build to the next, so the
  // merge's compares mostly find equal keys and its branches are predicted,
  // where a merge row by row branched on every row's length.
  from_.assign(found, -1);
  if (row_start_.size() == n + 1 && owner_.size() == neighbour_.size()) {
    const auto key = [](std::uint32_t i, std::uint32_t j) { return (std::uint64_t{i} << 32) | j; };
    const std::size_t old_n = neighbour_.size();
    std::size_t eo = 0;
    for (std::size_t e = 0; e < found; ++e) {
      const std::uint64_t k = key(owner[e], neighbour[e]);
      while (eo < old_n && key(owner_[eo], neighbour_[eo]) < k) ++eo;
      if (eo < old_n && key(owner_[eo], neighbour_[eo]) == k) from_[e] = static_cast<std::int64_t>(eo);
    }
  }
  for (PairStore* store : stores_) store->carry(from_);
  row_start_.swap(row_start);
  neighbour_.swap(neighbour);
  owner_.swap(owner);
  x_ref_.assign(s.x.begin(), s.x.end());
  y_ref_.assign(s.y.begin(), s.y.end());
  refs_dirty_ = false;  // the columns just sorted are the references'
  ++builds_;
  ++version_;
}

}  // namespace granflow::sim
