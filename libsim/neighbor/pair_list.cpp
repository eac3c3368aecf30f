#include "libsim/neighbor/pair_list.hpp"

#include <algorithm>
#include <cmath>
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
  const std::size_t n = s.size();
  const double limit2 = 0.25 * skin_ * skin_;
  const double L = L_, half = 0.5 * L_;
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict xr = x_ref_.data();
  const double* __restrict yr = y_ref_.data();
  // Whether any disk moved more than skin/2: an OR of compares, which GCC 12
  // vectorises (a running std::max, as before, stayed scalar). The same answer
  // as the largest displacement against the limit, 0 included: a NaN
  // displacement is passed over by both (the health check catches it).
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

void PairList::build(const State& s) {
  const std::size_t n = s.size();
  if (n >= (1ULL << 32)) throw std::length_error("pair list: more than 2^32 disks");
  const int C = columns_;
  const double L = L_, inv_L = 1.0 / L_, rc2 = cutoff_ * cutoff_;

  // 1. Column of each disk from its wrapped x; counting sort by column.
  column_start_.assign(C + 1, 0);
  order_.resize(n);
  std::vector<std::uint32_t>& order = order_;
  auto column_of = [&](std::size_t i) {
    double xw = s.x[i] - L * std::floor(s.x[i] * inv_L);
    if (!(xw >= 0.0 && xw < L)) xw = 0.0;  // NaN (the run fails on it elsewhere) or rounding at L
    int c = static_cast<int>(xw * C * inv_L);
    return std::clamp(c, 0, C - 1);
  };
  for (std::size_t i = 0; i < n; ++i) ++column_start_[column_of(i) + 1];
  for (int c = 0; c < C; ++c) column_start_[c + 1] += column_start_[c];
  fill_.assign(column_start_.begin(), column_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[fill_[column_of(i)]++] = static_cast<std::uint32_t>(i);
  // 2. Each column by height (index breaks ties, so the order is fixed).
  for (int c = 0; c < C; ++c) {
    std::sort(order.begin() + column_start_[c], order.begin() + column_start_[c + 1],
              [&](std::uint32_t a, std::uint32_t b) { return s.y[a] < s.y[b] || (s.y[a] == s.y[b] && a < b); });
  }
  column_y_.resize(n);
  for (std::size_t k = 0; k < n; ++k) column_y_[k] = s.y[order[k]];

  // 3. Pairs within the cutoff: same column, then the next column (periodic).
  pairs_.clear();
  auto consider = [&](std::uint32_t a, std::uint32_t b) {
    double dx = s.x[b] - s.x[a];
    dx -= L * std::nearbyint(dx * inv_L);
    const double dy = s.y[b] - s.y[a];
    if (dx * dx + dy * dy < rc2) {
      const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
      pairs_.push_back((lo << 32) | hi);
    }
  };
  for (int c = 0; c < C; ++c) {
    const std::uint32_t b0 = column_start_[c], b1 = column_start_[c + 1];
    const int cn = (c + 1) % C;
    const std::uint32_t n0 = column_start_[cn], n1 = column_start_[cn + 1];
    for (std::uint32_t ka = b0; ka < b1; ++ka) {
      const double ya = column_y_[ka];
      for (std::uint32_t kb = ka + 1; kb < b1 && column_y_[kb] - ya < cutoff_; ++kb) consider(order[ka], order[kb]);
      if (C == 1) continue;
      std::uint32_t kb = static_cast<std::uint32_t>(
          std::lower_bound(column_y_.begin() + n0, column_y_.begin() + n1, ya - cutoff_) - column_y_.begin());
      for (; kb < n1 && column_y_[kb] < ya + cutoff_; ++kb) consider(order[ka], order[kb]);
    }
  }
  std::sort(pairs_.begin(), pairs_.end());

  // 4. CSR rows; tell the stores which pairs survive (both lists sorted by j).
  // The new list is built in the spare buffers and swapped in, so a warm
  // rebuild allocates nothing.
  std::vector<std::uint32_t>& row_start = spare_row_start_;
  std::vector<std::uint32_t>& neighbour = spare_neighbour_;
  std::vector<std::uint32_t>& owner = spare_owner_;
  row_start.assign(n + 1, 0);
  neighbour.resize(pairs_.size());
  owner.resize(pairs_.size());
  for (std::uint64_t p : pairs_) ++row_start[(p >> 32) + 1];
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] += row_start[i];
  for (std::size_t e = 0; e < pairs_.size(); ++e) {
    neighbour[e] = static_cast<std::uint32_t>(pairs_[e] & 0xffffffffULL);
    owner[e] = static_cast<std::uint32_t>(pairs_[e] >> 32);
  }

  if (!stores_.empty()) {
    // Which old entry each new one continues (both lists sorted by j in each row).
    from_.assign(neighbour.size(), -1);
    if (row_start_.size() == n + 1) {
      for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t eo = row_start_[i], eo_end = row_start_[i + 1];
        for (std::uint32_t e = row_start[i]; e < row_start[i + 1]; ++e) {
          while (eo < eo_end && neighbour_[eo] < neighbour[e]) ++eo;
          if (eo < eo_end && neighbour_[eo] == neighbour[e]) from_[e] = eo;
        }
      }
    }
    for (PairStore* store : stores_) store->carry(from_);
  }
  row_start_.swap(row_start);
  neighbour_.swap(neighbour);
  owner_.swap(owner);
  x_ref_.assign(s.x.begin(), s.x.end());
  y_ref_.assign(s.y.begin(), s.y.end());
  ++builds_;
}

}  // namespace granflow::sim
