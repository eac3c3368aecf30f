#include "libanalysis/common/rng.hpp"

#include <bit>

#include <gsl/gsl_randist.h>

namespace granflow::analysis {

namespace {

// The gsl_rng_type callbacks: the state is the Rng's own sim::Random, the one
// xoshiro256** of the project (libsim/core/random.hpp).
sim::Random& generator(void* state) { return *static_cast<sim::Random*>(state); }
void gsl_set(void* state, unsigned long seed) { generator(state) = sim::Random(seed); }
// GSL's samplers assume a 32-bit range at most is safe for every routine
// (gsl_rng_uniform_int, the ziggurat's bit slicing): give the top 32 bits.
unsigned long gsl_get(void* state) { return static_cast<unsigned long>(generator(state).next() >> 32); }
double gsl_get_double(void* state) { return generator(state).uniform(); }

const gsl_rng_type kXoshiroType{"granflow-xoshiro256**", 0xffffffffUL, 0UL, sizeof(sim::Random), &gsl_set, &gsl_get,
                                &gsl_get_double};

}  // namespace

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t a = seed;
  const std::uint64_t h = splitmix64(a);
  std::uint64_t b = h ^ (stream * 0xd1b54a32d192ed03ULL);
  return splitmix64(b);
}

Rng::Rng(std::uint64_t seed) : gen_(seed), view_{&kXoshiroType, &gen_} {}

Rng Rng::from_state(const std::array<std::uint64_t, 4>& state) {
  Rng r(0);
  r.gen_.set_words(state.data());
  return r;
}

Rng::Rng(const Rng& other) : gen_(other.gen_), view_{&kXoshiroType, &gen_} {}

Rng& Rng::operator=(const Rng& other) {
  gen_ = other.gen_;  // view_ keeps pointing at this object's own generator
  return *this;
}

std::uint64_t Rng::next() { return gen_.next(); }

double Rng::uniform() { return gen_.uniform(); }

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
