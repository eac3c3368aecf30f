#include "libsim/io/lammps_dump.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "libsim/core/errors.hpp"
#include "libsim/io/regular_file.hpp"

namespace granflow::sim {

namespace {

constexpr std::size_t kMaxColumns = 1024;
constexpr std::size_t kMaxLine = 1 << 20;

class Lines {
 public:
  Lines(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}
  bool done() const { return pos_ >= bytes_.size(); }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::size_t number() const { return line_; }
  // The next line, without its newline (and a '\r' before it).
  std::string_view next(const char* expected) {
    if (done()) fail("the file ends where " + std::string(expected) + " was expected", line_ + 1);
    std::size_t end = bytes_.find('\n', pos_);
    if (end == std::string_view::npos) end = bytes_.size();
    std::string_view line = bytes_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++line_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.size() > kMaxLine) fail("a line longer than 1 MiB", line_);
    if (line.find('\0') != std::string_view::npos) fail("a NUL byte (not a text dump)", line_);
    return line;
  }
  [[noreturn]] void fail(const std::string& what, std::size_t line) const {
    throw InputError("'" + name_ + "' line " + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what) const { fail(what, line_); }

 private:
  std::string_view bytes_;
  const std::string& name_;
  std::size_t pos_ = 0, line_ = 0;
};

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string shown(std::string_view s) {
  std::string out(s.substr(0, 60));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return s.size() > 60 ? out + "..." : out;
}

bool parse_double(std::string_view t, double& v) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);  // from_chars takes no '+'
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(v);
}

std::int64_t parse_count(Lines& in, std::string_view line, const char* what, std::int64_t max) {
  const auto tok = split(line);
  std::int64_t v = -1;
  if (tok.size() == 1) {
    const auto r = std::from_chars(tok[0].data(), tok[0].data() + tok[0].size(), v);
    if (r.ec != std::errc() || r.ptr != tok[0].data() + tok[0].size()) v = -1;
  }
  if (v < 0 || v > max) in.fail(std::string(what) + " '" + shown(line) + "' is not a whole number in [0, " + std::to_string(max) + "]");
  return v;
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

}  // namespace

int DumpFrame::column(std::string_view name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return static_cast<int>(c);
  return -1;
}

bool looks_like_lammps_dump(std::string_view head) { return starts_with(head, "ITEM: "); }

