#pragma once
// A reader of LAMMPS text dumps (`dump atom` / `dump custom` layout): the
// way runs of other codes come into granflow's analysis. It trusts nothing in
// the file: every count it declares (atoms, columns) is checked against the
// bytes that follow before anything is allocated for it, and a malformed dump
// is refused with an InputError naming the file and the line. It is a fuzz
// target (tests/fuzz/fuzz_lammps_dump.cpp).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace granflow::sim {

struct DumpFrame {
  std::int64_t timestep = 0;
  std::optional<double> time;  // ITEM: TIME (dump_modify time yes), when present
  std::string boundary[3];     // "pp", "ff", ... per axis, as the BOX BOUNDS line gives them
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  std::vector<std::string> columns;  // of ITEM: ATOMS, in file order
  std::size_t atoms = 0;
  std::vector<double> values;  // [atoms][columns], row-major, file order

  // The column's index, or -1.
  int column(std::string_view name) const;
  double at(std::size_t atom, int column) const { return values[atom * columns.size() + static_cast<std::size_t>(column)]; }
};

// `name` is what messages call the input (a path, or "'<bytes>'").
std::vector<DumpFrame> parse_lammps_dump(std::string_view bytes, const std::string& name);
std::vector<DumpFrame> read_lammps_dump(const std::string& path);

// Whether the bytes start like a LAMMPS text dump (first line an ITEM: line):
// how `granflow analyze` tells a dump from a run file.
bool looks_like_lammps_dump(std::string_view head);

}  // namespace granflow::sim
