#include "libanalysis/clusters/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_statistics_double.h>

namespace granflow::analysis {

namespace {

struct Open {
  TrackedCluster c;
  std::vector<double> lengths, parts;
  std::size_t last_frame = 0;
};

double velocity(const Open& o, double u) {
  const std::size_t k = o.c.time.size();
  if (k < 2) return u;
  // The last few frames: a wandering speed is followed, single-frame jitter of
  // the centre averaged out.
  const std::size_t a = k > 8 ? k - 8 : 0;
  return (o.c.centre[k - 1] - o.c.centre[a]) / (o.c.time[k - 1] - o.c.time[a]);
}

void finish(Open& o, double L, const TrackingOptions& opt, std::size_t frames, std::vector<TrackedCluster>& out) {
  TrackedCluster& c = o.c;
  if (c.time.size() < opt.min_frames) return;
  c.birth = c.time.front();
  c.death = c.time.back();
  c.alive_at_end = o.last_frame + 1 == frames;
  c.mean_length = gsl_stats_mean(o.lengths.data(), 1, o.lengths.size());
  c.mean_particles = gsl_stats_mean(o.parts.data(), 1, o.parts.size());
  const double disp = c.centre.back() - c.centre.front();
  c.laps = disp / L;
  c.speed = disp / (c.death - c.birth);
  // Windows of one lap time, at least 5 frames each.
  const double lap = std::isfinite(c.speed) && c.speed != 0.0 ? L / std::fabs(c.speed) : c.death - c.birth;
  std::vector<double> v;
  std::size_t i0 = 0;
  for (std::size_t i = 1; i < c.time.size(); ++i) {
    if (i - i0 >= 4 && c.time[i] - c.time[i0] >= lap) {
      v.push_back((c.centre[i] - c.centre[i0]) / (c.time[i] - c.time[i0]));
      i0 = i;
    }
  }
  c.windows = v.size();
  if (v.size() >= 2) {
    c.speed_sd = gsl_stats_sd(v.data(), 1, v.size());
    const double q = gsl_cdf_tdist_Pinv(0.5 + 0.5 * opt.confidence, static_cast<double>(v.size() - 1));
    const double half = q * c.speed_sd / std::sqrt(static_cast<double>(v.size()));
    c.speed_low = c.speed - half;
    c.speed_high = c.speed + half;
  }
  out.push_back(std::move(c));
}

}  // namespace

double member_velocity(const Cluster& c, std::size_t bins, std::span<const double> x0, std::span<const double> x1,
                       double L, double dt) {
  if (x0.size() != x1.size()) throw std::invalid_argument("member_velocity: frames differ in particle number");
  double s = 0.0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const std::size_t b = density_bin(x0[i], L, bins);
    if ((b + bins - c.first_bin) % bins >= c.bins) continue;
    s += std::remainder(x1[i] - x0[i], L);
    ++k;
  }
  return k ? s / (static_cast<double>(k) * dt) : std::numeric_limits<double>::quiet_NaN();
}

ClusterTracks track_clusters(std::span<const double> t, std::span<const std::vector<Cluster>> frames, double L,
                             double u, const TrackingOptions& opt) {
  if (t.size() != frames.size()) throw std::invalid_argument("track_clusters: times and frames differ in number");
  if (!(L > 0.0)) throw std::invalid_argument("track_clusters: L must be positive");
  ClusterTracks out;
  out.count.assign(t.size(), 0);
  if (!std::isfinite(u)) u = 0.0;
  std::vector<Open> open;
  std::vector<TrackedCluster> done;
  for (std::size_t f = 0; f < t.size(); ++f) {
    const auto& det = frames[f];
    // Candidate pairs within their gate, matched closest first.
    std::vector<std::tuple<double, std::size_t, std::size_t, double>> pairs;  // distance, track, detection, unwrapped
    for (std::size_t a = 0; a < open.size(); ++a) {
      const Open& o = open[a];
      const double dt = t[f] - o.c.time.back();
      const double v = velocity(o, u);
      const double predicted = o.c.centre.back() + v * dt;
      for (std::size_t b = 0; b < det.size(); ++b) {
        const double miss = std::remainder(det[b].centre - predicted, L);
        const double gate = 0.5 * (o.lengths.back() + det[b].length) + opt.speed_tolerance * std::fabs(v) * dt;
        if (std::fabs(miss) <= gate) pairs.emplace_back(std::fabs(miss), a, b, predicted + miss);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<char> track_used(open.size(), 0), det_used(det.size(), 0);
    for (const auto& [d, a, b, x] : pairs) {
      if (track_used[a] || det_used[b]) continue;
      track_used[a] = det_used[b] = 1;
      Open& o = open[a];
      o.c.time.push_back(t[f]);
      o.c.centre.push_back(x);
      o.lengths.push_back(det[b].length);
      o.parts.push_back(static_cast<double>(det[b].particles));
      o.last_frame = f;
    }
    for (std::size_t b = 0; b < det.size(); ++b) {
      if (det_used[b]) continue;
      Open o;
      o.c.born_before = f == 0;
      o.c.time.push_back(t[f]);
      o.c.centre.push_back(det[b].centre);
      o.lengths.push_back(det[b].length);
      o.parts.push_back(static_cast<double>(det[b].particles));
      o.last_frame = f;
      open.push_back(std::move(o));
    }
    std::vector<Open> still;
    for (Open& o : open) {
      if (f - o.last_frame > opt.max_gap) finish(o, L, opt, t.size(), done);
      else still.push_back(std::move(o));
    }
    open = std::move(still);
  }
  for (Open& o : open) finish(o, L, opt, t.size(), done);
  std::sort(done.begin(), done.end(), [](const TrackedCluster& a, const TrackedCluster& b) { return a.birth < b.birth; });
  // Presence per frame: from birth to death, gaps included.
  for (const TrackedCluster& c : done)
    for (std::size_t f = 0; f < t.size(); ++f)
      if (t[f] >= c.birth && t[f] <= c.death) ++out.count[f];
  double s = 0.0;
  for (std::size_t k : out.count) {
    out.max_count = std::max(out.max_count, k);
    s += static_cast<double>(k);
    if (k > 0) ++out.frames_with_cluster;
  }
  out.mean_count = t.empty() ? 0.0 : s / static_cast<double>(t.size());
  out.clusters = std::move(done);
  return out;
}

}  // namespace granflow::analysis
