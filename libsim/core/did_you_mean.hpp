#pragma once
// "did you mean ...?" for a mistyped name: the nearest candidate by edit
// distance, offered only when it is close enough to be the likely intent.
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace granflow {

// Edits (insert, delete, replace, swap two neighbours) from a to b: a swap
// counts once, as the commonest typo ("xdfm").
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t w = b.size() + 1;
  std::vector<std::size_t> d((a.size() + 1) * w);
  for (std::size_t i = 0; i <= a.size(); ++i) d[i * w] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t v = std::min({d[(i - 1) * w + j] + 1, d[i * w + j - 1] + 1,
                                d[(i - 1) * w + j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) v = std::min(v, d[(i - 2) * w + j - 2] + 1);
      d[i * w + j] = v;
    }
  return d[a.size() * w + b.size()];
}

// "; did you mean 'x'?" or "" when no candidate is within `limit` edits
// (default: a third of the word's length, at least 1; "foo" is then nobody's
// typo, "exprot" is export's).
inline std::string suggestion(std::string_view word, const std::vector<std::string>& candidates, std::size_t limit = 0) {
  if (limit == 0) limit = std::max<std::size_t>(1, word.size() / 3);
  const std::string* best = nullptr;
  std::size_t best_d = limit + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = &c;
  }
  return best ? "; did you mean '" + *best + "'?" : "";
}

}  // namespace granflow
