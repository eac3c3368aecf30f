#include "libanalysis/common/rng.hpp"

#include <bit>

#include <gsl/gsl_randist.h>

namespace granflow::analysis {

namespace {

constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

std::uint64_t xoshiro_next(std::array<std::uint64_t, 4>& s) {
  const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double to_unit(std::uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

void seed_state(std::array<std::uint64_t, 4>& s, std::uint64_t seed) {
  std::uint64_t sm = seed;
  for (auto& w : s) w = splitmix64(sm);
}

// The gsl_rng_type callbacks: the state is the Rng's own array.
void gsl_set(void* state, unsigned long seed) {
  seed_state(*static_cast<std::array<std::uint64_t, 4>*>(state), seed);
}
// GSL's samplers assume a 32-bit range at most is safe for every routine
// (gsl_rng_uniform_int, the ziggurat's bit slicing): give the top 32 bits.
unsigned long gsl_get(void* state) {
  return static_cast<unsigned long>(xoshiro_next(*static_cast<std::array<std::uint64_t, 4>*>(state)) >> 32);
}
double gsl_get_double(void* state) {
  return to_unit(xoshiro_next(*static_cast<std::array<std::uint64_t, 4>*>(state)));
}

const gsl_rng_type kXoshiroType{"granflow-xoshiro256**", 0xffffffffUL, 0UL,
                                sizeof(std::array<std::uint64_t, 4>), &gsl_set, &gsl_get,
                                &gsl_get_double};

}  // namespace

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t a = seed;
  const std::uint64_t h = splitmix64(a);
  std::uint64_t b = h ^ (stream * 0xd1b54a32d192ed03ULL);
  return splitmix64(b);
}

Rng::Rng(std::uint64_t seed) : view_{&kXoshiroType, s_.data()} { seed_state(s_, seed); }

Rng Rng::from_state(const std::array<std::uint64_t, 4>& state) {
  Rng r(0);
  r.s_ = state;
  return r;
}

Rng::Rng(const Rng& other) : s_(other.s_), view_{&kXoshiroType, s_.data()} {}

Rng& Rng::operator=(const Rng& other) {
  s_ = other.s_;  // view_ keeps pointing at this object's own state
  return *this;
}

std::uint64_t Rng::next() { return xoshiro_next(s_); }

double Rng::uniform() { return to_unit(next()); }

double Rng::normal() { return gsl_ran_gaussian_ziggurat(&view_, 1.0); }

std::uint64_t data_seed(std::uint64_t seed, std::span<const double> x) {
  std::uint64_t h = seed;
  for (double v : x) {
    std::uint64_t z = h ^ std::bit_cast<std::uint64_t>(v);
    h = splitmix64(z);
  }
  return h;
}

}  // namespace granflow::analysis
