#pragma once
// Periodic image counts of the disks, derived from the crossing log instead of
// being counted in the stepper: the engine, its hot loop and its checkpoints
// stay as they are, and a resumed run gets the same counts because its
// crossings are restored whole.
//
// Why the log is enough: it records every passage of the plane x_f (in
// [0, L)) with its direction, for every step. For the unwrapped position
// X = x + m L (x in [0, L)), the net number of planes x_f + k L passed since
// t = 0 is N = m - m0 + s(x) - s(x0), with s(x) = 1 if x >= x_f (the plane is
// half-open: landing on it has crossed). With m0 = 0, m = N - s(x) + s(x0).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "libsim/observe/crossings.hpp"

namespace granflow::sim {

class ImageCounter {
 public:
  ImageCounter() = default;
  // x0: the disks' x at t = 0 (wrapped, as the run starts from them).
  ImageCounter(const std::vector<double>& x0, double x_f) : x_f_(x_f), net_(x0.size(), 0) {
    side0_.reserve(x0.size());
    for (double x : x0) side0_.push_back(x >= x_f ? 1 : 0);
  }
  // Reads the crossings added to `log` since the last call.
  void update(const CrossingLog& log) {
    for (; seen_ < log.size(); ++seen_) {
      const std::size_t i = static_cast<std::size_t>(log.particle[seen_] - 1);
      if (i < net_.size()) net_[i] += log.direction[seen_];
    }
  }
  // The image count of disk i now at (wrapped) x, after update() with the log up to now.
  std::int32_t image(std::size_t i, double x) const {
    return static_cast<std::int32_t>(net_[i] - (x >= x_f_ ? 1 : 0) + side0_[i]);
  }

 private:
  double x_f_ = 0.0;
  std::vector<std::int64_t> net_;
  std::vector<std::int32_t> side0_;
  std::size_t seen_ = 0;
};

}  // namespace granflow::sim
