#include "libsim/integrate/velocity_verlet.hpp"

namespace granflow::sim {

void VelocityVerlet::bind(std::span<const Channel> channels, std::size_t n) {
  channels_.assign(channels.begin(), channels.end());
  a_.assign(channels_.size(), std::vector<double>(n, 0.0));
}

void VelocityVerlet::start() {
  for (std::size_t c = 0; c < channels_.size(); ++c)
    for (std::size_t i = 0; i < a_[c].size(); ++i) a_[c][i] = channels_[c].a[i];
}

// One disk's kick-drift and kick on one channel, the body of every loop below
// (the same bits whichever loop steps a disk); the all-disk loops in functions
// of restrict parameters that are not inlined, which GCC 12 vectorises
// without runtime alias checks (as gear3's).
namespace {
[[gnu::always_inline]] inline void kick_drift(std::size_t i, double* __restrict q, double* __restrict v,
                                              const double* __restrict a, double dt, double half) {
  v[i] += half * a[i];  // kick
  q[i] += dt * v[i];    // drift
}
[[gnu::always_inline]] inline void kick(std::size_t i, double* __restrict v, double* __restrict a,
                                        const double* __restrict a_new, double half) {
  v[i] += half * a_new[i];  // kick
  a[i] = a_new[i];
}
// A step's last kick and the next step's kick-drift on one channel, x put
// back into [0, L) in between on channel x (Wrap; the kick leaves q as it is).
template <bool Wrap>
[[gnu::noinline]] void kick_then_kick_drift_all(std::size_t n, double* __restrict q, double* __restrict v,
                                                double* __restrict a, const double* __restrict a_new, double dt,
                                                double half, double L, double* __restrict x_corrected) {
  for (std::size_t i = 0; i < n; ++i) {
    double qi = q[i], vi = v[i];
    const double ai = a_new[i];
    vi += half * ai;  // kick
    if constexpr (Wrap) {
      qi = into_box(qi, L);
      x_corrected[i] = qi;
    }
    vi += half * ai;  // the next step's kick
    qi += dt * vi;    // drift
    q[i] = qi;
    v[i] = vi;
    a[i] = ai;
  }
}
[[gnu::noinline]] void kick_drift_all(std::size_t n, double* __restrict q, double* __restrict v,
                                      const double* __restrict a, double dt, double half) {
  for (std::size_t i = 0; i < n; ++i) kick_drift(i, q, v, a, dt, half);
}
[[gnu::noinline]] void kick_all(std::size_t n, double* __restrict v, double* __restrict a,
                                const double* __restrict a_new, double half) {
  for (std::size_t i = 0; i < n; ++i) kick(i, v, a, a_new, half);
}
}  // namespace

void VelocityVerlet::predict(double dt) { predict(dt, DiskRange::all(a_.empty() ? 0 : a_[0].size())); }
void VelocityVerlet::correct(double dt) { correct(dt, DiskRange::all(a_.empty() ? 0 : a_[0].size())); }

// A list of disks (those stepped while the others fly) disk by disk, every
// channel of one disk in turn: the loop's set-up once per call.
void VelocityVerlet::predict(double dt, const DiskRange& disks) {
  const double half = 0.5 * dt;
  if (DiskRange list; disks.listed(list)) {
    for (std::size_t k = 0; k < list.count; ++k)
      for (std::size_t c = 0; c < channels_.size(); ++c)
        kick_drift(list.index[k], channels_[c].q, channels_[c].v, a_[c].data(), dt, half);
    return;
  }
  for (std::size_t c = 0; c < channels_.size(); ++c)
    kick_drift_all(disks.count, channels_[c].q, channels_[c].v, a_[c].data(), dt, half);
}

void VelocityVerlet::correct(double dt, const DiskRange& disks) {
  const double half = 0.5 * dt;
  if (DiskRange list; disks.listed(list)) {
    for (std::size_t k = 0; k < list.count; ++k)
      for (std::size_t c = 0; c < channels_.size(); ++c)
        kick(list.index[k], channels_[c].v, a_[c].data(), channels_[c].a, half);
    return;
  }
  for (std::size_t c = 0; c < channels_.size(); ++c)
    kick_all(disks.count, channels_[c].v, a_[c].data(), channels_[c].a, half);
}

void VelocityVerlet::correct_wrap_predict(double dt, double L, double* x_corrected) {
  const double half = 0.5 * dt;
  const std::size_t n = a_.empty() ? 0 : a_[0].size();
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    const Channel& m = channels_[c];
    if (c == 0)
      kick_then_kick_drift_all<true>(n, m.q, m.v, a_[c].data(), m.a, dt, half, L, x_corrected);
    else
      kick_then_kick_drift_all<false>(n, m.q, m.v, a_[c].data(), m.a, dt, half, L, nullptr);
  }
}

void VelocityVerlet::enter_free_flight(std::size_t) {}  // no higher derivatives

bool VelocityVerlet::in_free_flight(std::size_t i, std::span<const double> g, double) const {
  for (std::size_t c = 0; c < channels_.size(); ++c)
    if (a_[c][i] != g[c]) return false;
  return true;
}

std::vector<std::pair<std::string, std::vector<double>*>> VelocityVerlet::own_arrays() {
  std::vector<std::pair<std::string, std::vector<double>*>> out;
  for (std::size_t c = 0; c < channels_.size(); ++c) out.emplace_back(std::string(1, 'a').append(std::to_string(c)), &a_[c]);
  return out;
}

}  // namespace granflow::sim
