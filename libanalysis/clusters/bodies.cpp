#include "libanalysis/clusters/bodies.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granflow::analysis {

namespace {
// Is x (in [0, L)) inside the run of c, bins counted from its first bin?
bool inside(const Cluster& c, double x, double L, std::size_t bins) {
  const std::size_t b = density_bin(x, L, bins);
  return (b + bins - c.first_bin) % bins < c.bins;
}
}  // namespace

std::vector<Body> find_bodies(std::span<const double> x, std::span<const double> y, double L,
                              const ClusterOptions& o, double merge_gap, double continue_fraction) {
  if (!(continue_fraction > 0.0 && continue_fraction <= 1.0))
    throw std::invalid_argument("find_bodies: continue_fraction must be in (0, 1]");
  const std::vector<Cluster> strong = find_clusters(x, y, L, o, merge_gap);
  std::vector<Body> out;
  if (continue_fraction == 1.0) {
    for (const Cluster& c : strong) out.push_back({c, true});
    return out;
  }
  ClusterOptions weak = o;
  weak.threshold_factor = o.threshold_factor * continue_fraction;
  const std::vector<Cluster> wide = find_clusters(x, y, L, weak, merge_gap);
  // The same bin grid as find_clusters' profile (coarse_density's rounding).
  const std::size_t bins = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(L / o.density.bin_width)));
  std::vector<char> placed(strong.size(), 0);
  for (const Cluster& w : wide) {
    Body b{w, false};
    for (std::size_t s = 0; s < strong.size(); ++s)
      if (inside(w, strong[s].centre, L, bins)) {
        b.strong = true;
        placed[s] = 1;
      }
    out.push_back(b);
  }
  for (std::size_t s = 0; s < strong.size(); ++s)
    if (!placed[s]) out.push_back({strong[s], true});
  std::sort(out.begin(), out.end(), [](const Body& a, const Body& b) { return a.cluster.centre < b.cluster.centre; });
  return out;
}

std::vector<Body> strong_bodies(std::span<const Cluster> clusters) {
  std::vector<Body> out;
  for (const Cluster& c : clusters) out.push_back({c, true});
  return out;
}

}  // namespace granflow::analysis
