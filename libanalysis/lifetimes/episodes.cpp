#include "libanalysis/lifetimes/episodes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace granflow::analysis {

std::vector<Episode> presence_episodes(std::span<const double> t, std::span<const std::uint8_t> present,
                                       const EpisodeOptions& o) {
  if (t.size() != present.size()) throw std::invalid_argument("presence_episodes: t and present differ in length");
  if (!std::is_sorted(t.begin(), t.end())) throw std::invalid_argument("presence_episodes: t must be increasing");
  std::vector<Episode> out;
  const std::size_t n = t.size();
  std::size_t k = 0;
  while (k < n) {
    if (!present[k]) {
      ++k;
      continue;
    }
    Episode e;
    e.birth = t[k];
    e.from_start = k == 0;
    std::size_t last = k;  // last frame present
    std::size_t j = k;
    while (j < n) {
      if (present[j]) {
        ++e.frames;
        last = j;
        ++j;
        continue;
      }
      std::size_t gap = 0;
      while (j + gap < n && !present[j + gap]) ++gap;
      if (j + gap < n && gap <= o.bridge) {
        j += gap;  // a short miss inside the episode
        continue;
      }
      break;
    }
    if (last + 1 < n) {
      e.dissolved = true;
      e.end = t[last + 1];
    } else {
      e.end = t[last];
    }
    if (e.frames >= o.min_frames) out.push_back(e);
    k = last + 1;
  }
  return out;
}

Durations episode_durations(std::span<const Episode> episodes) {
  Durations d;
  for (const Episode& e : episodes) {
    d.time.push_back(e.duration());
    d.observed.push_back(e.dissolved ? 1 : 0);
  }
  return d;
}

Durations censored_durations(std::span<const double> birth, std::span<const double> death, double t_end) {
  if (birth.size() != death.size()) throw std::invalid_argument("censored_durations: birth and death differ in length");
  Durations d;
  for (std::size_t i = 0; i < birth.size(); ++i) {
    if (!std::isfinite(birth[i]) || birth[i] > t_end)
      throw std::invalid_argument("censored_durations: birth " + std::to_string(i) + " is not a time inside the record");
    if (std::isfinite(death[i]) && death[i] < birth[i])
      throw std::invalid_argument("censored_durations: death " + std::to_string(i) + " before its birth");
    const bool seen = std::isfinite(death[i]) && death[i] <= t_end;
    d.time.push_back((seen ? death[i] : t_end) - birth[i]);
    d.observed.push_back(seen ? 1 : 0);
  }
  return d;
}

}  // namespace granflow::analysis
