// granflow analyze on real run files made here by the engine: the summary
// field by field against values computed in this file from RunData, the JSON
// parsed and compared with the text, the figures, and the bad-file messages.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "libanalysis/report/analyze.hpp"
#include "libanalysis/present/json.hpp"
#include "libanalysis/report/json.hpp"
#include "libanalysis/report/read_run.hpp"
#include "libanalysis/report/text.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/io/h5.hpp"
#include "libsim/io/run_file.hpp"
#include "tests/sim/cli.hpp"

namespace fs = std::filesystem;
namespace rep = granflow::analysis::report;

namespace {

// The granflow program, as a user runs it (stdout and stderr together).
granflow::test::Result cli(const std::string& args) { return granflow::test::granflow(args); }

// ---- a minimal JSON reader, enough to check what analyze prints ----
struct Json {
  enum Kind { null, boolean, number, string, array, object } kind = null;
  bool b = false;
  double num = 0.0;
  std::string str;
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json>> members;

  const Json& operator[](const std::string& k) const {
    for (const auto& [name, v] : members)
      if (name == k) return v;
    throw std::runtime_error("no key '" + k + "'");
  }
  const Json& operator[](std::size_t i) const { return items.at(i); }
  bool has(const std::string& k) const {
    return std::any_of(members.begin(), members.end(), [&](const auto& m) { return m.first == k; });
  }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& s) : s_(s) {}
  Json parse() {
    Json v = value();
    space();
    if (i_ != s_.size()) fail("trailing text");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    throw std::runtime_error("JSON: " + what + " at offset " + std::to_string(i_));
  }
  void space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    space();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(std::string("expected '") + c + "'");
  }
  bool word(const char* w) {
    const std::size_t n = std::char_traits<char>::length(w);
    if (s_.compare(i_, n, w) != 0) return false;
    i_ += n;
    return true;
  }
  std::string text() {
    expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c == '\\') {
        if (i_ >= s_.size()) fail("bad escape");
        const char e = s_[i_++];
        switch (e) {
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'r': out += '\r'; break;
          case 'u': out += static_cast<char>(std::stoi(s_.substr(i_, 4), nullptr, 16)); i_ += 4; break;
          default: out += e;
        }
      } else {
        out += c;
      }
    }
    expect('"');
    return out;
  }
  Json value() {
    space();
    Json v;
    if (i_ >= s_.size()) fail("unexpected end");
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      v.kind = Json::object;
      if (eat('}')) return v;
      do {
        space();
        std::string k = text();
        expect(':');
        v.members.emplace_back(std::move(k), value());
      } while (eat(','));
      expect('}');
    } else if (c == '[') {
      ++i_;
      v.kind = Json::array;
      if (eat(']')) return v;
      do v.items.push_back(value());
      while (eat(','));
      expect(']');
    } else if (c == '"') {
      v.kind = Json::string;
      v.str = text();
    } else if (word("true")) {
      v.kind = Json::boolean;
      v.b = true;
    } else if (word("false")) {
      v.kind = Json::boolean;
    } else if (word("null")) {
      v.kind = Json::null;
    } else {
      std::size_t used = 0;
      try {
        v.num = std::stod(s_.substr(i_, 40), &used);
      } catch (...) {
        fail("bad value");
      }
      i_ += used;
      v.kind = Json::number;
    }
    return v;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

Json parse_json(const std::string& s) { return JsonParser(s).parse(); }

std::string g4(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// The line of `text` whose label (first word after the indent) is `label`.
std::string line_of(const std::string& text, const std::string& label) {
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.rfind("  " + label + " ", 0) == 0) return l;
  return {};
}

