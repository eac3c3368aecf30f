#pragma once
// A task's result as ordered "key = value" text: what one task file holds and
// what an MPI rank sends back. Numbers are written as the shortest text that
// reads back to the same double, so a result read from a file, received from
// another rank or computed here is the same to the last bit.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace granflow::studies {

class Record {
 public:
  void set(std::string key, std::string value);
  void set(std::string key, const char* value) { set(std::move(key), std::string(value)); }
  void set(std::string key, double value);
  void set(std::string key, std::int64_t value);
  void set(std::string key, int value) { set(std::move(key), static_cast<std::int64_t>(value)); }
  void set(std::string key, std::size_t value) { set(std::move(key), static_cast<std::int64_t>(value)); }
  void set(std::string key, bool value) { set(std::move(key), std::string(value ? "yes" : "no")); }
  void set_list(std::string key, const std::vector<double>& values);

  bool has(std::string_view key) const;
  // Throw std::runtime_error naming the key when it is missing or malformed.
  const std::string& text(std::string_view key) const;
  double real(std::string_view key) const;  // "nan", "inf", "-inf" read back as such
  std::int64_t integer(std::string_view key) const;
  bool flag(std::string_view key) const;
  std::vector<double> list(std::string_view key) const;

  const std::vector<std::pair<std::string, std::string>>& entries() const { return entries_; }

  // "key = value" lines; newlines and backslashes in values are escaped.
  std::string to_text() const;
  // nullopt when the text is not a record (a torn or foreign file).
  static std::optional<Record> from_text(std::string_view text);

 private:
  std::vector<std::pair<std::string, std::string>> entries_;
};

// Shortest round-trip text of a double; nan / inf / -inf for the others.
std::string number_text(double x);
double parse_number(std::string_view text);  // throws std::invalid_argument

// FNV-1a, 64 bits: the identity of a task's input and the seed key of its id.
std::uint64_t fnv1a(std::string_view text);
std::string hex64(std::uint64_t x);

}  // namespace granflow::studies
