// gear3: the paper's "predictor-corrector method in the third order", taken as
// the 4-value Gear scheme for second-order equations (q and its first three time
// derivatives). Corrector coefficients 1/6, 5/6, 1, 1/3 for the scaled
// derivatives: Allen & Tildesley, Computer Simulation of Liquids (1987),
// Appendix E, Table E.1 (second-order equations, four values). Forces are
// evaluated once per step at the predicted positions and velocities.
//
// Stored unscaled (q, v, a, j = da/dt) so that a disk in free flight can later
// be advanced in one jump. In scaled form, with delta = (dt^2/2)(a_new - a_p):
//   q += c0 delta, dt v += c1 delta, (dt^2/2) a += c2 delta, (dt^3/6) j += c3 delta.
#include <cmath>
#include <type_traits>
#include <vector>

#include "libsim/integrate/gear3.hpp"

namespace granflow::sim {

namespace {
using gear3::predict_values;
using gear3::correct_values;
}

void Gear3::bind(std::span<const Channel> channels, std::size_t n) {
  channels_.assign(channels.begin(), channels.end());
  a_.assign(channels_.size(), std::vector<double>(n, 0.0));
  j_.assign(channels_.size(), std::vector<double>(n, 0.0));
  arrays_.clear();
  for (std::size_t c = 0; c < channels_.size(); ++c)
    arrays_.push_back({channels_[c].q, channels_[c].v, a_[c].data(), j_[c].data(), channels_[c].a});
}

void Gear3::start() {
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    const std::size_t n = a_[c].size();
    for (std::size_t i = 0; i < n; ++i) {
      a_[c][i] = channels_[c].a[i];
      j_[c][i] = 0.0;
    }
  }
}

namespace {
[[gnu::always_inline]] inline void predict_at(std::size_t i, double* __restrict q, double* __restrict v,
                                              double* __restrict a, const double* __restrict j, double dt, double h2,
                                              double h3) {
  predict_values(q[i], v[i], a[i], j[i], dt, h2, h3);
}
[[gnu::always_inline]] inline void correct_at(std::size_t i, double* __restrict q, double* __restrict v,
                                              double* __restrict a, double* __restrict j,
                                              const double* __restrict a_new, double kq, double kv, double kj) {
  correct_values(q[i], v[i], a[i], j[i], a_new[i], kq, kv, kj);
}
// Every disk of one channel. GCC 12 honours __restrict on the parameters of a
// function that is not inlined, so these loops vectorise without the runtime
// alias checks it added for restrict locals, a lambda's captures, and these
// same loops inlined into their caller (-fopt-info-vec: "versioned").
[[gnu::noinline]] void predict_all(std::size_t n, double* __restrict q, double* __restrict v,
                                   double* __restrict a, const double* __restrict j, double dt, double h2,
                                   double h3) {
  for (std::size_t i = 0; i < n; ++i) predict_at(i, q, v, a, j, dt, h2, h3);
}
[[gnu::noinline]] void correct_all(std::size_t n, double* __restrict q, double* __restrict v,
                                   double* __restrict a, double* __restrict j, const double* __restrict a_new,
                                   double kq, double kv, double kj) {
  for (std::size_t i = 0; i < n; ++i) correct_at(i, q, v, a, j, a_new, kq, kv, kj);
}
// One step's corrector and the next step's predictor on one channel, with
// the wrap in between on channel x (Wrap; the corrected x to x_corrected):
// the loads and stores of one pass instead of three.
template <bool Wrap>
[[gnu::noinline]] void correct_predict_all(std::size_t n, double* __restrict q, double* __restrict v,
                                           double* __restrict a, double* __restrict j,
                                           const double* __restrict a_new, double kq, double kv, double kj,
                                           double dt, double h2, double h3, double L,
                                           double* __restrict x_corrected) {
  for (std::size_t i = 0; i < n; ++i) {
    double qi = q[i], vi = v[i], ai = a[i], ji = j[i];
    correct_values(qi, vi, ai, ji, a_new[i], kq, kv, kj);
    if constexpr (Wrap) {
      qi = into_box(qi, L);
      x_corrected[i] = qi;
    }
    predict_values(qi, vi, ai, ji, dt, h2, h3);
    q[i] = qi;
    v[i] = vi;
    a[i] = ai;
    j[i] = ji;
  }
}
// f(NC) with NC the channel count as a constant (2: x, y; 3: and the angle),
// or 0 for any other count, which the listed loops then read at run time.
// The constant unrolls the channels of a listed disk: against a run-time
// count, fig4 with jumps 4.67e8 against 4.56e8 mps/s, fig2 1.19e9 against
// 1.21e9 (pinned, three rounds); gear6 and Verlet keep the run-time count.
template <class F>
void with_channel_count(std::size_t channels, F&& f) {
  if (channels == 2) return f(std::integral_constant<std::size_t, 2>{});
  if (channels == 3) return f(std::integral_constant<std::size_t, 3>{});
  f(std::integral_constant<std::size_t, 0>{});
}
}  // namespace

