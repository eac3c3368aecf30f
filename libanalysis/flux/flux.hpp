#pragma once
// The flux Phi(t): particles passing x = L/2 per interval Delta t, from the
// crossing events a run records (docs/model.md, Observables).

#include <cstddef>
#include <span>
#include <vector>

namespace granflow::analysis {

/// A table of crossings of x = L/2, one entry per event, as a run file
/// stores it. direction: +1 down-slope (increasing x), -1 up-slope.
/// particle may be empty; it is checked for length but not used by the counts.
struct CrossingEvents {
  std::span<const double> time;
  std::span<const int> particle;
  std::span<const int> direction;
};

/// Counts per bin k = 0..size()-1 covering [t0 + k dt, t0 + (k+1) dt).
struct FluxSeries {
  double t0 = 0.0;
  double dt = 10.0;
  std::vector<double> net;    ///< Phi: down-slope minus up-slope crossings
  std::vector<double> gross;  ///< down-slope plus up-slope crossings
  std::vector<double> down;
  std::vector<double> up;

  [[nodiscard]] std::size_t size() const { return net.size(); }
  [[nodiscard]] double bin_start(std::size_t k) const { return t0 + static_cast<double>(k) * dt; }
  [[nodiscard]] double bin_centre(std::size_t k) const { return t0 + (static_cast<double>(k) + 0.5) * dt; }
  /// First bin starting at or after t (size() if none).
  [[nodiscard]] std::size_t first_bin_from(double t) const;
};

/// Bins the events with t0 <= time < t0 + size() dt, size() = the number of
/// whole bins in [t0, t1] (a trailing partial bin would count low and is
/// dropped). Default Delta t = 10 (the paper's). Throws on a direction other
/// than +-1, on dt <= 0 or t1 <= t0, or on mismatched spans.
[[nodiscard]] FluxSeries bin_flux(const CrossingEvents& events, double t0, double t1, double dt = 10.0);

}  // namespace granflow::analysis
