#pragma once
// A random generator whose sequence is fixed by this code, not by a standard
// library's distribution implementation: a seed gives the same numbers on
// every machine. Used for the surrogate series of the red-noise test and by
// the tests' synthetic data.

#include <array>
#include <cstdint>
#include <span>

#include <gsl/gsl_rng.h>

#include "libsim/core/random.hpp"

namespace granflow::analysis {

/// splitmix64 (Steele, Lea & Flood 2014): one step of the 64-bit mixer, the
/// engine's own (libsim/core/random.hpp, header-only), so the mixer is written
/// once. Used to expand a seed into generator state and to derive stream seeds.
using sim::splitmix64;

/// A seed for stream `stream` of a computation seeded with `seed` (e.g.
/// synthetic realisation i of a test or of calibrate_analysis): two splitmix64
/// mixes, so neighbouring streams are uncorrelated.
///
/// Not sim::derive_seed (the seed of a study's task), though it does the same
/// job with another formula: the calibration figures libanalysis/README.md
/// quotes and the bands the suite asserts were measured on the streams of this
/// formula. Switching it redraws every synthetic series: the quoted rates move
/// (89 of 2000 false trends become 69) and Onset.SmallJumpOnRedNoiseDetectedAndLocated
/// fails. A new computation takes sim::derive_seed; this stays for those figures.
[[nodiscard]] std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream);

/// A seed fixed by a series' bits and `seed`: a Monte Carlo test seeded by
/// it gives the same data the same surrogates (reproducible) while different
/// series meet independent ones, as a false-alarm rate over many series needs.
[[nodiscard]] std::uint64_t data_seed(std::uint64_t seed, std::span<const double> x);

/// xoshiro256** (Blackman & Vigna 2018), state filled by splitmix64(seed):
/// the engine's sim::Random (libsim/core/random.hpp), the one implementation,
/// so a seed gives the same sequence here as there. uniform() is
/// (next() >> 11) * 2^-53, in [0, 1).
/// gsl() exposes the same generator as a gsl_rng so GSL's samplers
/// (gsl_ran_gaussian_ziggurat, gsl_ran_poisson, ...) draw from it; their
/// algorithms are fixed code, so the sequence stays fixed by the seed.
class Rng {
public:
  explicit Rng(std::uint64_t seed);
  /// The generator with this exact state (not all zero): for checking the
  /// algorithm against its published reference outputs.
  [[nodiscard]] static Rng from_state(const std::array<std::uint64_t, 4>& state);
  Rng(const Rng& other);
  Rng& operator=(const Rng& other);

  std::uint64_t next();
  double uniform();
  /// Standard normal deviate (GSL's ziggurat on this generator).
  double normal();
  /// View for gsl_ran_*; valid while this object lives; draws advance it.
  [[nodiscard]] const gsl_rng* gsl() const { return &view_; }

private:
  sim::Random gen_;
  gsl_rng view_{};
};

}  // namespace granflow::analysis
