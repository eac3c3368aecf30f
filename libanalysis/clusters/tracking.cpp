#include "libanalysis/clusters/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>

namespace granflow::analysis {

namespace {

struct Open {
  TrackedCluster c;
  std::vector<double> lengths, parts;  ///< per frame seen: the outline's extent (all pieces), the disks inside
  std::size_t last_frame = 0;
};

struct Prediction {
  double x = 0.0;      ///< predicted centre (unwrapped, on the track's own branch)
  double reach = 0.0;  ///< half its outline plus the speed margin
};

// Where the track should be at time t: the least-squares line through its
// last `frames` centres (one frame whose centre jumps because a piece of the
// body dropped out moves the prediction by 1 / frames of the jump, not all of
// it), else the last centre moved at u. Its outline: the widest extent over
// the same frames (a piece missing in the last frame is still looked for).
Prediction predict(const Open& o, double t, double u, const TrackingOptions& opt) {
  const std::size_t k = o.c.time.size();
  const std::size_t a = k > opt.velocity_frames && opt.velocity_frames >= 2 ? k - opt.velocity_frames : 0;
  double v = u, x = o.c.centre.back() + u * (t - o.c.time.back());
  if (k - a >= 2) {
    double c0 = 0, c1 = 0, v00 = 0, v01 = 0, v11 = 0, ss = 0;
    gsl_fit_linear(o.c.time.data() + a, 1, o.c.centre.data() + a, 1, k - a, &c0, &c1, &v00, &v01, &v11, &ss);
    if (std::isfinite(c0) && std::isfinite(c1)) {
      v = c1;
      x = c0 + c1 * t;
    }
  }
  const double extent = *std::max_element(o.lengths.begin() + static_cast<std::ptrdiff_t>(a), o.lengths.end());
  return {x, 0.5 * extent + opt.speed_tolerance * std::fabs(v) * (t - o.c.time.back())};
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

struct Components {
  std::vector<std::size_t> parent;
  explicit Components(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t{0}); }
  std::size_t root(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(std::size_t a, std::size_t b) { parent[root(a)] = root(b); }
};

// One piece of a frame's outline, placed on the image nearest a prediction.
struct Piece {
  std::size_t body;
  double lo, hi, particles;
};

std::vector<Piece> place(const std::vector<Body>& det, const std::vector<std::size_t>& bodies, double near, double L) {
  std::vector<Piece> p;
  for (std::size_t b : bodies) {
    const Cluster& c = det[b].cluster;
    const double x = near + std::remainder(c.centre - near, L);
    p.push_back({b, x - 0.5 * c.length, x + 0.5 * c.length, static_cast<double>(c.particles)});
  }
  std::sort(p.begin(), p.end(), [](const Piece& u, const Piece& v) { return u.lo < v.lo; });
  return p;
}

// Pieces [first, last) are one body while its extent is at most twice the
// length they cover (the gaps inside no longer than the pieces); else it is
// cut at its widest gap, each side judged again. A body that breaks and
// re-forms stays one; one that splits into parts drifting apart becomes two
// once the gap outgrows them.
void group(const std::vector<Piece>& p, std::size_t first, std::size_t last, std::vector<std::vector<Piece>>& out) {
  double covered = 0.0, hi = p[first].hi, widest = -1.0;
  std::size_t cut = first;
  for (std::size_t i = first; i < last; ++i) {
    covered += p[i].hi - p[i].lo;
    if (i > first && p[i].lo - hi > widest) {
      widest = p[i].lo - hi;
      cut = i;
    }
    hi = std::max(hi, p[i].hi);
  }
  if (last - first == 1 || hi - p[first].lo <= 2.0 * covered) {
    out.emplace_back(p.begin() + static_cast<std::ptrdiff_t>(first), p.begin() + static_cast<std::ptrdiff_t>(last));
    return;
  }
  group(p, first, cut, out);
  group(p, cut, last, out);
}

double particles(const std::vector<Piece>& g) {
  double s = 0.0;
  for (const Piece& q : g) s += q.particles;
  return s;
}

// Does any piece of g overlap the predicted outline? (Periodic distance:
// the pieces sit on another track's branch of the unwrapped line.)
bool reaches(const std::vector<Piece>& g, const Prediction& p, double L) {
  for (const Piece& q : g)
    if (std::fabs(std::remainder(0.5 * (q.lo + q.hi) - p.x, L)) <= p.reach + 0.5 * (q.hi - q.lo)) return true;
  return false;
}

// The observation of one track in one frame: one group of pieces, its centre
// the particle-weighted centre of the pieces.
void observe(Open& o, const std::vector<Piece>& g, double t, std::size_t f, double L) {
  double sw = 0.0, sx = 0.0, lo = g.front().lo, hi = g.front().hi;
  for (const Piece& q : g) {
    sw += q.particles;
    sx += q.particles * 0.5 * (q.lo + q.hi);
    lo = std::min(lo, q.lo);
    hi = std::max(hi, q.hi);
  }
  o.c.time.push_back(t);
  o.c.centre.push_back(sw > 0.0 ? sx / sw : 0.5 * (lo + hi));
  o.lengths.push_back(std::min(hi - lo, L));
  o.parts.push_back(sw);
  o.last_frame = f;
  if (g.size() > 1) ++o.c.frames_in_pieces;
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

ClusterTracks track_clusters(std::span<const double> t, std::span<const std::vector<Body>> frames, double L, double u,
                             const TrackingOptions& opt) {
  if (t.size() != frames.size()) throw std::invalid_argument("track_clusters: times and frames differ in number");
  if (!(L > 0.0)) throw std::invalid_argument("track_clusters: L must be positive");
  ClusterTracks out;
  out.count.assign(t.size(), 0);
  if (!std::isfinite(u)) u = 0.0;
  std::vector<Open> open;
  std::vector<TrackedCluster> done;
  for (std::size_t f = 0; f < t.size(); ++f) {
    const std::vector<Body>& det = frames[f];
    const std::size_t nt = open.size(), nd = det.size();
    std::vector<Prediction> pred(nt);
    for (std::size_t a = 0; a < nt; ++a) pred[a] = predict(open[a], t[f], u, opt);
    // Tracks and bodies joined where outlines overlap; each component is one
    // body, or the parts of one that split.
    Components comp(nt + nd);
    for (std::size_t a = 0; a < nt; ++a)
      for (std::size_t b = 0; b < nd; ++b)
        if (std::fabs(std::remainder(det[b].cluster.centre - pred[a].x, L)) <= pred[a].reach + 0.5 * det[b].cluster.length)
          comp.join(a, nt + b);
    std::vector<std::vector<std::size_t>> tracks_of(nt + nd), bodies_of(nt + nd);
    for (std::size_t a = 0; a < nt; ++a) tracks_of[comp.root(a)].push_back(a);
    for (std::size_t b = 0; b < nd; ++b) bodies_of[comp.root(nt + b)].push_back(b);
    std::vector<char> ended(nt, 0);
    std::vector<Open> born;
    auto start = [&](const std::vector<Piece>& g) {
      bool strong = false;
      for (const Piece& q : g) strong = strong || det[q.body].strong;
      if (!strong) return;  // a faint outline only continues a track
      Open o;
      o.c.born_before = f == 0;
      observe(o, g, t[f], f, L);
      born.push_back(std::move(o));
    };
    for (std::size_t r = 0; r < nt + nd; ++r) {
      std::vector<std::size_t> ts = tracks_of[r];
      const auto& bs = bodies_of[r];
      if (bs.empty()) continue;  // nothing, or an unmatched track: a gap
      if (ts.empty()) {
        for (std::size_t b : bs) start(place(det, {b}, det[b].cluster.centre, L));
        continue;
      }
      // The track seen in most frames (ties: the older) takes the group with
      // most disks; another track of the component takes a group that reaches
      // its own outline, else it merged; groups left over start tracks.
      std::sort(ts.begin(), ts.end(), [&](std::size_t x, std::size_t y) {
        const auto nx = open[x].c.time.size(), ny = open[y].c.time.size();
        return nx != ny ? nx > ny : open[x].c.time.front() < open[y].c.time.front();
      });
      const std::vector<Piece> pieces = place(det, bs, pred[ts.front()].x, L);
      std::vector<std::vector<Piece>> groups;
      group(pieces, 0, pieces.size(), groups);
      std::vector<char> taken(groups.size(), 0);
      for (std::size_t i = 0; i < ts.size(); ++i) {
        const std::size_t a = ts[i];
        std::size_t best = groups.size();
        for (std::size_t g = 0; g < groups.size(); ++g) {
          if (taken[g] || (i > 0 && !reaches(groups[g], pred[a], L))) continue;
          if (best == groups.size() || particles(groups[g]) > particles(groups[best])) best = g;
        }
        if (best == groups.size()) {
          open[a].c.merged = true;
          ended[a] = 1;
          continue;
        }
        taken[best] = 1;
        // Put the group on this track's own branch of the unwrapped line.
        std::vector<Piece> g = groups[best];
        const double shift = std::remainder(0.5 * (g.front().lo + g.front().hi) - pred[a].x, L) -
                             (0.5 * (g.front().lo + g.front().hi) - pred[a].x);
        for (Piece& q : g) {
          q.lo += shift;
          q.hi += shift;
        }
        observe(open[a], g, t[f], f, L);
      }
      for (std::size_t g = 0; g < groups.size(); ++g)
        if (!taken[g]) start(groups[g]);
    }
    std::vector<Open> still;
    for (std::size_t a = 0; a < nt; ++a) {
      Open& o = open[a];
      if (ended[a] || f - o.last_frame > opt.max_gap) finish(o, L, opt, t.size(), done);
      else still.push_back(std::move(o));
    }
    for (Open& o : born) still.push_back(std::move(o));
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

ClusterTracks track_clusters(std::span<const double> t, std::span<const std::vector<Cluster>> frames, double L,
                             double u, const TrackingOptions& opt) {
  std::vector<std::vector<Body>> bodies;
  bodies.reserve(frames.size());
  for (const auto& f : frames) bodies.push_back(strong_bodies(f));
  return track_clusters(t, bodies, L, u, opt);
}

Durations track_lifetimes(std::span<const TrackedCluster> tracks) {
  Durations d;
  for (const TrackedCluster& c : tracks) {
    d.time.push_back(c.lifetime());
    d.observed.push_back(c.dissolved() ? 1 : 0);
  }
  return d;
}

}  // namespace granflow::analysis
