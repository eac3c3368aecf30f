#include "libsim/neighbor/close_pairs.hpp"

#include "libsim/core/units.hpp"

namespace granflow::sim {

bool ClosePairs::update(PairList& list, const State& s) {
  const std::size_t n = s.size();
  if (made_ && list_version_ == list.version() && x_ref_.size() == n &&
      !any_moved_beyond(s.x.data(), s.y.data(), x_ref_.data(), y_ref_.data(), n, list.L(), 0.5 * skin_))
    return false;
  if (list.rows() != n || list.moved_beyond(s, 0.5 * (list.skin() - skin_))) list.build(s);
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
    double rx = x[nbr[e]] - x[owner[e]];
    rx = rx > half ? rx - L : rx;  // minimum image in x, as the pair pass folds it
    rx = rx < -half ? rx + L : rx;
    const double ry = y[nbr[e]] - y[owner[e]];
    if (rx * rx + ry * ry < reach2) {
      entry_.push_back(static_cast<std::uint32_t>(e));
      owner_.push_back(owner[e]);
      neighbour_.push_back(nbr[e]);
    }
  }
  x_ref_.assign(s.x.begin(), s.x.end());
  y_ref_.assign(s.y.begin(), s.y.end());
  list_version_ = list.version();
  made_ = true;
  ++refreshes_;
  return true;
}

}  // namespace granflow::sim
