#include "libsim/neighbor/close_pairs.hpp"

#include <algorithm>
#include <cmath>

#include "libsim/core/units.hpp"

namespace granflow::sim {

bool ClosePairs::update(PairList& list, const State& s) {
  const std::size_t n = s.size();
  const double half_skin = 0.5 * list.skin(), half_close = 0.5 * skin_;
  const bool made = made_ && list_version_ == list.version() && x_ref_.size() == n;
  if (list.x_ref().size() != n) {
    list.build(s);
  } else if (made && list_holds_) {
    // The list provably holds while the set does (below): one test a step.
    if (!any_moved_beyond(s.x.data(), s.y.data(), x_ref_.data(), y_ref_.data(), n, list.L(), half_close)) return false;
    if (list.needs_rebuild(s)) list.build(s);
  } else if (made) {
    const unsigned moved = any_moved_beyond(s.x.data(), s.y.data(), list.x_ref().data(), list.y_ref().data(),
                                            half_skin, x_ref_.data(), y_ref_.data(), half_close, n, list.L());
    if (moved & 1u) list.build(s);
    else if (!(moved & 2u)) return false;
  } else if (list.needs_rebuild(s)) {
    list.build(s);
  }
  const double L = list.L(), half = 0.5 * L, reach = kDiameter + skin_, reach2 = reach * reach;
  const std::uint32_t* __restrict owner = list.owner().data();
  const std::uint32_t* __restrict nbr = list.neighbour().data();
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const std::size_t pairs = list.neighbour().size();
  entry_.clear();
  owner_.clear();
  neighbour_.clear();
  for (std::size_t e = 0; e < pairs; ++e) {
    const double rx = min_image_x(x[nbr[e]] - x[owner[e]], half, L);  // as the pair pass folds it
    const double ry = y[nbr[e]] - y[owner[e]];
    if (rx * rx + ry * ry < reach2) {
      entry_.push_back(static_cast<std::uint32_t>(e));
      owner_.push_back(owner[e]);
      neighbour_.push_back(nbr[e]);
    }
  }
  x_ref_.assign(s.x.begin(), s.x.end());
  y_ref_.assign(s.y.begin(), s.y.end());
  // While every disk stays within skin_close/2 of here, none is more than its
  // displacement now plus that from its list reference: if the largest of
  // those stays below skin/2 (with room for round-off), the list's own test
  // cannot fire before the set's, and is skipped until then.
  double most2 = 0.0;
  const double* __restrict xl = list.x_ref().data();
  const double* __restrict yl = list.y_ref().data();
  for (std::size_t i = 0; i < n; ++i) {
    double dx = x[i] - xl[i];
    dx = dx > half ? dx - L : dx;
    dx = dx < -half ? dx + L : dx;
    const double dy = y[i] - yl[i];
    most2 = std::max(most2, dx * dx + dy * dy);
  }
  list_holds_ = std::sqrt(most2) + half_close <= half_skin - 1e-9 * (1.0 + half_skin + L);
  list_version_ = list.version();
  made_ = true;
  return true;
}

}  // namespace granflow::sim
