#include "studies/record.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "libsim/core/format.hpp"

namespace granflow::studies {

std::string number_text(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return sim::format_number(x);
}

double parse_number(std::string_view t) {
  if (t == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (t == "inf") return std::numeric_limits<double>::infinity();
  if (t == "-inf") return -std::numeric_limits<double>::infinity();
  double out = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size())
    throw std::invalid_argument("'" + std::string(t) + "' is not a number");
  return out;
}

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string hex64(std::uint64_t x) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(x));
  return buf;
}

void Record::set(std::string key, std::string value) {
  for (auto& [k, v] : entries_)
    if (k == key) {
      v = std::move(value);
      return;
    }
  entries_.emplace_back(std::move(key), std::move(value));
}
void Record::set(std::string key, double value) { set(std::move(key), number_text(value)); }
void Record::set(std::string key, std::int64_t value) { set(std::move(key), std::to_string(value)); }
void Record::set_list(std::string key, const std::vector<double>& values) {
  std::string s;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k) s += ',';
    s += number_text(values[k]);
  }
  set(std::move(key), std::move(s));
}

bool Record::has(std::string_view key) const {
  for (const auto& e : entries_)
    if (e.first == key) return true;
  return false;
}

const std::string& Record::text(std::string_view key) const {
  for (const auto& e : entries_)
    if (e.first == key) return e.second;
  throw std::runtime_error("task result lacks '" + std::string(key) + "'");
}

double Record::real(std::string_view key) const {
  try {
    return parse_number(text(key));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("task result '" + std::string(key) + "': " + e.what());
  }
}

std::int64_t Record::integer(std::string_view key) const {
  const std::string& t = text(key);
  std::int64_t out = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size())
    throw std::runtime_error("task result '" + std::string(key) + "' = '" + t + "' is not a whole number");
  return out;
}

bool Record::flag(std::string_view key) const {
  const std::string& t = text(key);
  if (t == "yes") return true;
  if (t == "no") return false;
  throw std::runtime_error("task result '" + std::string(key) + "' = '" + t + "' is not yes or no");
}

std::vector<double> Record::list(std::string_view key) const {
  const std::string& t = text(key);
  std::vector<double> out;
  std::size_t start = 0;
  while (start < t.size()) {
    const std::size_t comma = std::min(t.find(',', start), t.size());
    out.push_back(parse_number(std::string_view(t).substr(start, comma - start)));
    start = comma + 1;
  }
  return out;
}

std::string Record::to_text() const {
  std::string out;
  for (const auto& [k, v] : entries_) {
    out += k;
    out += " = ";
    for (char c : v) {
      if (c == '\\') out += "\\\\";
      else if (c == '\n') out += "\\n";
      else out += c;
    }
    out += '\n';
  }
  return out;
}

std::optional<Record> Record::from_text(std::string_view text) {
  Record r;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) return std::nullopt;  // every line ends with a newline: torn otherwise
    const std::string_view line = text.substr(start, nl - start);
    start = nl + 1;
    const std::size_t eq = line.find(" = ");
    if (eq == std::string_view::npos || eq == 0) return std::nullopt;
    std::string value;
    const std::string_view raw = line.substr(eq + 3);
    for (std::size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] == '\\' && k + 1 < raw.size()) {
        value += raw[k + 1] == 'n' ? '\n' : raw[k + 1];
        ++k;
      } else {
        value += raw[k];
      }
    }
    r.entries_.emplace_back(std::string(line.substr(0, eq)), std::move(value));
  }
  return r;
}

}  // namespace granflow::studies
