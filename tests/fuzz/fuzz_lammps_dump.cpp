// Fuzz target: bytes -> parse_lammps_dump (what `granflow analyze DUMP` reads
// first). Every outcome but frames or an InputError is a finding: a crash, a
// hang, a sanitizer report, another exception; so is an InputError that does
// not name the input and a line, and frames that break what the parser
// promises (values = atoms x columns, increasing timesteps, finite numbers,
// no more values than the input could hold).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "libsim/core/errors.hpp"
#include "libsim/io/lammps_dump.hpp"

namespace sim = granflow::sim;

namespace {
[[noreturn]] void finding(const std::string& what) { throw std::logic_error("fuzz_lammps_dump: " + what); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::vector<sim::DumpFrame> frames;
  try {
    frames = sim::parse_lammps_dump(bytes, "fuzz.dump");
  } catch (const sim::InputError& e) {
    if (std::string_view(e.what()).substr(0, 17) != "'fuzz.dump' line ") finding(std::string("message without file and line: ") + e.what());
    return 0;
  }
  std::size_t values = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k];
    if (f.values.size() != f.atoms * f.columns.size()) finding("values are not atoms x columns");
    if (k > 0 && f.timestep <= frames[k - 1].timestep) finding("timesteps do not increase");
    for (double v : f.values)
      if (!std::isfinite(v)) finding("a non-finite value passed");
    for (int a = 0; a < 3; ++a)
      if (!(f.lo[a] <= f.hi[a])) finding("box bounds with lo above hi passed");
    values += f.values.size();
  }
  if (values > size / 2) finding("more values than the input could hold");  // each takes >= 2 bytes
  return 0;
}
