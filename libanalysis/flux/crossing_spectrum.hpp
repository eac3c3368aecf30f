#pragma once
// The spectrum of the crossing events themselves, as a marked point process
// (mark +1 down-slope, -1 up-slope): no flux bins, hence no aliasing of the
// lap frequency of single disks. Lines are judged against a local background
// (the median of the neighbouring ordinates), so a smooth non-flat spectrum
// (renewal, clustered-in-time crossings) is not taken for a line.

#include <cstddef>
#include <limits>
#include <vector>

#include "libanalysis/flux/flux.hpp"

namespace granflow::analysis {

struct CrossingSpectrumOptions {
  /// Events are counted in bins of width delta (then one FFT, FFTW). delta <= 0:
  /// the fastest disk's lap time / resolution (a disk with lap tau crosses once
  /// per tau, so Nyquist = resolution / (2 tau) stays far above its line and
  /// its first harmonics). The binning only sets the grid's top: the count
  /// series of a Poisson process is white at any delta.
  double delta = 0.0;
  double resolution = 16.0;
  /// Search band: [ordinate neighbours + 1, f_max]; f_max <= 0: harmonics x
  /// the fastest lap frequency (or half of Nyquist when there are no disk ids).
  double f_max = 0.0;
  double harmonics = 4.0;
  /// Background at ordinate k: the h-th smallest of the 2h ordinates
  /// k-h..k-1, k+1..k+h (the lower median). h = neighbours when > 0; 0: from
  /// the laps in the record, h = clamp(f_lap T / 4, min_neighbours,
  /// max_neighbours), so the window spans +-25% of the lap frequency at most
  /// and the lines of many disks with slightly different speeds (a small box)
  /// do not raise their own background; 8 without a lap frequency.
  std::size_t neighbours = 0;
  std::size_t min_neighbours = 8, max_neighbours = 64;
  /// A comb (a narrow cluster passing: lines at j f_0) is reported at its
  /// fundamental: the tested line is replaced by f/j (j = max_subharmonic..2)
  /// when the ordinate there is significant on its own.
  std::size_t max_subharmonic = 4;
  double alpha = 0.01;
  std::size_t max_bins = std::size_t{1} << 22;  ///< longer grids: delta is raised (said in the result)
};

struct CrossingSpectrum {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double t_begin = nan, t_end = nan;  ///< events with t_begin <= t < t_end, T = t_end - t_begin
  std::size_t events = 0;
  double delta = nan;                 ///< bin width used
  bool delta_raised = false;          ///< max_bins forced a coarser delta than asked
  /// Per-disk laps: mean lap frequency <u>/L = net crossings / (n T) and the
  /// fastest disk's (largest |net_i| / T); NaN without particle ids.
  double lap_frequency = nan, fastest_lap_frequency = nan;
  std::vector<double> frequency, power, background;  ///< ordinates k / T, k = 0..; power = |sum_j m_j e^{-2 pi i f t_j}|^2 / N
  std::size_t band_first = 0, band_last = 0;         ///< searched ordinates
  std::size_t neighbours = 0; ///< h used
  std::size_t peak = 0;       ///< ordinate of the tested line (the largest power / background, or its fundamental)
  std::size_t strongest = 0;  ///< ordinate of the largest power / background in the band
  std::size_t subharmonic = 1;  ///< strongest = about subharmonic x peak
  double ratio = nan;         ///< R at the strongest ordinate (the search's maximum, the test statistic)
  double p_single = nan;      ///< P(I / background >= R) at one ordinate, exact for i.i.d. Exp(1) ordinates
  double p_value = nan;       ///< Sidak over the band: 1 - (1 - p_single)^m
  bool significant = false;   ///< p_value <= alpha
  double alpha = nan;
  double frequency_refined = nan, period = nan;  ///< maximum of the exact periodogram within +-1/T of the peak
};

/// events: the crossing table (time, particle ids 1..n or empty, direction).
/// n_particles: the number of disks (for the mean lap frequency); 0 when unknown.
/// Throws on t_end <= t_begin, fewer than 2 events, or a band with no ordinate.
[[nodiscard]] CrossingSpectrum crossing_spectrum(const CrossingEvents& events, double t_begin, double t_end,
                                                 std::size_t n_particles, const CrossingSpectrumOptions& options = {});

/// Exact periodogram |sum_j m_j e^{-2 pi i f t_j} - (sum m / T) int e^{-2 pi i f t} dt|^2 / N at f
/// (the mean rate removed as for the binned series).
[[nodiscard]] double crossing_periodogram(const CrossingEvents& events, double t_begin, double t_end, double f);

/// P(Exp(1) >= r X_(j)) with X_(j) the j-th smallest of w further i.i.d. Exp(1):
/// prod_{i=1..j} (w - i + 1) / (w - i + 1 + r) (Renyi's representation of
/// exponential order statistics).
[[nodiscard]] double ratio_to_order_statistic_p(double r, std::size_t w, std::size_t j);

}  // namespace granflow::analysis
