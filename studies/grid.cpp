#include "studies/grid.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "libsim/core/errors.hpp"

namespace granflow::studies {

namespace {
double number(const std::string& item, const std::string& option, const std::string& whole) {
  double out = 0.0;
  const char* b = item.data();
  if (!item.empty() && item.front() == '+') ++b;
  const auto [end, ec] = std::from_chars(b, item.data() + item.size(), out);
  if (item.empty() || ec != std::errc() || end != item.data() + item.size() || !std::isfinite(out))
    throw sim::InputError(option + " " + whole + ": '" + item + "' is not a number");
  return out;
}
// 12 significant digits: 0.2 + 3 * 0.05 reads 0.35, not 0.35000000000000003.
double clean(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return std::strtod(buf, nullptr);
}
}  // namespace

std::string value_label(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return buf;
}

std::vector<double> parse_values(const std::string& text, const std::string& option, std::size_t max_values) {
  std::vector<double> out;
  if (text.find_first_not_of(" ") == std::string::npos) throw sim::InputError(option + ": empty list");
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string item = text.substr(start, comma - start);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    const std::size_t c1 = item.find(':');
    if (c1 == std::string::npos) {
      out.push_back(number(item, option, text));
    } else {
      const std::size_t c2 = item.find(':', c1 + 1);
      if (c2 == std::string::npos || item.find(':', c2 + 1) != std::string::npos)
        throw sim::InputError(option + " " + text + ": a range is start:end:step, got '" + item + "'");
      const double a = number(item.substr(0, c1), option, text), b = number(item.substr(c1 + 1, c2 - c1 - 1), option, text),
                   h = number(item.substr(c2 + 1), option, text);
      if (h <= 0.0) throw sim::InputError(option + " " + text + ": the step of '" + item + "' must be positive");
      if (b < a) throw sim::InputError(option + " " + text + ": the end of '" + item + "' is below its start");
      const double count = std::floor((b - a) / h + 1e-9);
      if (count + 1 > static_cast<double>(max_values))
        throw sim::InputError(option + " " + text + ": '" + item + "' gives too many values");
      for (long k = 0; k <= static_cast<long>(count); ++k) out.push_back(clean(a + static_cast<double>(k) * h));
    }
    if (out.size() > max_values) throw sim::InputError(option + " " + text + ": too many values");
    start = comma + 1;
  }
  return out;
}

}  // namespace granflow::studies