std::vector<DumpFrame> parse_lammps_dump(std::string_view bytes, const std::string& name) {
  Lines in(bytes, name);
  std::vector<DumpFrame> frames;
  if (bytes.empty()) in.fail("empty file (not a LAMMPS dump)", 1);
  while (!in.done()) {
    DumpFrame f;
    std::string_view line = in.next("ITEM: TIMESTEP");
    if (line.empty() && in.done()) break;  // a final newline
    // Optional items some LAMMPS versions write first.
    while (line == "ITEM: UNITS" || line == "ITEM: TIME") {
      const bool time = line == "ITEM: TIME";
      const std::string_view value = in.next(time ? "the time" : "the units");
      if (time) {
        const auto tok = split(value);
        double t = 0.0;
        if (tok.size() != 1 || !parse_double(tok[0], t)) in.fail("the time '" + shown(value) + "' is not a finite number");
        f.time = t;
      }
      line = in.next("ITEM: TIMESTEP");
    }
    if (line != "ITEM: TIMESTEP")
      in.fail("expected 'ITEM: TIMESTEP', found '" + shown(line) + "'" + (frames.empty() ? " (not a LAMMPS text dump?)" : ""));
    f.timestep = parse_count(in, in.next("the timestep"), "the timestep", INT64_MAX);
    if (!frames.empty() && f.timestep <= frames.back().timestep)
      in.fail("timestep " + std::to_string(f.timestep) + " does not follow " + std::to_string(frames.back().timestep));

    line = in.next("ITEM: NUMBER OF ATOMS");
    if (line != "ITEM: NUMBER OF ATOMS") in.fail("expected 'ITEM: NUMBER OF ATOMS', found '" + shown(line) + "'");
    // Each atom takes at least two bytes per line ("1\n"): a count beyond
    // that is a lie, caught before anything is allocated for it.
    const std::int64_t declared = parse_count(in, in.next("the number of atoms"), "the number of atoms", INT64_MAX);
    const std::size_t count_line = in.number();
    if (static_cast<std::uint64_t>(declared) > in.remaining() / 2)
      in.fail("declares " + std::to_string(declared) + " atoms, but only " + std::to_string(in.remaining()) +
                  " bytes follow",
              count_line);
    f.atoms = static_cast<std::size_t>(declared);

    line = in.next("ITEM: BOX BOUNDS");
    if (!starts_with(line, "ITEM: BOX BOUNDS")) in.fail("expected 'ITEM: BOX BOUNDS', found '" + shown(line) + "'");
    const auto flags = split(line.substr(16));
    if (flags.size() == 6 && flags[0] == "xy") in.fail("a triclinic box (xy xz yz): only orthogonal boxes are read");
    if (flags.size() != 0 && flags.size() != 3) in.fail("BOX BOUNDS takes three boundary flags (as 'pp ff pp')");
    for (int a = 0; a < 3; ++a) {
      f.boundary[a] = flags.empty() ? "pp" : std::string(flags[static_cast<std::size_t>(a)]);
      const std::string_view b = in.next("a box bound line");
      const auto tok = split(b);
      if (tok.size() != 2 || !parse_double(tok[0], f.lo[a]) || !parse_double(tok[1], f.hi[a]))
        in.fail("box bounds '" + shown(b) + "' are not two finite numbers");
      if (!(f.lo[a] <= f.hi[a])) in.fail("box bounds '" + shown(b) + "': lo above hi");
    }

    line = in.next("ITEM: ATOMS");
    if (!starts_with(line, "ITEM: ATOMS")) in.fail("expected 'ITEM: ATOMS', found '" + shown(line) + "'");
    const auto names = split(line.substr(11));
    if (names.empty()) in.fail("ITEM: ATOMS names no columns");
    if (names.size() > kMaxColumns) in.fail("more than " + std::to_string(kMaxColumns) + " columns");
    std::set<std::string_view> seen;
    for (auto n : names) {
      if (!seen.insert(n).second) in.fail("column '" + shown(n) + "' appears twice");
      f.columns.emplace_back(n);
    }
    const std::size_t cols = f.columns.size();
    // Each value takes at least two bytes: checked before allocating.
    if (f.atoms > 0 && f.atoms > in.remaining() / (2 * cols))
      in.fail("declares " + std::to_string(f.atoms) + " atoms of " + std::to_string(cols) + " columns, but only " +
                  std::to_string(in.remaining()) + " bytes follow",
              count_line);
    f.values.resize(f.atoms * cols);
    for (std::size_t i = 0; i < f.atoms; ++i) {
      const std::string_view row = in.next("an atom line");
      const auto tok = split(row);
      if (tok.size() != cols)
        in.fail("atom line with " + std::to_string(tok.size()) + " values, but ITEM: ATOMS names " + std::to_string(cols) +
                " columns");
      for (std::size_t c = 0; c < cols; ++c)
        if (!parse_double(tok[c], f.values[i * cols + c]))
          in.fail("column '" + f.columns[c] + "': '" + shown(tok[c]) + "' is not a finite number");
    }
    frames.push_back(std::move(f));
  }
  if (frames.empty()) in.fail("no frame (not a LAMMPS dump)", 1);
  return frames;
}

std::vector<DumpFrame> read_lammps_dump(const std::string& path) {
  // What is read is then bounded by the file: the parse holds at most 4 bytes of values per byte.
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "'");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError("cannot read '" + path + "'");
  return parse_lammps_dump(bytes, path);
}

}  // namespace granflow::sim
