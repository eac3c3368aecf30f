#pragma once
// Lists of values on the command line: "0.3,0.45", ranges "0.2:0.5:0.05"
// (start:end:step, end included), or both mixed: "0.1,0.2:0.3:0.05".
#include <string>
#include <vector>

namespace granflow::studies {

// Throws InputError naming `option` for a malformed list, a step <= 0, an
// end below the start, or more than `max_values` values.
std::vector<double> parse_values(const std::string& text, const std::string& option, std::size_t max_values = 100000);

// A value as it appears in task ids and tables: at most 12 significant digits.
std::string value_label(double x);

}  // namespace granflow::studies