bool is_png(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f && std::string(sig, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// What the test computes itself from RunData, with no libanalysis call.
struct Independent {
  double t_reached = 0, transient = 0;
  std::size_t bins = 0;  // whole flux bins of 10 from the transient on
  double flux_t1 = 0;
  std::size_t down = 0, up = 0;
  double mean_E = 0, sd_E = 0;  // over t >= transient
  double mean_E1 = 0;
  std::size_t E_samples = 0, snapshots_after = 0;
};

Independent independent(const granflow::sim::RunData& d, double split = INFINITY) {
  Independent x;
  x.t_reached = d.energy_time.back();
  x.transient = std::min(300.0, x.t_reached / 4.0);
  const auto whole = static_cast<std::size_t>(std::floor(x.t_reached / 10.0 + 1e-9));
  const auto first = static_cast<std::size_t>(std::ceil(x.transient / 10.0 - 1e-9));
  x.bins = whole - first;
  x.flux_t1 = 10.0 * static_cast<double>(whole);
  for (std::size_t i = 0; i < d.crossing_time.size(); ++i) {
    const double t = d.crossing_time[i];
    if (t < 10.0 * static_cast<double>(first) || t >= x.flux_t1) continue;
    (d.crossing_direction[i] > 0 ? x.down : x.up) += 1;
  }
  const std::size_t k = d.tracked.size();
  const std::size_t col = static_cast<std::size_t>(std::find(d.tracked.begin(), d.tracked.end(), 1) - d.tracked.begin());
  double s = 0, s1 = 0;
  for (std::size_t i = 0; i < d.energy_time.size(); ++i)
    if (d.energy_time[i] >= x.transient && d.energy_time[i] < split) {
      s += d.mean_E[i];
      s1 += d.E_tracked[i * k + col];
      ++x.E_samples;
    }
  x.mean_E = s / static_cast<double>(x.E_samples);
  x.mean_E1 = s1 / static_cast<double>(x.E_samples);
  double ss = 0;
  for (std::size_t i = 0; i < d.energy_time.size(); ++i)
    if (d.energy_time[i] >= x.transient && d.energy_time[i] < split) ss += std::pow(d.mean_E[i] - x.mean_E, 2);
  x.sd_E = std::sqrt(ss / static_cast<double>(x.E_samples - 1));
  for (double t : d.snapshot_time) x.snapshots_after += t >= x.transient;
  return x;
}

// The flow state and the text a trend verdict leads to (analyze.cpp, text.cpp).
std::string state_of(granflow::analysis::Trend v) {
  using granflow::analysis::Trend;
  return v == Trend::stationary ? "uniform" : v == Trend::undecided ? "undecided" : "transient";
}
std::string plateau_prefix(granflow::analysis::Trend v) {
  using granflow::analysis::Trend;
  return v == Trend::stationary ? "plateau "
         : v == Trend::undecided ? "undecided (no plateau verdict): mean "
         : v == Trend::rising    ? "transient (still rising): mean "
                                 : "transient (still falling): mean ";
}

class AnalyzeRun : public ::testing::Test {
 protected:
  static inline std::string dir, run, short_run;
  static void SetUpTestSuite() {
    dir = granflow::test::temp_dir("analyze");
    run = dir + "/rho1.h5";
    short_run = dir + "/short.h5";
    // The default scene (L = 20.04) at rho = 1: uniform flow, mean E of order 10.
    const auto a = cli("run --set scene.rho=1.0 --set scene.t_end=1000 --set output.snapshot_every=5 -o " + run);
    ASSERT_EQ(a.code, 0) << a.output;
    // Too short for a spectrum or an onset test, and no snapshots.
    const auto b = cli("run --set scene.t_end=60 --set output.snapshot_every=0 -o " + short_run);
    ASSERT_EQ(b.code, 0) << b.output;
  }
  static void TearDownTestSuite() {
    if (!std::getenv("GRANFLOW_KEEP_TEST_FILES")) fs::remove_all(dir);
  }
};

TEST_F(AnalyzeRun, SummaryAgreesWithRunDataFieldByField) {
  const auto d = granflow::sim::read_run_file(run);
  const rep::RunReport r = rep::analyze_run(rep::read_run(run));
  const rep::RunSummary& s = r.summary;
  const double split = s.onset.available && !s.onset.censored ? s.onset.t_onset : INFINITY;
  const Independent x = independent(d, split);

  EXPECT_EQ(s.scene.n, d.n);
  EXPECT_EQ(s.scene.n, 20);
  EXPECT_DOUBLE_EQ(s.scene.L, d.L);
  EXPECT_DOUBLE_EQ(s.scene.rho, static_cast<double>(d.n) / d.L);
  EXPECT_DOUBLE_EQ(s.scene.sin_theta, 0.45);
  EXPECT_DOUBLE_EQ(s.scene.t_reached, 1000.0);
  EXPECT_DOUBLE_EQ(s.scene.t_end, 1000.0);
  EXPECT_TRUE(s.scene.completed);
  EXPECT_DOUBLE_EQ(s.transient, 250.0);

  // mean E of order 10 at rho = 1 on this slope, below 500 and not growing:
  // uniform once the trend test of mean E from the transient says
  // stationary, undecided when it cannot tell, transient when it rises.
  ASSERT_TRUE(s.flow.available);
  const auto trend = granflow::analysis::window_trend(d.energy_time, d.mean_E, 250.0, INFINITY);
  EXPECT_EQ(s.energy.before.trend.verdict, trend.verdict);
  if (std::isnan(trend.slope)) EXPECT_TRUE(std::isnan(s.energy.before.trend.slope));  // too few blocks for both
  else EXPECT_EQ(s.energy.before.trend.slope, trend.slope);
  const auto state_trend = granflow::analysis::window_trend(d.energy_time, d.mean_E, 250.0, INFINITY,
                                                            granflow::analysis::class_trend_options());
  EXPECT_EQ(s.flow.state, state_of(state_trend.verdict)) << s.flow.why;
  EXPECT_DOUBLE_EQ(s.flow.final_mean_E, d.mean_E.back());
  EXPECT_DOUBLE_EQ(s.flow.max_mean_E, *std::max_element(d.mean_E.begin(), d.mean_E.end()));

  // Crossings counted here, in the whole bins from the transient on.
  ASSERT_TRUE(s.flux.available);
  EXPECT_EQ(s.flux.bins, x.bins);
  EXPECT_DOUBLE_EQ(s.flux.t_begin, 250.0);
  EXPECT_DOUBLE_EQ(s.flux.t_end, x.flux_t1);
  EXPECT_EQ(s.flux.down, x.down);
  EXPECT_EQ(s.flux.up, x.up);
  EXPECT_GT(x.down, 1000u);  // about 3 crossings per unit time at rho = 1
  EXPECT_NEAR(s.flux.mean_Phi, (static_cast<double>(x.down) - static_cast<double>(x.up)) / static_cast<double>(x.bins), 1e-12);

  // 75 bins: enough for the spectrum and the onset test.
  ASSERT_TRUE(s.clustering.available) << s.clustering.missing;
  EXPECT_GE(s.clustering.p_red, 0.0);
  EXPECT_LE(s.clustering.p_red, 1.0);
  EXPECT_EQ(s.clustering.flux_line, s.clustering.p_red <= 0.01);
  // "clustered" is the class verdict; the fig. 2 box at rho = 1 is not one
  // (20 disks lapping a box of 20 d, the demo case).
  ASSERT_TRUE(s.flow_class.available) << s.flow_class.missing;
  EXPECT_EQ(s.clustering.clustered, s.flow_class.verdict == "cluster");
  EXPECT_NE(s.flow_class.verdict, "cluster");
  // The disks' mean velocity is the net crossings per disk and time, times L.
  EXPECT_NEAR(s.flow_class.mean_velocity,
              (static_cast<double>(x.down) - static_cast<double>(x.up)) * d.L / (static_cast<double>(d.n) * (static_cast<double>(x.bins) * 10.0)),
              0.02 * s.flow_class.mean_velocity);
  EXPECT_DOUBLE_EQ(s.clustering.v_c, d.L / s.clustering.period);
  ASSERT_TRUE(s.onset.available) << s.onset.missing;
  EXPECT_DOUBLE_EQ(s.onset.reference_begin, 250.0);
  EXPECT_DOUBLE_EQ(s.onset.reference_end, 250.0 + 750.0 / 4.0);

  // Plateau of mean E and E_1 over the same samples.
  ASSERT_TRUE(s.energy.before.available);
  EXPECT_EQ(s.energy.before.stats.n, x.E_samples);
  EXPECT_NEAR(s.energy.before.stats.mean, x.mean_E, 1e-12 * x.mean_E);
  EXPECT_NEAR(s.energy.before.stats.stddev, x.sd_E, 1e-9 * x.sd_E);
  EXPECT_GT(s.energy.before.stats.standard_error, 0.0);
  EXPECT_EQ(s.energy.tracked, 1);
  EXPECT_NEAR(s.energy.tracked_before.stats.mean, x.mean_E1, 1e-12 * x.mean_E1);

  // Snapshots every 5 from the transient (or the onset) on.
  const double t_from = s.onset.censored ? x.transient : s.onset.t_onset;
  std::size_t after = 0;
  for (double t : d.snapshot_time) after += t >= t_from;
  EXPECT_EQ(s.cluster.snapshots, after);
  EXPECT_EQ(after, (s.onset.censored ? x.snapshots_after : after));
  EXPECT_GE(after, 140u);
  // The space-time diagram gets every frame (201 < 400).
  EXPECT_EQ(r.series.density_time.size(), d.snapshot_time.size());
  EXPECT_EQ(r.series.density.size(), d.snapshot_time.size() * r.series.density_bins);
}

TEST_F(AnalyzeRun, TextSummaryShowsTheIndependentValues) {
  const auto d = granflow::sim::read_run_file(run);
  const Independent x = independent(d);
  const auto out = cli("analyze " + run);
  ASSERT_EQ(out.code, 0) << out.output;
  const std::string& t = out.output;
  EXPECT_NE(t.find("== default (" + run + ")"), std::string::npos) << t;
  EXPECT_NE(line_of(t, "scene").find("n = 20, L = 20.04, rho = " + g4(20.0 / d.L) +
                                     ", sin theta = 0.45; t = 1000 of 1000, completed"),
            std::string::npos)
      << t;
  const auto trend = granflow::analysis::window_trend(d.energy_time, d.mean_E, 250.0, INFINITY);
  const auto state_trend = granflow::analysis::window_trend(d.energy_time, d.mean_E, 250.0, INFINITY,
                                                            granflow::analysis::class_trend_options());
  EXPECT_EQ(line_of(t, "flow").rfind("  flow        " + state_of(state_trend.verdict) + ": ", 0), 0u) << t;
  EXPECT_NE(line_of(t, "flux").find("; " + std::to_string(x.down) + " down, " + std::to_string(x.up) +
                                    " up in t = 250 .. 1000"),
            std::string::npos)
      << t;
  EXPECT_NE(line_of(t, "flux").find("mean Phi " + g4((static_cast<double>(x.down) - static_cast<double>(x.up)) / 75.0)),
            std::string::npos)
      << t;
  // No onset in 1000 time units at L = 20: one plateau over t >= 250.
  EXPECT_NE(line_of(t, "onset").find("stayed uniform to the end (censored at t = 1000)"), std::string::npos) << t;
  EXPECT_NE(line_of(t, "mean").find(plateau_prefix(trend.verdict) + g4(x.mean_E) + " +- "), std::string::npos) << t;
  EXPECT_NE(line_of(t, "E_1").find(g4(x.mean_E1) + " +- "), std::string::npos) << t;
  EXPECT_NE(line_of(t, "clustered").find("(flux from t = 250, 75 bins;"), std::string::npos) << t;
}

TEST_F(AnalyzeRun, JsonParsesAndAgreesWithTextAndRunData) {
  const auto d = granflow::sim::read_run_file(run);
  const Independent x = independent(d);
  const auto js = cli("analyze --json " + run);
  ASSERT_EQ(js.code, 0) << js.output;
  const Json j = parse_json(js.output);
  ASSERT_EQ(j["runs"].items.size(), 1u);
  EXPECT_FALSE(j.has("ensemble"));  // one run: no ensemble
  const Json& r = j["runs"][0];
  EXPECT_EQ(r["path"].str, run);
  EXPECT_EQ(r["scene"]["n"].num, 20.0);
  EXPECT_EQ(r["scene"]["L"].num, d.L);  // full precision: the same double
  EXPECT_EQ(r["scene"]["completed"].b, true);
  EXPECT_EQ(r["flow"]["state"].str,
            state_of(granflow::analysis::window_trend(d.energy_time, d.mean_E, 250.0, INFINITY,
                                                      granflow::analysis::class_trend_options())
                         .verdict));
  EXPECT_EQ(r["flow"]["final_mean_E"].num, d.mean_E.back());
  EXPECT_EQ(r["flux"]["down"].num, static_cast<double>(x.down));
  EXPECT_EQ(r["flux"]["up"].num, static_cast<double>(x.up));
  EXPECT_NEAR(r["energy"]["mean_E_before"]["mean"].num, x.mean_E, 1e-12 * x.mean_E);
  EXPECT_EQ(r["energy"]["mean_E_before"]["t_end"].kind, Json::null);  // to the end of the run
  // Missing parts: available false, a reason, and null numbers.
  EXPECT_EQ(r["energy"]["mean_E_after"]["available"].b, false);
  EXPECT_EQ(r["energy"]["mean_E_after"]["mean"].kind, Json::null);
  EXPECT_EQ(r["onset"]["censored"].b, true);
  EXPECT_EQ(r["onset"]["t_onset"].kind, Json::null);

  // The same numbers as the text, to the text's 4 digits.
  const auto text = cli("analyze " + run);
  ASSERT_EQ(text.code, 0);
  EXPECT_NE(line_of(text.output, "flux").find("mean Phi " + g4(r["flux"]["mean_Phi"].num) + ", sd " +
                                              g4(r["flux"]["sd_Phi"].num)),
            std::string::npos)
      << text.output;
  EXPECT_NE(line_of(text.output, "period").find("T = " + g4(r["clustering"]["period"].num) + ", v_c = L/T = " +
                                                g4(r["clustering"]["v_c"].num)),
            std::string::npos)
      << text.output;
  EXPECT_NE(line_of(text.output, "mean").find(g4(r["energy"]["mean_E_before"]["mean"].num) + " +- "),
            std::string::npos);
  EXPECT_EQ(r["energy"]["mean_E_before"]["stationary"].b,
            r["energy"]["mean_E_before"]["trend"]["verdict"].str == "stationary");
  EXPECT_EQ(r["clustering"]["clustered"].b, text.output.find("clustered   yes") != std::string::npos);
}

TEST_F(AnalyzeRun, SeveralRunsGiveAnEnsembleWithCensoredSurvival) {
  const auto js = cli("analyze --json " + run + " " + short_run);
  ASSERT_EQ(js.code, 0) << js.output;
  const Json j = parse_json(js.output);
  ASSERT_EQ(j["runs"].items.size(), 2u);
  const Json& e = j["ensemble"];
  EXPECT_EQ(e["runs"].num, 2.0);
  // The short run has no onset test: left out, with its reason.
  ASSERT_EQ(e["excluded"].items.size(), 1u);
  EXPECT_EQ(e["excluded"][0].str.rfind(short_run + ": series too short", 0), 0u) << e["excluded"][0].str;
  ASSERT_EQ(e["lifetimes"].items.size(), 1u);
  EXPECT_EQ(e["paths"][0].str, run);
  // Uniform to the end: censored at t = 1000; nothing has ended, so the
  // median is not reached and the exponential mean has only a lower bound.
  EXPECT_EQ(e["observed"][0].num, 0.0);
  EXPECT_EQ(e["lifetimes"][0].num, 1000.0);
  EXPECT_EQ(e["median_lifetime"]["median"].kind, Json::null);
  EXPECT_EQ(e["exponential"]["events"].num, 0.0);
  EXPECT_EQ(e["exponential"]["mean"].kind, Json::null);
  // Cox's lower bound with D = 0: 2T / chi^2_2(0.975) = 2000 / 7.3778.
  EXPECT_NEAR(e["exponential"]["lower"].num, 2000.0 / 7.377758908227871, 1e-6);
  const auto text = cli("analyze " + run + " " + short_run);
  EXPECT_NE(text.output.find("== ensemble of 2 runs: "), std::string::npos) << text.output;
  EXPECT_NE(text.output.find(" 0 accelerated, 0 static"), std::string::npos) << text.output;
}

TEST_F(AnalyzeRun, ShortRunWithoutSnapshotsGetsASummaryWithMissingParts) {
  const auto out = cli("analyze " + short_run);
  ASSERT_EQ(out.code, 0) << out.output;
  const std::string& t = out.output;
  EXPECT_EQ(line_of(t, "cluster"), "  cluster     [missing: no snapshots in the file]") << t;
  EXPECT_EQ(line_of(t, "speed"), "  speed       [missing: no snapshots in the file]") << t;
  EXPECT_EQ(line_of(t, "clustered"), "  clustered   [missing: series too short: 4 flux bins after the transient, need 32]")
      << t;
  EXPECT_NE(line_of(t, "onset").find("[missing: series too short for the onset test"), std::string::npos) << t;
  // What can be said still is: 60 time units, the transient at 15.
  EXPECT_NE(line_of(t, "scene").find("t = 60 of 60, completed"), std::string::npos) << t;
  EXPECT_NE(line_of(t, "mean").find("(t = 15 .. end)"), std::string::npos) << t;
  const Json j = parse_json(cli("analyze --json " + short_run).output);
  EXPECT_EQ(j["runs"][0]["cluster"]["available"].b, false);
  EXPECT_EQ(j["runs"][0]["cluster"]["missing"].str, "no snapshots in the file");
  EXPECT_EQ(j["runs"][0]["clustering"]["p_red"].kind, Json::null);
}

TEST_F(AnalyzeRun, PlotsWritesEveryFigureAndNeverOverwritesWithoutForce) {
  const std::string plots = dir + "/plots";
  const auto out = cli("analyze " + run + " " + short_run + " --plots " + plots);
  ASSERT_EQ(out.code, 0) << out.output;
  for (const char* fig : {"rho1_mean_E", "rho1_flux", "rho1_E1", "rho1_spectrum", "rho1_spacetime", "rho1_crossings",
                          "rho1_kw", "rho1_sigma", "short_mean_E",
                          "short_flux", "short_E1", "survival"}) {
    const fs::path png = fs::path(plots) / (std::string(fig) + ".png");
    const fs::path svg = fs::path(plots) / (std::string(fig) + ".svg");
    ASSERT_TRUE(fs::exists(png)) << png << "\n" << out.output;
    EXPECT_GT(fs::file_size(png), 1000u) << png;
    EXPECT_TRUE(is_png(png)) << png;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    EXPECT_NE(slurp(svg).find("<svg"), std::string::npos) << svg;
  }
  // The short run has no spectrum and no snapshots: those are skipped, said so.
  EXPECT_FALSE(fs::exists(fs::path(plots) / "short_spectrum.png"));
  EXPECT_FALSE(fs::exists(fs::path(plots) / "short_spacetime.png"));
  EXPECT_NE(out.output.find("skipped short_spacetime: no snapshots in the file"), std::string::npos) << out.output;
  // The spectrum figure marks the tested line.
  EXPECT_NE(slurp(fs::path(plots) / "rho1.gp").find("tested line: T = "), std::string::npos);

  const auto before = fs::last_write_time(fs::path(plots) / "rho1_flux.png");
  const auto again = cli("analyze " + run + " --plots " + plots);
  EXPECT_EQ(again.code, 2);
  EXPECT_EQ(again.output, "granflow analyze: error: --plots: '" + plots +
                              "' already holds rho1_mean_E.png, rho1_mean_E.svg, rho1_mean_E.dat, rho1_flux.png, "
                              "rho1_flux.svg, rho1_flux.dat, ... (26 in all); granflow never overwrites plot files "
                              "unless asked (--force)\n");
  EXPECT_EQ(fs::last_write_time(fs::path(plots) / "rho1_flux.png"), before);
  const auto forced = cli("analyze " + run + " --plots " + plots + " --force");
  EXPECT_EQ(forced.code, 0) << forced.output;
}

TEST_F(AnalyzeRun, MissingGnuplotIsAClearErrorBeforeAnyWork) {
  const std::string plots = dir + "/plots-nognuplot";
  const std::string cmd = "GRANFLOW_GNUPLOT=/nonexistent/gnuplot " + std::string(GRANFLOW_BIN) + " analyze " + run +
                          " --plots " + plots + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string said;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) said += buf;
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_EQ(said, "granflow analyze: error: cannot make plots: gnuplot not found (looked for '/nonexistent/gnuplot'); "
                  "install it (Debian: apt-get install gnuplot-nox), set GRANFLOW_GNUPLOT, or leave out --plots\n");
  EXPECT_EQ(said.find("== default"), std::string::npos);  // failed before printing a summary
}

TEST_F(AnalyzeRun, BadAndTruncatedFilesExit2WithTheReadersMessage) {
  const std::string text_file = dir + "/not_a_run.h5";
  std::ofstream(text_file) << "this is not HDF5\n";
  auto r = cli("analyze " + text_file);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow analyze: error: '" + text_file + "' is not an HDF5 file, or it is truncated or unreadable\n");

  const std::string truncated = dir + "/truncated.h5";
  fs::copy_file(run, truncated, fs::copy_options::overwrite_existing);
  fs::resize_file(truncated, fs::file_size(run) / 3);
  r = cli("analyze " + truncated);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow analyze: error: cannot open '" + truncated + "' (truncated or damaged HDF5 file)\n");

  // HDF5, but not a granflow run file.
  const std::string foreign = dir + "/foreign.h5";
  { granflow::sim::h5::Handle f = granflow::sim::h5::create_file(foreign); }
  r = cli("analyze " + foreign);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow analyze: error: '" + foreign + "': not a granflow run file (no format_version attribute)\n");

  // One bad file among good ones stops the command, naming it.
  r = cli("analyze " + run + " " + text_file + " --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("'" + text_file + "' is not an HDF5 file"), std::string::npos);
  EXPECT_EQ(r.output.find("\"runs\""), std::string::npos);  // nothing half-printed

  EXPECT_THROW((void)rep::read_run(text_file), granflow::sim::InputError);
  r = cli("analyze " + run + " --dt-flux -1");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow analyze: error: --dt-flux must be a positive number\n");
}

// The one JSON writer (libanalysis/present), as the report uses it.
TEST(JsonWriter, NumbersRoundTripAndNonFiniteIsNull) {
  granflow::present::JsonWriter w(0);
  const double third = 1.0 / 3.0;
  w.begin_object().field("a", third).field("b", std::nan("")).field("c", INFINITY).field("s", "q\"\\\n");
  w.key("v").begin_array().value(std::int64_t{-3}).value(true).null().end_array().end_object();
  EXPECT_EQ(w.str(), "{\"a\":0.3333333333333333,\"b\":null,\"c\":null,\"s\":\"q\\\"\\\\\\n\",\"v\":[-3,true,null]}");
  const Json j = parse_json(w.str());
  EXPECT_EQ(j["a"].num, third);  // bit for bit
  EXPECT_EQ(j["s"].str, "q\"\\\n");
}

}  // namespace
