#include "libsim/io/lammps_dump_writer.hpp"

#include "libsim/core/format.hpp"

namespace granflow::sim {

void write_lammps_dump(const FrameReader& run, std::ostream& out) {
  const BaseDisks& base = run.base();
  const std::size_t n = run.n(), n_s = base.x.size();
  const bool spin = run.has_spin(), angle = run.has_angle(), image = run.has_image();
  for (std::size_t k = 0; k < run.frames(); ++k) {
    const Frame f = run.frame(k);
    const auto [ylo, yhi] = y_extent(f, base, run.radius());
    out << "ITEM: TIMESTEP\n" << f.step << "\nITEM: NUMBER OF ATOMS\n" << n + n_s << "\n";
    out << "ITEM: BOX BOUNDS pp ff pp\n0 " << format_number(run.L()) << "\n" << format_number(ylo) << " "
        << format_number(yhi) << "\n-0.5 0.5\n";
    out << "ITEM: ATOMS id type x y z vx vy vz radius" << (spin ? " omegaz" : "") << (angle ? " phi" : "") << (image ? " ix iy iz" : "")
        << "\n";
    for (std::size_t i = 0; i < n; ++i) {
      out << i + 1 << " 1 " << format_number(f.x[i]) << " " << format_number(f.y[i]) << " 0 " << format_number(f.vx[i])
          << " " << format_number(f.vy[i]) << " 0 " << format_number(run.radius());
      if (spin) out << " " << format_number(f.omega[i]);
      if (angle) out << " " << format_number(f.phi[i]);
      if (image) out << " " << f.image[i] << " 0 0";
      out << "\n";
    }
    for (std::size_t j = 0; j < n_s; ++j) {
      out << n + j + 1 << " 2 " << format_number(base.x[j]) << " " << format_number(base.y[j]) << " 0 0 0 0 "
          << format_number(base.radius);
      if (spin) out << " 0";
      if (angle) out << " 0";
      if (image) out << " 0 0 0";
      out << "\n";
    }
  }
}

}  // namespace granflow::sim
