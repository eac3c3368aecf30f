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
[[gnu::always_inline]] inline void predict_values(double& q, double& v, double& a, double& b, double& c, double e,
                                                  const double (&h)[6]) {
  // Taylor (Pascal-triangle) predictor; FLOPS: 28
  q += h[1] * v + h[2] * a + h[3] * b + h[4] * c + h[5] * e;
  v += h[1] * a + h[2] * b + h[3] * c + h[4] * e;
  a += h[1] * b + h[2] * c + h[3] * e;
  b += h[1] * c + h[2] * e;
  c += h[1] * e;
}
[[gnu::always_inline]] inline void correct_values(double& q, double& v, double& a, double& b, double& c, double& e,
                                                  double a_new, const double (&k)[6]) {  // FLOPS: 11
  const double da = a_new - a;
  q += k[0] * da;
  v += k[1] * da;
  a = a_new;
  b += k[3] * da;
  c += k[4] * da;
  e += k[5] * da;
}
[[gnu::always_inline]] inline void predict_at(std::size_t i, double* __restrict q, double* __restrict v,
                                              double* __restrict a, double* __restrict b, double* __restrict c,
                                              const double* __restrict e, const double (&h)[6]) {
  predict_values(q[i], v[i], a[i], b[i], c[i], e[i], h);
}
[[gnu::always_inline]] inline void correct_at(std::size_t i, double* __restrict q, double* __restrict v,
                                              double* __restrict a, double* __restrict b, double* __restrict c,
                                              double* __restrict e, const double* __restrict a_new,
                                              const double (&k)[6]) {
  correct_values(q[i], v[i], a[i], b[i], c[i], e[i], a_new[i], k);
}
// A step's corrector, x put back into [0, L) on channel x (Wrap), and the
// next step's predictor, in one pass (Integrator::correct_wrap_predict).
template <bool Wrap>
[[gnu::noinline]] void correct_predict_all(std::size_t n, double* __restrict q, double* __restrict v,
                                           double* __restrict a, double* __restrict b, double* __restrict c,
                                           double* __restrict e, const double* __restrict a_new,
                                           const double (&k)[6], const double (&h)[6], double L,
                                           double* __restrict x_corrected) {
  for (std::size_t i = 0; i < n; ++i) {
    double qi = q[i], vi = v[i], ai = a[i], bi = b[i], ci = c[i], ei = e[i];
    correct_values(qi, vi, ai, bi, ci, ei, a_new[i], k);
    if constexpr (Wrap) {
      qi = into_box(qi, L);
      x_corrected[i] = qi;
    }
    predict_values(qi, vi, ai, bi, ci, ei, h);
    q[i] = qi;
    v[i] = vi;
    a[i] = ai;
    b[i] = bi;
    c[i] = ci;
    e[i] = ei;
  }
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

namespace {
void predictor_powers(double dt, double (&h)[6]) {
  const double h2 = dt * dt / 2.0, h3 = h2 * dt / 3.0, h4 = h3 * dt / 4.0, h5 = h4 * dt / 5.0;
  h[0] = 1.0;
  h[1] = dt;
  h[2] = h2;
  h[3] = h3;
  h[4] = h4;
  h[5] = h5;
}
// Unscaled: x^(k) += c_k (k! / dt^k) (dt^2 / 2) (a_new - a_p).
void corrector_factors(double dt, double c0, double (&k)[6]) {
  k[0] = c0 * dt * dt / 2.0;
  k[1] = c1 * dt / 2.0;
  k[2] = 1.0;
  k[3] = c3 * 3.0 / dt;
  k[4] = c4 * 12.0 / (dt * dt);
  k[5] = c5 * 60.0 / (dt * dt * dt);
}
}  // namespace

void Gear6::predict(double dt, const DiskRange& disks) {
  double h[6];
  predictor_powers(dt, h);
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
  double k[6];
  corrector_factors(dt, c0_, k);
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

void Gear6::correct_wrap_predict(double dt, double L, double* x_corrected) {
  double k[6], h[6];
  corrector_factors(dt, c0_, k);
  predictor_powers(dt, h);
  const std::size_t n = a_.empty() ? 0 : a_[0].size();
  for (std::size_t ch = 0; ch < channels_.size(); ++ch) {
    const Channel& m = channels_[ch];
    if (ch == 0)
      correct_predict_all<true>(n, m.q, m.v, a_[ch].data(), b_[ch].data(), c_[ch].data(), e_[ch].data(), m.a, k, h,
                                L, x_corrected);
    else
      correct_predict_all<false>(n, m.q, m.v, a_[ch].data(), b_[ch].data(), c_[ch].data(), e_[ch].data(), m.a, k,
                                 h, L, nullptr);
  }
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