void Gear3::predict(double dt) { predict(dt, DiskRange::all(a_.empty() ? 0 : a_[0].size())); }
void Gear3::correct(double dt) { correct(dt, DiskRange::all(a_.empty() ? 0 : a_[0].size())); }

// The index loops (the disks stepped while the others fly, or a box of a few
// disks) go disk by disk, every channel of one disk in turn, so a step of a
// few disks pays the loop's set-up once rather than once per channel. NC = 0:
// the number of channels known only at run time.
template <std::size_t NC>
void Gear3::predict_listed(double dt, const DiskRange& disks) {
  const gear3::Steps steps(dt);
  const double h2 = steps.h2, h3 = steps.h3;
  const std::size_t nc = NC ? NC : arrays_.size();
  for (std::size_t k = 0; k < disks.count; ++k) {
    const std::size_t i = disks.index[k];
    for (std::size_t c = 0; c < nc; ++c)
      predict_at(i, arrays_[c].q, arrays_[c].v, arrays_[c].a, arrays_[c].j, dt, h2, h3);
  }
}

template <std::size_t NC>
void Gear3::correct_listed(double dt, const DiskRange& disks) {
  const gear3::Steps steps(dt);
  const double kq = steps.kq, kv = steps.kv, kj = steps.kj;
  const std::size_t nc = NC ? NC : arrays_.size();
  for (std::size_t k = 0; k < disks.count; ++k) {
    const std::size_t i = disks.index[k];
    for (std::size_t c = 0; c < nc; ++c)
      correct_at(i, arrays_[c].q, arrays_[c].v, arrays_[c].a, arrays_[c].j, arrays_[c].a_new, kq, kv, kj);
  }
}

void Gear3::predict(double dt, const DiskRange& disks) {
  if (DiskRange list; disks.listed(list)) {
    return with_channel_count(arrays_.size(), [&](auto nc) { predict_listed<decltype(nc)::value>(dt, list); });
  }
  const gear3::Steps steps(dt);
  const double h2 = steps.h2, h3 = steps.h3;
  for (const Arrays& m : arrays_) predict_all(disks.count, m.q, m.v, m.a, m.j, dt, h2, h3);
}

void Gear3::correct(double dt, const DiskRange& disks) {
  if (DiskRange list; disks.listed(list)) {
    return with_channel_count(arrays_.size(), [&](auto nc) { correct_listed<decltype(nc)::value>(dt, list); });
  }
  const gear3::Steps steps(dt);
  const double kq = steps.kq, kv = steps.kv, kj = steps.kj;
  for (const Arrays& m : arrays_) correct_all(disks.count, m.q, m.v, m.a, m.j, m.a_new, kq, kv, kj);
}

void Gear3::correct_wrap_predict(double dt, double L, double* x_corrected) {
  const gear3::Steps steps(dt);
  const double kq = steps.kq, kv = steps.kv, kj = steps.kj;
  const double h2 = steps.h2, h3 = steps.h3;
  const std::size_t n = a_.empty() ? 0 : a_[0].size();
  for (std::size_t c = 0; c < arrays_.size(); ++c) {
    const Arrays& m = arrays_[c];
    if (c == 0)
      correct_predict_all<true>(n, m.q, m.v, m.a, m.j, m.a_new, kq, kv, kj, dt, h2, h3, L, x_corrected);
    else
      correct_predict_all<false>(n, m.q, m.v, m.a, m.j, m.a_new, kq, kv, kj, dt, h2, h3, L, nullptr);
  }
}

bool Gear3::in_free_flight(std::size_t i, std::span<const double> g, double dt) const {
  for (std::size_t c = 0; c < channels_.size(); ++c)
    if (a_[c][i] != g[c] || !(std::abs(j_[c][i] * dt) <= 1e-15)) return false;
  return true;
}

void Gear3::enter_free_flight(std::size_t i) {
  for (auto& j : j_) j[i] = 0.0;
}

std::vector<std::pair<std::string, std::vector<double>*>> Gear3::own_arrays() {
  std::vector<std::pair<std::string, std::vector<double>*>> out;
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    out.emplace_back(std::string(1, 'a').append(std::to_string(c)), &a_[c]);
    out.emplace_back(std::string(1, 'j').append(std::to_string(c)), &j_[c]);
  }
  return out;
}

}  // namespace granflow::sim
