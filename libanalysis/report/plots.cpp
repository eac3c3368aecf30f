#include "libanalysis/report/plots.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "libanalysis/present/figure.hpp"

namespace granflow::analysis::report {

namespace fs = std::filesystem;

namespace {

const std::array<const char*, 8> kRunFigures = {"mean_E", "flux", "E1", "spectrum", "spacetime", "crossings", "kw", "sigma"};
const std::array<const char*, 2> kFormats = {"png", "svg"};

std::string gq(const std::string& s) { return present::gnuplot_quote(s); }

std::string num(double v, int digits = 10) {
  if (!std::isfinite(v)) return "?";  // gnuplot: missing value (set datafile missing '?')
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string short_num(double v) { return num(v, 4); }

std::string missing_gnuplot(const std::string& name) {
  return "cannot make plots: " + present::missing_gnuplot(name) + ", set GRANFLOW_GNUPLOT, or leave out --plots";
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw PlotToolError("cannot write '" + p.string() + "'");
}

// The report's look: DejaVu Sans 11, no enhanced text (names hold underscores).
std::string terminal(const std::string& format, int width, int height) {
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  return format == "png" ? "set terminal pngcairo size " + size + " noenhanced font 'DejaVu Sans,11'\n"
                         : "set terminal svg size " + size + " dynamic noenhanced font 'DejaVu Sans,11'\n";
}

const present::FigureLook kLook{{kFormats.begin(), kFormats.end()}, &terminal, "unset output\n"};

using present::Figure;

// A figure of the report: 960 x 640, or 1400 x 640 when wide.
Figure figure(std::string name, std::string body, bool wide = false) {
  return Figure{std::move(name), std::move(body), wide ? 1400 : 960, 640};
}

std::string script_for(const std::vector<Figure>& figures) {
  return present::gnuplot_script("# Written by granflow analyze; run with: gnuplot <this file> (in this directory)\n"
                                 "set datafile missing '?'\n",
                                 figures, kLook);
}

// Runs gnuplot on `script` inside dir and checks every figure appeared.
void run_gnuplot(const PlotOptions& o, const fs::path& dir, const std::string& script,
                 const std::vector<Figure>& figures, PlotResult& result) {
  try {
    for (std::string& w : present::run_gnuplot(o.gnuplot, dir.string(), script, present::figure_files(figures, kLook)))
      result.written.push_back(std::move(w));
  } catch (const present::FigureError& e) {
    throw PlotToolError(e.what());
  }
  for (const Figure& f : figures) result.figures.push_back(f.name);
}

std::string vline(double t, const char* colour, const char* dash = "2") {
  if (!std::isfinite(t)) return {};
  return "set arrow from " + num(t) + ", graph 0 to " + num(t) + ", graph 1 nohead dt " + dash + " lw 1.5 lc rgb '" +
         colour + "' front\n";
}

// Vertical markers for the transient and the onset, with the key entries
// drawn as dummy lines so a reader knows which is which.
std::string time_markers(const RunSummary& s, std::string& plots) {
  std::string set = vline(s.transient, "gray40");
  plots += ", keyentry with lines dt 2 lw 1.5 lc rgb 'gray40' title 'transient'";
  if (s.onset.available && !s.onset.censored) {
    set += vline(s.onset.t_onset, "red");
    plots += ", keyentry with lines dt 2 lw 1.5 lc rgb 'red' title 'onset'";
  }
  return set;
}

std::string state_tag(const RunSummary& s) {
  std::string t = s.flow.available ? s.flow.state : std::string("state unknown");
  if (s.clustering.available) t += s.clustering.clustered ? ", clustered" : ", not clustered";
  return t;
}

// Rows of x t value with a blank line after each t, for 'with image';
// frames off the even time grid are dropped (image needs a regular grid),
// and bins are merged so at most 500 columns remain.
std::string spacetime_data(const std::vector<double>& time, const std::vector<double>& density, std::size_t nb,
                           double bin_width, double mean_density, std::size_t& rows, double& t_last) {
  std::string out = "# x  t  density / (n / L)\n";
  rows = 0;
  const std::size_t nt = time.size();
  if (nb == 0 || nt < 2) return out;
  const std::size_t merge = (nb + 499) / 500;
  const double step = time[1] - time[0];
  for (std::size_t r = 0; r < nt; ++r) {
    const double expect = time[0] + static_cast<double>(rows) * step;
    if (std::fabs(time[r] - expect) > 1e-6 * std::max(1.0, std::fabs(step))) continue;
    for (std::size_t a = 0; a + merge <= nb; a += merge) {
      double sum = 0.0;
      for (std::size_t k = a; k < a + merge; ++k) sum += density[r * nb + k];
      const double x = (static_cast<double>(a) + 0.5 * static_cast<double>(merge)) * bin_width;
      out += num(x, 8) + " " + num(time[r], 10) + " " + num(sum / static_cast<double>(merge) / mean_density, 6) + "\n";
    }
    out += "\n";
    t_last = time[r];
    ++rows;
  }
  return out;
}

std::vector<Figure> run_figures(const RunInput& in, const RunReport& rep, const std::string& P, const fs::path& dir,
                                PlotResult& result) {
  const RunSummary& s = rep.summary;
  const RunSeries& ser = rep.series;
  std::vector<Figure> figs;
  const std::string title_head = s.scene.name + " (n = " + std::to_string(s.scene.n) + ", L = " + short_num(s.scene.L) +
                                 ", rho = " + short_num(s.scene.rho) + ", sin theta = " + short_num(s.scene.sin_theta) +
                                 "; " + state_tag(s) + ")";
  // Series are written whole up to 50000 points, else every k-th sample.
  auto stride_of = [](std::size_t n) { return std::max<std::size_t>(1, (n + 49999) / 50000); };

  // mean E(t), log y (paper Fig. 2 and Fig. 5a).
  if (in.mean_E.empty()) {
    result.skipped.push_back(P + "_mean_E: no mean E series");
  } else {
    std::string d = "# t  mean_E\n";
    const std::size_t k = stride_of(in.mean_E.size());
    for (std::size_t i = 0; i < in.mean_E.size(); i += k) d += num(in.energy_time[i]) + " " + num(in.mean_E[i]) + "\n";
    write_file(dir / (P + "_mean_E.dat"), d);
    std::string plots = "plot " + gq(P + "_mean_E.dat") + " using 1:($2 > 0 ? $2 : NaN) with lines lw 1 lc rgb '#1f77b4' title 'mean E'";
    std::string body = "reset\nset title " + gq(title_head + ": mean E(t)") + "\nset xlabel 't'\nset ylabel 'mean E'\n"
                       "set logscale y\nset grid\nset key bottom right opaque box\n";
    body += time_markers(s, plots);
    std::string blocks;
    const auto plateau = [&](const Plateau& p, const char* label, const char* colour) {
      if (!p.available) return;
      const double t1 = std::isinf(p.t_end) ? s.scene.t_reached : p.t_end;
      blocks += "$" + std::string(label) + " << EOD\n" + num(p.t_begin) + " " + num(p.stats.mean) + "\n" + num(t1) +
                " " + num(p.stats.mean) + "\nEOD\n";
      plots += ", $" + std::string(label) + " with lines lw 3 lc rgb '" + colour + "' title " +
               gq(std::string(label == std::string("after") ? "plateau after onset "
                              : s.onset.available && !s.onset.censored ? "plateau before onset "
                                                                        : "plateau (no onset) ") +
                  short_num(p.stats.mean) + " +- " + num(p.stats.standard_error, 2));
    };
    plateau(s.energy.before, "before", "#ff7f0e");
    plateau(s.energy.after, "after", "#2ca02c");
    figs.push_back({P + "_mean_E", blocks + body + plots + "\n"});
  }

  // Phi(t) (paper Fig. 4).
  if (ser.flux.size() == 0) {
    result.skipped.push_back(P + "_flux: " + (s.flux.missing.empty() ? std::string("no flux bins") : s.flux.missing));
  } else {
    std::string d = "# bin_start  Phi(net)  down  up\n";
    for (std::size_t k = 0; k < ser.flux.size(); ++k)
      d += num(ser.flux.bin_start(k)) + " " + num(ser.flux.net[k]) + " " + num(ser.flux.down[k]) + " " +
           num(ser.flux.up[k]) + "\n";
    write_file(dir / (P + "_flux.dat"), d);
    std::string plots = "plot " + gq(P + "_flux.dat") + " using 1:2 with steps lw 1 lc rgb '#1f77b4' title " +
                        gq("Phi: net crossings of x = " + short_num(in.flux_x) + " per " + short_num(ser.flux.dt));
    std::string body = "reset\nset title " + gq(title_head + ": flux Phi(t)") + "\nset xlabel 't'\nset ylabel 'Phi'\n"
                       "set grid\nset key top left opaque box\n";
    body += time_markers(s, plots);
    figs.push_back({P + "_flux", body + plots + "\n"});
  }

  // E_1(t) (paper Fig. 5b).
  if (in.tracked_particle == 0 || in.E_tracked.size() != in.energy_time.size() || in.E_tracked.empty()) {
    result.skipped.push_back(P + "_E1: no tracked particle in the file");
  } else {
    const std::string label = "E_" + std::to_string(in.tracked_particle);
    std::string d = "# t  " + label + "\n";
    const std::size_t k = stride_of(in.E_tracked.size());
    for (std::size_t i = 0; i < in.E_tracked.size(); i += k) d += num(in.energy_time[i]) + " " + num(in.E_tracked[i]) + "\n";
    write_file(dir / (P + "_E1.dat"), d);
    std::string plots = "plot " + gq(P + "_E1.dat") + " using 1:2 with lines lw 1 lc rgb '#9467bd' title " +
                        gq(label + " (particle " + std::to_string(in.tracked_particle) + ")");
    std::string body = "reset\nset title " + gq(title_head + ": " + label + "(t)") + "\nset xlabel 't'\nset ylabel " +
                       gq(label) + "\nset grid\nset key top left opaque box\n";
    body += time_markers(s, plots);
    figs.push_back({P + "_E1", body + plots + "\n"});
  }

  // The flux spectrum with the tested line marked.
  if (!ser.have_spectrum) {
    result.skipped.push_back(P + "_spectrum: " + s.clustering.missing);
  } else {
    const PeriodicityReport& pr = ser.periodicity;
    std::string d = "# f  Welch PSD  red-noise background (AR(1), scaled; ? outside the band)\n";
    for (std::size_t k = 1; k < pr.spectrum.frequency.size(); ++k) {
      const bool in_band = k >= pr.band.first && k <= pr.band.last;
      d += num(pr.spectrum.frequency[k]) + " " + num(pr.spectrum.power[k]) + " " +
           (in_band ? num(pr.red_background[k]) : std::string("?")) + "\n";
    }
    write_file(dir / (P + "_spectrum.dat"), d);
    const std::string verdict = "T = " + short_num(s.clustering.period) + ", v_c = " + short_num(s.clustering.v_c) +
                                ", p_red = " + num(s.clustering.p_red, 3) +
                                (s.clustering.clustered ? " (significant)" : " (not significant)");
    std::string body = "reset\nset title " + gq(title_head + ": flux spectrum from t = " + short_num(s.clustering.t_begin)) +
                       "\nset xlabel 'f'\nset ylabel 'PSD of Phi'\nset logscale y\nset grid\nset key top right opaque box\n";
    body += vline(pr.frequency, "red");
    body += "$peak << EOD\n" + num(pr.peak.frequency) + " " + num(pr.peak.power) + "\nEOD\n";
    std::string plots = "plot " + gq(P + "_spectrum.dat") + " using 1:2 with linespoints pt 7 ps 0.4 lw 1 lc rgb '#1f77b4' title 'Welch PSD', " +
                        gq(P + "_spectrum.dat") + " using 1:3 with lines dt 2 lw 1.5 lc rgb 'gray30' title 'red-noise background', " +
                        "$peak with points pt 6 ps 2.5 lw 2 lc rgb 'red' title " + gq("tested line: " + verdict) +
                        ", keyentry with lines dt 2 lw 1.5 lc rgb 'red' title 'its refined frequency 1/T'";
    figs.push_back({P + "_spectrum", body + plots + "\n"});
  }

  // Space-time diagram of the coarse-grained density: the whole run (left)
  // and its last few periods at every snapshot (right), where the slope of
  // the travelling cluster can be read.
  std::size_t rows = 0, zoom_rows = 0;
  double t_last = nan, zoom_last = nan;
  const std::string st = spacetime_data(ser.density_time, ser.density, ser.density_bins, ser.density_bin_width,
                                        s.scene.rho, rows, t_last);
  const std::string zt = spacetime_data(ser.zoom_time, ser.zoom_density, ser.density_bins, ser.density_bin_width,
                                        s.scene.rho, zoom_rows, zoom_last);
  if (rows < 2) {
    result.skipped.push_back(P + "_spacetime: " + (in.snapshot_time.empty() ? std::string("no snapshots in the file")
                                                                             : std::string("fewer than 2 snapshots")));
  } else {
    write_file(dir / (P + "_spacetime.dat"), st);
    // A zoom is worth a panel only when it shows much less than the whole run.
    const bool zoom = zoom_rows >= 2 && 2 * zoom_rows <= in.snapshot_time.size();
    if (zoom) write_file(dir / (P + "_spacetime_zoom.dat"), zt);
    std::string centres;
    if (!ser.centre.empty()) {
      std::string c = "# t  centre x (wrapped into [0, L)), the snapshots of the speed fit\n";
      for (std::size_t i = 0; i < ser.centre.size(); ++i) {
        double x = std::fmod(ser.centre[i], s.scene.L);
        if (x < 0) x += s.scene.L;
        c += num(ser.centre_time[i]) + " " + num(x) + "\n";
      }
      write_file(dir / (P + "_centre.dat"), c);
      centres = ", " + gq(P + "_centre.dat") + " using 2:1 with points pt 7 ps 0.5 lc rgb 'red' title 'cluster centre (speed fit)'";
    }
    const std::string onset_line =
        s.onset.available && !s.onset.censored
            ? "set arrow from 0, " + num(s.onset.t_onset) + " to " + num(s.scene.L) + ", " + num(s.onset.t_onset) +
                  " nohead dt 2 lw 1.5 lc rgb 'red' front\n"
            : std::string();
    auto panel = [&](const std::string& file, double t0, double t1, const std::string& title) {
      return "set title " + gq(title) + "\nset xrange [0:" + num(s.scene.L) + "]\nset yrange [" + num(t0) + ":" +
             num(t1) + "]\nplot " + gq(file) + " using 1:2:3 with image notitle" + centres + "\n";
    };
    std::string body = "reset\nset multiplot layout 1," + std::string(zoom ? "2" : "1") + " title " +
                       gq(title_head + ": density along x (smoothed, / (n/L))") +
                       "\nset xlabel 'x'\nset ylabel 't'\nset cbrange [0:*]\n"
                       "set palette defined (0 '#ffffff', 1 '#9ecae1', 2 '#3182bd', 4 '#08306b', 8 '#000000')\n" +
                       std::string(centres.empty() ? "unset key\n" : "set key top right opaque box\n") + onset_line;
    body += panel(P + "_spacetime.dat", ser.density_time.front(), t_last, "whole run");
    if (zoom) {
      body += "unset cblabel\n";
      body += panel(P + "_spacetime_zoom.dat", ser.zoom_time.front(), zoom_last,
                    "last " + std::to_string(zoom_rows) + " snapshots");
    }
    body += "unset multiplot\n";
    figs.push_back(figure(P + "_spacetime", body, zoom));
  }

  // The class figures: the crossing spectrum (no bins), the space-time
  // spectrum of the density (m against signed f, with the line the disks'
  // mean velocity would put a mode on) and sigma(k).
  const FlowClassSummary& fc = s.flow_class;
  if (!ser.have_flow_class || !ser.flow_class.crossing_available) {
    result.skipped.push_back(P + "_crossings: " + (fc.missing.empty() ? fc.crossing_missing : fc.missing));
  } else {
    const CrossingSpectrum& cs = ser.flow_class.crossing;
    std::string d = "# f  |sum exp(-2 pi i f t_j)|^2 / N  local background (? outside the band)\n";
    const std::size_t top = std::min(cs.frequency.size(), cs.band_last + 1 + cs.band_first);
    const std::size_t k = std::max<std::size_t>(1, (top + 49999) / 50000);
    for (std::size_t i = 1; i < top; i += k) {
      const bool in_band = i >= cs.band_first && i <= cs.band_last;
      d += num(cs.frequency[i]) + " " + num(cs.power[i]) + " " + (in_band ? num(cs.background[i]) : std::string("?")) + "\n";
    }
    write_file(dir / (P + "_crossings.dat"), d);
    std::string body = "reset\nset title " + gq(title_head + ": spectrum of the crossing times (" + fc.verdict + ")") +
                       "\nset xlabel 'f'\nset ylabel 'periodogram / N'\nset logscale y\nset grid\nset key top right opaque box\n";
    std::string plots = "plot " + gq(P + "_crossings.dat") + " using 1:2 with lines lw 1 lc rgb '#1f77b4' title 'crossing periodogram', " +
                        gq(P + "_crossings.dat") + " using 1:3 with lines dt 2 lw 1.5 lc rgb 'gray30' title 'local background (median of neighbours)'";
    if (std::isfinite(cs.lap_frequency) && cs.lap_frequency != 0.0) {
      for (int j = 1; j <= 4; ++j) body += vline(j * std::fabs(cs.lap_frequency), "#2ca02c", "3");
      plots += ", keyentry with lines dt 3 lw 1.5 lc rgb '#2ca02c' title 'j |<u>| / L (lap harmonics)'";
    }
    body += vline(cs.frequency_refined, "red");
    plots += ", keyentry with lines dt 2 lw 1.5 lc rgb 'red' title " +
             gq("tested line: T = " + short_num(cs.period) + ", p = " + num(cs.p_value, 3));
    figs.push_back({P + "_crossings", body + plots + "\n"});
  }
  if (!ser.have_flow_class || !ser.flow_class.spacetime_available) {
    const std::string why = fc.missing.empty() ? fc.spacetime_missing : fc.missing;
    result.skipped.push_back(P + "_kw: " + why);
    result.skipped.push_back(P + "_sigma: " + why);
  } else {
    const SpaceTime& stp = ser.flow_class.spacetime;
    const std::size_t M = std::min<std::size_t>(stp.modes.size(), 32), F = stp.frequency.size();
    const std::size_t merge = (F + 799) / 800;
    std::string d = "# f  m  log10 power (max over merged ordinates)\n";
    for (std::size_t m = 1; m <= M; ++m) {
      for (std::size_t a = 0; a + merge <= F; a += merge) {
        double mx = 0.0;
        for (std::size_t j = a; j < a + merge; ++j) mx = std::max(mx, stp.power[(m - 1) * F + j]);
        d += num(stp.frequency[a + merge / 2], 8) + " " + std::to_string(m) + " " + num(std::log10(std::max(mx, 1e-12)), 5) + "\n";
      }
      d += "\n";
    }
    write_file(dir / (P + "_kw.dat"), d);
    const double u = fc.mean_velocity, L = s.scene.L;
    std::string body = "reset\nset title " + gq(title_head + ": space-time spectrum of n(x, t)") +
                       "\nset xlabel 'f (signed: > 0 travels down-slope)'\nset ylabel 'mode m (k = 2 pi m / L)'\n"
                       "set cblabel 'log10 |N(m, f)|^2 / n'\nset yrange [0.5:" + num(static_cast<double>(M) + 0.5) + "]\n"
                       "set key top left opaque box\nset palette defined (0 '#ffffff', 1 '#9ecae1', 2 '#3182bd', 3 '#08306b')\n";
    std::string plots = "plot " + gq(P + "_kw.dat") + " using 1:2:3 with image notitle";
    if (std::isfinite(u)) {
      body += "disk(m) = m * " + num(u) + " / " + num(L) + "\n";
      // Parametric: the line (f, m) = (m <u> / L, m) over the drawn modes.
      plots = "set parametric\nset trange [0.5:" + num(static_cast<double>(M) + 0.5) + "]\n" +
              "plot " + gq(P + "_kw.dat") + " using 1:2:3 with image notitle, disk(t), t with lines lw 1.5 dt 2 lc rgb 'red' title " +
              gq("f = m <u> / L, <u> = " + short_num(u));
    }
    figs.push_back({P + "_kw", body + plots + "\n"});

    std::string g = "# k  sigma  sigma_error  m  resolved\n";
    for (const ModeSummary& m : stp.modes)
      if (std::isfinite(m.growth_rate))
        g += num(m.k) + " " + num(m.growth_rate) + " " + num(m.growth_error) + " " + std::to_string(m.m) + " " +
             (m.resolved ? "1" : "0") + "\n";
    write_file(dir / (P + "_sigma.dat"), g);
    std::string gb = "reset\nset title " + gq(title_head + ": growth rate sigma(k) of |n_k|, t = " + short_num(stp.growth_begin) +
                                              " .. " + short_num(stp.growth_end)) +
                     "\nset xlabel 'k'\nset ylabel 'sigma'\nset logscale x\nset grid\nset key top right opaque box\n";
    gb += "plot " + gq(P + "_sigma.dat") + " using 1:2:3 with yerrorbars pt 7 ps 0.5 lc rgb '#1f77b4' title 'sigma(k)', 0 with lines lc rgb 'gray50' notitle\n";
    figs.push_back({P + "_sigma", gb});
  }
  return figs;
}

Figure survival_figure(const EnsembleSummary& e, const fs::path& dir) {
  const KaplanMeier& km = e.survival;
  double t_max = 0.0;
  for (double t : e.times) t_max = std::max(t_max, t);
  std::string d = "# t  S  lower  upper (Kaplan-Meier, steps)\n0 1 1 1\n";
  for (std::size_t i = 0; i < km.time.size(); ++i)
    d += num(km.time[i]) + " " + num(km.survival[i]) + " " + num(km.lower[i]) + " " + num(km.upper[i]) + "\n";
  const double s_end = km.survival.empty() ? 1.0 : km.survival.back();
  const double lo_end = km.lower.empty() ? 1.0 : km.lower.back();
  const double up_end = km.upper.empty() ? 1.0 : km.upper.back();
  d += num(t_max) + " " + num(s_end) + " " + num(lo_end) + " " + num(up_end) + "\n";
  write_file(dir / "survival.dat", d);
  std::string c = "# censored lifetimes: t  S(t)\n";
  bool any_censored = false;
  for (std::size_t i = 0; i < e.times.size(); ++i)
    if (!e.observed[i]) {
      c += num(e.times[i]) + " " + num(km.at(e.times[i])) + "\n";
      any_censored = true;
    }
  write_file(dir / "survival_censored.dat", c);
  const std::string conf = short_num(100.0 * e.confidence) + "%";
  std::string body = "reset\nset title " + gq("uniform flow survival, " + std::to_string(e.times.size()) + (e.times.size() == 1 ? " run" : " runs")) +
                     "\nset xlabel 't'\nset ylabel 'S(t): uniform flow still alive'\nset yrange [0:1.05]\n"
                     "set xrange [0:" + num(std::max(t_max, 1.0) * 1.05) + "]\nset grid\nset key bottom left opaque box\n";
  std::string plots = "plot 'survival.dat' using 1:2 with steps lw 2 lc rgb '#1f77b4' title 'Kaplan-Meier', "
                      "'survival.dat' using 1:3 with steps dt 2 lc rgb '#1f77b4' title " + gq(conf + " band (log-log)") +
                      ", 'survival.dat' using 1:4 with steps dt 2 lc rgb '#1f77b4' notitle";
  if (any_censored) plots += ", 'survival_censored.dat' using 1:2 with points pt 2 ps 1.5 lc rgb 'black' title 'censored'";
  if (std::isfinite(e.exponential.mean) && e.exponential.mean > 0)
    plots += ", exp(-x / " + num(e.exponential.mean) + ") with lines lw 1.5 lc rgb '#d62728' title " +
             gq("exponential, mean " + short_num(e.exponential.mean));
  return {"survival", body + plots + "\n"};
}

}  // namespace

std::vector<std::string> plot_prefixes(std::span<const std::string> paths) {
  std::vector<std::string> out;
  std::set<std::string> used;
  for (const std::string& p : paths) {
    std::string stem = fs::path(p).filename().string();
    for (const char* ext : {".partial", ".h5", ".hdf5"})
      if (stem.size() > std::string(ext).size() && stem.ends_with(ext)) stem.resize(stem.size() - std::string(ext).size());
    for (char& c : stem)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_')) c = '_';
    if (stem.empty()) stem = "run";
    std::string name = stem;
    for (int k = 2; used.count(name) || name == "survival"; ++k) name = stem + "_" + std::to_string(k);
    used.insert(name);
    out.push_back(name);
  }
  return out;
}

std::vector<std::string> plot_files(std::span<const std::string> prefixes, bool survival) {
  std::vector<std::string> out;
  for (const std::string& P : prefixes) {
    for (const char* f : kRunFigures) {
      for (const char* fmt : kFormats) out.push_back(P + "_" + f + "." + fmt);
      out.push_back(P + "_" + f + ".dat");
    }
    out.push_back(P + "_centre.dat");
    out.push_back(P + "_spacetime_zoom.dat");
    out.push_back(P + ".gp");
  }
  if (survival)
    for (const char* f : {"survival.png", "survival.svg", "survival.dat", "survival_censored.dat", "survival.gp"})
      out.push_back(f);
  return out;
}

void prepare_plots(const PlotOptions& o, std::span<const std::string> files) {
  if (present::find_program(o.gnuplot).empty()) throw PlotToolError(missing_gnuplot(o.gnuplot));
  const fs::path dir(o.dir);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw PlotFilesExist("--plots: '" + o.dir + "' exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw PlotToolError("--plots: cannot create '" + o.dir + "': " + ec.message());
  if (o.force) return;
  std::vector<std::string> there;
  for (const std::string& f : files)
    if (fs::exists(dir / f, ec)) there.push_back(f);
  if (there.empty()) return;
  std::string list;
  for (std::size_t i = 0; i < there.size() && i < 6; ++i) list += (i ? ", " : "") + there[i];
  if (there.size() > 6) list += ", ... (" + std::to_string(there.size()) + " in all)";
  throw PlotFilesExist("--plots: '" + o.dir + "' already holds " + list +
                       "; granflow never overwrites plot files unless asked (--force)");
}

PlotResult write_plots(const PlotOptions& o, std::span<const RunInput> runs, std::span<const RunReport> reports,
                       std::span<const std::string> prefixes, const EnsembleSummary* ensemble) {
  PlotResult result;
  const fs::path dir(o.dir);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::vector<Figure> figs = run_figures(runs[i], reports[i], prefixes[i], dir, result);
    if (figs.empty()) continue;
    const std::string script = prefixes[i] + ".gp";
    write_file(dir / script, script_for(figs));
    run_gnuplot(o, dir, script, figs, result);
  }
  if (ensemble) {
    if (!ensemble->available) {
      result.skipped.push_back("survival: " + ensemble->missing);
    } else {
      const std::vector<Figure> figs{survival_figure(*ensemble, dir)};
      write_file(dir / "survival.gp", script_for(figs));
      run_gnuplot(o, dir, "survival.gp", figs, result);
    }
  }
  return result;
}

}  // namespace granflow::analysis::report
