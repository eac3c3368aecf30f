#pragma once
// The snapshot frames of a run file, one at a time, with what a viewer needs
// beside them (box, radii, the base disks). The exporters (XDMF, LAMMPS dump,
// extended XYZ) and the pictures read runs through this, not through
// read_run_file, so that a long run is never held in memory whole.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "libsim/io/h5.hpp"

namespace granflow::sim {

struct Frame {
  std::int64_t step = 0;
  double time = 0.0;
  std::vector<double> x, y, vx, vy;  // x wrapped into [0, L)
  std::vector<double> phi, omega;    // empty when the run has no spin
  std::vector<std::int32_t> image;   // periodic image in x per disk; empty when the file has none (format 1.0)
};

struct BaseDisks {
  std::vector<double> x, y;  // centres
  double radius = 0.5;
};

class FrameReader {
 public:
  // Opens the run file (or .partial) and checks that its frames are consistent
  // (every per-frame dataset [F, n(, 2)], n = scene.n). Throws InputError
  // naming the file.
  explicit FrameReader(const std::string& path);

  const std::string& path() const { return path_; }
  std::size_t frames() const { return step_.size(); }
  std::size_t n() const { return n_; }
  double L() const { return L_; }
  double sin_theta() const { return sin_theta_; }
  double dt() const { return dt_; }
  double radius() const { return radius_; }
  bool has_spin() const { return has_omega_; }
  bool has_angle() const { return has_angle_; }
  bool has_image() const { return has_image_; }
  std::int64_t format_minor() const { return format_minor_; }
  const std::string& end() const { return end_; }  // running | completed | stopped: ... | failed
  const std::vector<std::int64_t>& steps() const { return step_; }
  const std::vector<double>& times() const { return time_; }
  const BaseDisks& base() const { return base_; }
  // The frame whose time is nearest t (the earlier one on a tie).
  std::size_t frame_at(double t) const;
  Frame frame(std::size_t k) const;

 private:
  std::string path_;
  h5::Handle file_;
  // The per-frame datasets, open for the reader's life: their shapes were
  // checked once, so a frame costs one hyperslab read per dataset.
  h5::Handle position_, velocity_, image_, omega_, angle_;
  std::size_t n_ = 0;
  double L_ = 0.0, sin_theta_ = 0.0, dt_ = 0.0, radius_ = 0.5;
  bool has_omega_ = false, has_angle_ = false, has_image_ = false;
  std::int64_t format_minor_ = 0;
  std::string end_;
  std::vector<std::int64_t> step_;
  std::vector<double> time_;
  BaseDisks base_;
};

// The vertical extent [lo, hi] of the disks (moving and base, with their
// radius) in a frame: y is open, so a box for other programs must be made up.
// [0, 1] for a frame without disks.
std::pair<double, double> y_extent(const Frame& f, const BaseDisks& base, double radius);

}  // namespace granflow::sim
