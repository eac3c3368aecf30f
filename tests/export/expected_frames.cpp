// What granflow itself reads from a run file, as JSON, for the tests that read
// the exports with other programs (ParaView, ASE, LAMMPS) and compare.
// Doubles with 17 significant digits: they read back to the same bits.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "libsim/io/frames.hpp"

namespace {

template <class T>
void list(const char* name, const std::vector<T>& v, bool comma = true) {
  std::printf("\"%s\": [", name);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if constexpr (std::is_floating_point_v<T>) std::printf("%s%.17g", i ? ", " : "", v[i]);
    else std::printf("%s%lld", i ? ", " : "", static_cast<long long>(v[i]));
  }
  std::printf("]%s\n", comma ? "," : "");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s RUN.h5\n", argv[0]);
    return 2;
  }
  try {
    const granflow::sim::FrameReader r(argv[1]);
    std::printf("{\"frames\": %zu, \"n\": %zu, \"L\": %.17g, \"radius\": %.17g,\n", r.frames(), r.n(), r.L(), r.radius());
    list("times", r.times());
    list("steps", r.steps());
    list("base_x", r.base().x);
    list("base_y", r.base().y);
    std::printf("\"frame\": [\n");
    for (std::size_t k = 0; k < r.frames(); ++k) {
      const auto f = r.frame(k);
      std::printf("{");
      list("x", f.x);
      list("y", f.y);
      list("vx", f.vx);
      list("vy", f.vy);
      list("omega", f.omega);
      list("phi", f.phi);
      list("image", f.image, false);
      std::printf("}%s\n", k + 1 < r.frames() ? "," : "");
    }
    std::printf("]}\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "expected_frames: %s\n", e.what());
    return 2;
  }
  return 0;
}
