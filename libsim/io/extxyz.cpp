#include "libsim/io/extxyz.hpp"

#include <algorithm>

#include "libsim/core/format.hpp"

namespace granflow::sim {

void write_extxyz(const FrameReader& run, std::ostream& out) {
  const BaseDisks& base = run.base();
  const std::size_t n = run.n(), n_s = base.x.size();
  const bool spin = run.has_spin(), angle = run.has_angle(), image = run.has_image();
  std::string properties = "species:S:1:pos:R:3:velo:R:3:radius:R:1";
  if (spin) properties += ":omega:R:1";
  if (angle) properties += ":angle:R:1";
  if (image) properties += ":image:I:3";
  properties += ":move_mask:L:1";
  for (std::size_t k = 0; k < run.frames(); ++k) {
    const Frame f = run.frame(k);
    // The cell starts at the origin (extended XYZ has no offset): its height
    // reaches the highest disk, the base's lower halves stick out below.
    const double height = std::max(y_extent(f, base, run.radius()).second, 1.0);
    out << n + n_s << "\n";
    out << "Lattice=\"" << format_number(run.L()) << " 0 0 0 " << format_number(height) << " 0 0 0 1\" Properties="
        << properties << " Time=" << format_number(f.time) << " step=" << f.step << " pbc=\"T F F\"\n";
    for (std::size_t i = 0; i < n; ++i) {
      out << "X " << format_number(f.x[i]) << " " << format_number(f.y[i]) << " 0 " << format_number(f.vx[i]) << " "
          << format_number(f.vy[i]) << " 0 " << format_number(run.radius());
      if (spin) out << " " << format_number(f.omega[i]);
      if (angle) out << " " << format_number(f.phi[i]);
      if (image) out << " " << f.image[i] << " 0 0";
      out << " T\n";
    }
    for (std::size_t j = 0; j < n_s; ++j) {
      out << "X " << format_number(base.x[j]) << " " << format_number(base.y[j]) << " 0 0 0 0 "
          << format_number(base.radius);
      if (spin) out << " 0";
      if (angle) out << " 0";
      if (image) out << " 0 0 0";
      out << " F\n";
    }
  }
}

}  // namespace granflow::sim
