#pragma once
// The one text-table writer of granflow, and the number formatting its cells
// use: every study's table and `granflow accuracy`'s.
#include <cstddef>
#include <string>
#include <vector>

namespace granflow::present {

// Columns as wide as their widest cell, right-aligned, two spaces apart,
// a rule of dashes under the header.
// Table::fixed: printf's %-Ns columns instead: each cell left-aligned and
// padded to its column's width (a longer cell overflows it), one space
// apart, no rule; a row with fewer cells ends after its last one (a note
// across the remaining columns).
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  static Table fixed(std::vector<std::string> header, std::vector<std::size_t> widths);
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string text() const;

 private:
  std::string fixed_text() const;
  std::vector<std::string> header_;
  std::vector<std::size_t> widths_;  // empty: fitted to the cells
  std::vector<std::vector<std::string>> rows_;
};

// printf-style formatting into a std::string.
std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
// %.<digits>g for finite numbers; "-" for NaN (not measured), "inf" / "-inf".
std::string num(double x, int digits = 4);

}  // namespace granflow::present
