#pragma once
// Lifetimes of a state seen in snapshots (a cluster is there or not): the
// episodes of presence, each one's birth and its end (dissolution) or its
// censoring at the end of the record, ready for Kaplan-Meier.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace granflow::analysis {

struct EpisodeOptions {
  /// Absences of at most this many consecutive snapshots do not end an
  /// episode: a detector near its threshold misses a frame now and then.
  std::size_t bridge = 1;
  std::size_t min_frames = 3;  ///< shorter presences are not episodes (one-frame flukes)
};

struct Episode {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double birth = nan;  ///< first snapshot present
  double end = nan;    ///< first snapshot of the absence that ended it; the last snapshot when censored
  bool dissolved = false;     ///< ended inside the record
  bool from_start = false;    ///< present in the first snapshot: it was born earlier (the duration is a lower bound)
  std::size_t frames = 0;     ///< snapshots present in it
  [[nodiscard]] double duration() const { return end - birth; }
};

/// t increasing; present[k] != 0 when the state is seen in snapshot k.
/// The end of an episode is known to the snapshot spacing: it lies between
/// the last snapshot present and `end`.
[[nodiscard]] std::vector<Episode> presence_episodes(std::span<const double> t, std::span<const std::uint8_t> present,
                                                     const EpisodeOptions& options = {});

/// (time, observed) for kaplan_meier: durations from birth, observed = dissolved.
struct Durations {
  std::vector<double> time;
  std::vector<int> observed;
};
[[nodiscard]] Durations episode_durations(std::span<const Episode> episodes);

/// Durations from birth and death times as a tracker gives them: a death
/// that is NaN (still alive) or after t_end is censored at t_end.
[[nodiscard]] Durations censored_durations(std::span<const double> birth, std::span<const double> death, double t_end);

}  // namespace granflow::analysis
