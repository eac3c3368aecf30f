#pragma once
// The dense bodies of one snapshot as the cluster tracker sees them, with
// hysteresis on the density threshold: a body is outlined at a lower
// (continuation) threshold and is "strong" when it holds a run above the
// cluster threshold itself. A track may only be born on a strong body but
// lives on while its body stays above the lower level, so a cluster whose
// density hovers near the threshold is not cut into pieces every time it
// dips under it for a frame or two.

#include <span>
#include <vector>

#include "libanalysis/clusters/cluster.hpp"

namespace granflow::analysis {

struct Body {
  Cluster cluster;      ///< geometry of the body at the level it was outlined at
  bool strong = false;  ///< holds a run above the cluster threshold: may start a track
};

/// find_clusters at options.threshold_factor (strong runs) and at
/// continue_fraction x that factor (the bodies), both with merge_gap. Each
/// body that passes find_cluster's own tests (length, uniform-placement p)
/// is returned, strong when a strong run's centre lies inside it; a strong
/// run inside no accepted body (its wider outline failed the p test) is
/// returned as a strong body of its own. continue_fraction = 1: no
/// hysteresis (the bodies are the strong runs). In order of position.
[[nodiscard]] std::vector<Body> find_bodies(std::span<const double> x, std::span<const double> y, double L,
                                            const ClusterOptions& options, double merge_gap,
                                            double continue_fraction);

/// Every cluster as a strong body (a caller without a lower threshold).
[[nodiscard]] std::vector<Body> strong_bodies(std::span<const Cluster> clusters);

}  // namespace granflow::analysis
