#pragma once
#include <charconv>
#include <cstdio>
#include <string>

namespace granflow::sim {

// The shortest text that reads back to the same double: what messages and
// scene files show of a number.
inline std::string format_number(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// Four significant digits (printf's %.4g): what verdicts and their evidence
// show of a measured number.
inline std::string format_4g(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace granflow::sim
