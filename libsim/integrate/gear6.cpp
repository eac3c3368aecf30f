// gear6: the 6-value Gear predictor-corrector for second-order equations (q and
// its first five time derivatives). Corrector coefficients for the scaled
// derivatives r_k = (dt^k / k!) d^k q / dt^k, from Allen & Tildesley, Computer
// Simulation of Liquids (1987), Appendix E, Table E.1 (second-order equations,
// six values), after Gear (1971):
//   c0 = 3/16, c1 = 251/360, c2 = 1, c3 = 11/18, c4 = 1/6, c5 = 1/60.
// The table's c0 is 3/20 for forces that depend on positions only; when the
// force depends on the velocity as well (y'' = f(y, y')) Gear's value is 3/16,
// the one the table's note gives for that case and the one DEM codes with
// dashpots use (e.g. Poeschel & Schwager, Computational Granular Dynamics, 2005).
// Every force here has a dashpot, so gear6 takes 3/16. The choice is checked,
// not trusted: tests/sim/test_stability.cpp measures the global order of both
// values on the damped oscillator (3/16 keeps a higher order there, 3/20 does
// not) and libsim/integrate/stability.cpp gives both stability bounds.
//
// Forces are evaluated once per step at the predicted positions and
// velocities, as in gear3. Stored unscaled (q, v, a, b = da/dt, c = d2a/dt2,
// e = d3a/dt3). With delta = (dt^2/2)(a_new - a_p) the scaled corrector is
// r_k += c_k delta, that is:
//   q += c0 delta, v += c1 delta / dt, a = a_new, b += c3 delta 3!/dt^3 ... (below).
#include <cmath>
#include <vector>

#include "libsim/integrate/gear6.hpp"

