#include "libanalysis/classify/flow_class.hpp"

#include <cmath>
#include <cstdio>

#include "libsim/core/format.hpp"

namespace granflow::analysis {

const char* to_string(FlowClass c) {
  switch (c) {
    case FlowClass::noise: return "noise";
    case FlowClass::lapping: return "lapping";
    case FlowClass::density_wave: return "density wave";
    case FlowClass::cluster: return "cluster";
    case FlowClass::transient: return "transient";
    case FlowClass::undecided: return "undecided";
  }
  return "undecided";
}

namespace {
std::string num(double x) { return sim::format_4g(x); }
}  // namespace

Classification classify_flow(const ClassInput& in, const ClassifyOptions& o) {
  Classification c;
  auto say = [&](std::string s) { c.evidence.push_back(std::move(s)); };
  const double u = in.mean_velocity;
  const bool have_u = std::isfinite(u) && u != 0.0 && std::isfinite(in.L) && in.L > 0.0;
  const double f_lap = have_u ? std::fabs(u) / in.L : Classification::nan;
  if (have_u) say("disks: mean velocity <u> = " + num(u) + ", lap frequency |<u>|/L = " + num(f_lap));

  if (!in.flux_available) {
    say("crossing spectrum: not available");
  } else if (in.flux_line) {
    std::string s = "crossing spectrum: a line at f = " + num(in.flux_frequency) + " (p = " + num(in.flux_p) + ")";
    if (have_u && std::isfinite(in.flux_frequency)) {
      const double j = std::round(in.flux_frequency / f_lap);
      if (j >= 1.0 && j <= static_cast<double>(o.max_harmonic) &&
          std::fabs(in.flux_frequency - j * f_lap) <= o.lap_tolerance * j * f_lap)
        c.lap_harmonic = static_cast<std::size_t>(j);
      s += c.lap_harmonic ? ", at " + std::to_string(c.lap_harmonic) + " x the lap frequency"
                          : ", " + num(in.flux_frequency / f_lap) + " x the lap frequency (not a lap harmonic)";
    }
    say(s);
  } else {
    say("crossing spectrum: no line above the local background (p = " + num(in.flux_p) + ")");
  }

  const bool present = in.tracks_available && in.presence >= o.min_presence;
  if (!in.tracks_available) say("tracked clusters: not available");
  else
    say("tracked clusters: present in " + num(100.0 * in.presence) + "% of the frames (need " +
        num(100.0 * o.min_presence) + "%)" +
        (in.presence > 0.0 ? ", typically " + std::to_string(in.clusters) + " at once, speed " + num(in.cluster_speed) +
                                 ", disks inside move at " + num(in.member_velocity)
                           : std::string()));

  const bool wave_mode = in.spacetime_available && in.mode > 0 && in.mode_power >= o.wave_power && have_u &&
                         std::fabs(in.mode_phase_speed - u) > o.wave_speed_tolerance * std::fabs(u);
  if (!in.spacetime_available) say("space-time spectrum: not available");
  else if (in.mode == 0) say("space-time spectrum: no mode resolved by the snapshot cadence");
  else
    say("space-time spectrum: dominant mode m = " + std::to_string(in.mode) + ", power " + num(in.mode_power) +
        " x uniform, phase speed " + num(in.mode_phase_speed) +
        (have_u ? " = " + num(in.mode_phase_speed / u) + " x <u>" : std::string()));

  if (in.transient) {
    say("the flow is still changing (stationarity test): no verdict yet");
    c.verdict = FlowClass::transient;
    return c;
  }

  if (present) {
    const double ref = std::isfinite(in.member_velocity) ? in.member_velocity : u;
    c.body_speed = in.cluster_speed;
    if (!(std::fabs(in.longest_track_laps) >= o.min_track_laps) && in.spacetime_available && in.mode > 0 &&
        in.mode_power >= o.wave_power) {
      c.body_speed = in.mode_phase_speed;
      say("tracks shorter than " + num(o.min_track_laps) + " lap: the body's speed is the dominant mode's phase speed " +
          num(c.body_speed));
    }
    const bool with_disks =
        std::isfinite(ref) && std::fabs(c.body_speed - ref) <= o.with_disks_tolerance * std::fabs(ref);
    if (in.flux_line && std::isfinite(c.body_speed) && c.body_speed != 0.0) {
      c.flux_over_cluster = in.flux_frequency * in.L / std::fabs(c.body_speed);
      const double k = static_cast<double>(in.clusters);
      c.flux_matches_clusters = k > 0.0 && std::fabs(c.flux_over_cluster - k) <= o.lap_tolerance * k;
      say("cross-check: flux line f L / |v_body| = " + num(c.flux_over_cluster) + " against " +
          std::to_string(in.clusters) + " cluster(s): " + (c.flux_matches_clusters ? "agrees" : "disagrees"));
    }
    if (with_disks) {
      say("a localised dense body travelling with its disks (|v_body - v_disks inside| = " +
          num(100.0 * std::fabs(c.body_speed - ref) / std::fabs(ref)) + "% <= " +
          num(100.0 * o.with_disks_tolerance) + "%)");
      c.verdict = FlowClass::cluster;
    } else {
      say("a dense region whose speed differs from its disks' by " +
          num(100.0 * std::fabs(c.body_speed - ref) / std::fabs(ref)) + "% > " + num(100.0 * o.with_disks_tolerance) +
          "%: the disks pass through it");
      c.verdict = FlowClass::density_wave;
    }
    return c;
  }
  if (wave_mode) {
    say("a travelling modulation (power >= " + num(o.wave_power) + " x uniform) whose phase speed differs from <u> by more than " +
        num(100.0 * o.wave_speed_tolerance) + "%");
    c.verdict = FlowClass::density_wave;
    return c;
  }
  if (in.flux_line && c.lap_harmonic > 0) {
    say("the flux line is the disks' own lap line, with no localised density excess");
    c.verdict = FlowClass::lapping;
    return c;
  }
  if (in.flux_line) {
    say("a flux line that is not at a lap harmonic, with no cluster: a collective modulation");
    c.verdict = FlowClass::density_wave;
    return c;
  }
  c.verdict = in.flux_available ? FlowClass::noise : FlowClass::undecided;
  return c;
}

}  // namespace granflow::analysis
