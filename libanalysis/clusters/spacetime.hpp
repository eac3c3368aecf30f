#pragma once
// Space-time analysis of the line density n(x, t) from evenly spaced
// snapshots: a 2D FFT (FFTW) gives, per spatial mode m (wavenumber
// k = 2 pi m / L), the temporal spectrum; its line gives the mode's phase
// speed c = f L / m (f > 0: travelling down-slope). The amplitude |n_m(t)|
// over time gives the mode's growth rate sigma(k) (kinematic-wave view).

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace granflow::analysis {

/// Counts per bin, frames x bins row-major, frames dt apart.
struct DensityField {
  double L = 0.0;
  double t0 = 0.0;
  double dt = 0.0;
  std::size_t bins = 0;
  std::size_t particles = 0;
  std::vector<double> counts;
  [[nodiscard]] std::size_t frames() const { return bins ? counts.size() / bins : 0; }
};

/// Appends one frame: histogram of x (wrapped into [0, L)) in field.bins bins.
void add_frame(DensityField& field, std::span<const double> x);

struct SpaceTimeOptions {
  /// Modes m = 1..max_mode (0: bins / 4, where binning still passes > 90% of
  /// a mode's amplitude).
  std::size_t max_mode = 0;
  /// Mode m is resolved in time when a wave of speed margin x |u| (u: the
  /// disks' mean velocity) moves less than half its wavelength per frame:
  /// L / (2 m dt) >= margin |u|. Faster waves would alias.
  double speed_margin = 2.0;
  std::size_t growth_blocks = 16;  ///< block means of |n_m|^2 for sigma(k)
};

struct ModeSummary {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::size_t m = 0;
  double k = nan;               ///< 2 pi m / L
  double power = nan;           ///< mean |n_m(t)|^2 / n: 1 for independent uniform disks
  bool resolved = false;        ///< see SpaceTimeOptions::speed_margin
  double nyquist_speed = nan;   ///< L / (2 m dt)
  double frequency = nan;       ///< signed, of the largest temporal ordinate (refined)
  double phase_speed = nan;     ///< frequency L / m
  double line_fraction = nan;   ///< share of the mode's power within +-2 ordinates of its line
  double growth_rate = nan, growth_error = nan;  ///< sigma: d ln|n_m| / dt over the growth window
};

struct SpaceTime {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double L = nan, t0 = nan, dt = nan;
  std::size_t frames = 0, bins = 0;
  double mean_speed = nan;                  ///< the disks' mean velocity given
  std::vector<ModeSummary> modes;           ///< m = 1..max_mode
  std::size_t dominant = 0;                 ///< index into modes: the resolved one with the largest power (modes.size(): none)
  double growth_begin = nan, growth_end = nan;  ///< the window of sigma(k): from t0 to the block where the dominant mode peaks
  /// The space-time power |N(m, f)|^2 / (n frames) on m = 1..max_mode (rows) x
  /// signed frequency (columns, ascending), for the figure.
  std::vector<double> frequency;
  std::vector<double> power;
};

/// Needs >= 8 frames and >= 4 bins; throws otherwise (the message names the count).
[[nodiscard]] SpaceTime space_time(const DensityField& field, double mean_speed, const SpaceTimeOptions& options = {});

}  // namespace granflow::analysis