namespace granflow::sim {

namespace {
constexpr double c1 = 251.0 / 360.0, c3 = 11.0 / 18.0, c4 = 1.0 / 6.0, c5 = 1.0 / 60.0;  // c2 = 1
}

void Gear6::bind(std::span<const Channel> channels, std::size_t n) {
  channels_.assign(channels.begin(), channels.end());
  for (auto* arr : {&a_, &b_, &c_, &e_}) arr->assign(channels_.size(), std::vector<double>(n, 0.0));
}

void Gear6::start() {
  // Higher derivatives start at zero: the start-up error is that of a
  // constant-acceleration step, as for gear3.
  for (std::size_t ch = 0; ch < channels_.size(); ++ch) {
    const std::size_t n = a_[ch].size();
    for (std::size_t i = 0; i < n; ++i) {
      a_[ch][i] = channels_[ch].a[i];
      b_[ch][i] = c_[ch][i] = e_[ch][i] = 0.0;
    }
  }
}

// One disk's predictor and corrector on one channel, the body of every loop
// below (the same bits whichever loop steps a disk); the all-disk loops in
// functions of restrict parameters that are not inlined, which GCC 12
// vectorises without runtime alias checks (as gear3's).
namespace {
[[gnu::always_inline]] inline void predict_at(std::size_t i, double* __restrict q, double* __restrict v,
                                              double* __restrict a, double* __restrict b, double* __restrict c,
                                              const double* __restrict e, const double (&h)[6]) {
  // Taylor (Pascal-triangle) predictor; FLOPS: 28
  q[i] += h[1] * v[i] + h[2] * a[i] + h[3] * b[i] + h[4] * c[i] + h[5] * e[i];
  v[i] += h[1] * a[i] + h[2] * b[i] + h[3] * c[i] + h[4] * e[i];
  a[i] += h[1] * b[i] + h[2] * c[i] + h[3] * e[i];
  b[i] += h[1] * c[i] + h[2] * e[i];
  c[i] += h[1] * e[i];
}
[[gnu::always_inline]] inline void correct_at(std::size_t i, double* __restrict q, double* __restrict v,
                                              double* __restrict a, double* __restrict b, double* __restrict c,
                                              double* __restrict e, const double* __restrict a_new,
                                              const double (&k)[6]) {  // FLOPS: 11
  const double da = a_new[i] - a[i];
  q[i] += k[0] * da;
  v[i] += k[1] * da;
  a[i] = a_new[i];
  b[i] += k[3] * da;
  c[i] += k[4] * da;
  e[i] += k[5] * da;
}
[[gnu::noinline]] void predict_all(std::size_t n, double* __restrict q, double* __restrict v, double* __restrict a,
                                   double* __restrict b, double* __restrict c, const double* __restrict e,
                                   const double (&h)[6]) {
  for (std::size_t i = 0; i < n; ++i) predict_at(i, q, v, a, b, c, e, h);
}
[[gnu::noinline]] void correct_all(std::size_t n, double* __restrict q, double* __restrict v, double* __restrict a,
                                   double* __restrict b, double* __restrict c, double* __restrict e,
                                   const double* __restrict a_new, const double (&k)[6]) {
  for (std::size_t i = 0; i < n; ++i) correct_at(i, q, v, a, b, c, e, a_new, k);
}
}  // namespace

void Gear6::predict(double dt) { predict(dt, DiskRange::all(a_.empty() ? 0 : a_[0].size())); }
void Gear6::correct(double dt) { correct(dt, DiskRange::all(a_.empty() ? 0 : a_[0].size())); }

void Gear6::predict(double dt, const DiskRange& disks) {
  const double h2 = dt * dt / 2.0, h3 = h2 * dt / 3.0, h4 = h3 * dt / 4.0, h5 = h4 * dt / 5.0;
  const double h[6] = {1.0, dt, h2, h3, h4, h5};
  const std::size_t channels = channels_.size();
  if (DiskRange list; disks.listed(list)) {  // disk by disk, every channel of one disk in turn
    for (std::size_t k = 0; k < list.count; ++k)
      for (std::size_t ch = 0; ch < channels; ++ch)
        predict_at(list.index[k], channels_[ch].q, channels_[ch].v, a_[ch].data(), b_[ch].data(), c_[ch].data(),
                   e_[ch].data(), h);
    return;
  }
  for (std::size_t ch = 0; ch < channels; ++ch)
    predict_all(disks.count, channels_[ch].q, channels_[ch].v, a_[ch].data(), b_[ch].data(), c_[ch].data(),
                e_[ch].data(), h);
}

void Gear6::correct(double dt, const DiskRange& disks) {
  // Unscaled: x^(k) += c_k (k! / dt^k) (dt^2 / 2) (a_new - a_p).
  const double k[6] = {c0_ * dt * dt / 2.0, c1 * dt / 2.0, 1.0, c3 * 3.0 / dt, c4 * 12.0 / (dt * dt),
                       c5 * 60.0 / (dt * dt * dt)};
  const std::size_t channels = channels_.size();
  if (DiskRange list; disks.listed(list)) {
    for (std::size_t n = 0; n < list.count; ++n)
      for (std::size_t ch = 0; ch < channels; ++ch)
        correct_at(list.index[n], channels_[ch].q, channels_[ch].v, a_[ch].data(), b_[ch].data(), c_[ch].data(),
                   e_[ch].data(), channels_[ch].a, k);
    return;
  }
  for (std::size_t ch = 0; ch < channels; ++ch)
    correct_all(disks.count, channels_[ch].q, channels_[ch].v, a_[ch].data(), b_[ch].data(), c_[ch].data(),
                e_[ch].data(), channels_[ch].a, k);
}

bool Gear6::in_free_flight(std::size_t i, std::span<const double> g, double dt) const {
  for (std::size_t ch = 0; ch < channels_.size(); ++ch) {
    const double change = std::abs(b_[ch][i] * dt) + std::abs(c_[ch][i] * dt * dt) + std::abs(e_[ch][i] * dt * dt * dt);
    if (a_[ch][i] != g[ch] || !(change <= 1e-15)) return false;
  }
  return true;
}

void Gear6::enter_free_flight(std::size_t i) {
  for (auto* arr : {&b_, &c_, &e_})
    for (auto& d : *arr) d[i] = 0.0;
}

std::vector<std::pair<std::string, std::vector<double>*>> Gear6::own_arrays() {
  std::vector<std::pair<std::string, std::vector<double>*>> out;
  for (std::size_t ch = 0; ch < channels_.size(); ++ch) {
    const std::string k = std::to_string(ch);
    out.emplace_back("a" + k, &a_[ch]);
    out.emplace_back("b" + k, &b_[ch]);
    out.emplace_back("c" + k, &c_[ch]);
    out.emplace_back("e" + k, &e_[ch]);
  }
  return out;
}

}  // namespace granflow::sim
