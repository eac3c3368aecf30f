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

void VelocityVerlet::predict(double dt) { predict(dt, DiskRange::all(a_.empty() ? 0 : a_[0].size())); }
void VelocityVerlet::correct(double dt) { correct(dt, DiskRange::all(a_.empty() ? 0 : a_[0].size())); }

void VelocityVerlet::predict(double dt, const DiskRange& disks) {
  const double half = 0.5 * dt;
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    double* __restrict q = channels_[c].q;
    double* __restrict v = channels_[c].v;
    const double* __restrict a = a_[c].data();
    disks.for_each([&](std::size_t i) {
      v[i] += half * a[i];  // kick
      q[i] += dt * v[i];    // drift
    });
  }
}

void VelocityVerlet::correct(double dt, const DiskRange& disks) {
  const double half = 0.5 * dt;
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    double* __restrict v = channels_[c].v;
    const double* __restrict a_new = channels_[c].a;
    double* __restrict a = a_[c].data();
    disks.for_each([&](std::size_t i) {
      v[i] += half * a_new[i];  // kick
      a[i] = a_new[i];
    });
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
