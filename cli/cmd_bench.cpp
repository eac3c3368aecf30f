// granflow bench: what each effect costs, in moving-particle-steps per second.
#include <boost/program_options.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "libsim/core/version.hpp"
#include "libsim/run/run.hpp"
#include "libsim/run/throughput.hpp"
#include "libsim/scene/scene.hpp"

namespace po = boost::program_options;

namespace granflow::cli {

namespace {

struct BenchScene {
  const char* name;
  const char* what;
  std::vector<std::string> sets;  // overrides of the built-in default scene
};

// fig4 is the paper's big scene (L = 1002, n = 1000, gear3, dt 1e-4, all
// effects); the others take one effect away at a time so the table shows what
// each costs.
const std::vector<BenchScene>& bench_scenes() {
  static const std::vector<BenchScene> s{
      {"fig4", "L 1002, n 1000, all effects", {"scene.n_s=1000", "scene.n=1000"}},
      {"fig4_no_spin", "as fig4, spin off", {"scene.n_s=1000", "scene.n=1000", "effects.spin=off"}},
      {"frictionless", "as fig4, friction (and so spin) off", {"scene.n_s=1000", "scene.n=1000", "effects.friction=off"}},
      {"fig4_verlet", "as fig4, velocity Verlet", {"scene.n_s=1000", "scene.n=1000", "model.integrator=verlet"}},
      {"no_pairs", "as fig4, pair contacts off (base only)", {"scene.n_s=1000", "scene.n=1000", "effects.pairs=off"}},
      {"single_particle", "n 1 on L 20.04, sin theta 0.125", {"scene.n=1", "scene.sin_theta=0.125", "initial.u0=1"}},
  };
  return s;
}

// A bench scene's keys: its own, its name (if given), then the user's --set
// keys, which override the scene's own (a stored state to start from is set after).
std::vector<std::string> bench_keys(std::vector<std::string> own, const char* name,
                                    const std::vector<std::string>& user_sets) {
  if (name) own.push_back(std::string("scene.name=") + name);
  own.insert(own.end(), user_sets.begin(), user_sets.end());
  return own;
}

// The user's --set keys, as the tables' headings name them.
std::string sets_note(const std::vector<std::string>& sets) {
  std::string s;
  for (const auto& k : sets) s += (s.empty() ? "; with --set " : ", ") + k;
  return s;
}

// The state after a warm-up of warmup_time, which steps every disk whatever
// the default mode or the user's keys: the flows are chaotic, so a warm-up
// with jumps reaches another configuration at the same time (as valid, but
// with other contacts), and every version's windows would start from a
// different one.
// Stepped, the windows start where they always have (fig4 at t = 20: 0.0352
// contacts per disk-step; from a warm-up with jumps 0.0329, and 10% higher rates).
sim::State warmed_up(sim::Scene s, double warmup_time) {
  s.free_flight = sim::FreeFlightMode::step;
  sim::Run warm(s);
  warm.advance(std::llround(warmup_time / s.dt));
  return warm.state();
}

// A user's scene file (--scene): its own keys, then the --set keys. It is
// timed after a stepped warm-up of --warmup from its own start (initial.from
// included), in windows of --steps; a scene of fewer than 10 disks steps so
// fast that its windows are 100 times longer, as the built-in lone disk's.
struct UserScene {
  std::string path;
  sim::Scene scene;
  long long steps;
};
std::vector<UserScene> user_scenes(const std::vector<std::string>& paths, const std::vector<std::string>& user_sets,
                                   long long steps) {
  std::vector<UserScene> out;
  for (const auto& path : paths) {
    sim::Scene scene = sim::load_scene(path, user_sets);
    for (const auto& u : out)
      if (u.scene.name == scene.name)
        throw sim::InputError("--scene: '" + u.path + "' and '" + path + "' are both named '" + scene.name +
                              "' (scene.name); the bench's rows are keyed by it");
    const long long window = scene.n < 10 ? steps * 100 : steps;
    out.push_back({path, std::move(scene), window});
  }
  return out;
}

// Whether a built-in scene is benched: named by --only, or every one when
// neither --only nor --scene is given (--scene alone benches the user's only).
bool benched(const char* name, const std::vector<std::string>& only, bool user_scenes) {
  return only.empty() ? !user_scenes : std::find(only.begin(), only.end(), name) != only.end();
}

// The free-flight table: each scene stepped and with jumps from one
// configuration (its own warm-up), windows interleaved.
struct FlightScene {
  const char* name;
  const char* what;
  std::vector<std::string> sets;
  double warmup;     // simulated time before timing
  long long steps;   // per window
  const char* state = nullptr;  // a stored state in datasets/states/ to start from (initial.from)
};

// datasets/states/NAME in the source tree the binary was built from, else in an install.
std::string stored_state(const char* name) {
  for (const std::string dir : {GRANFLOW_STATES_SOURCE, GRANFLOW_STATES_INSTALLED}) {
    const std::string path = dir + "/" + name;
    if (std::ifstream(path).good()) return path;
  }
  return {};
}
const std::vector<FlightScene>& flight_scenes() {
  static const std::vector<FlightScene> s{
      {"fig2_rho1", "the default scene: fig. 2 at rho = 1, n 20 (uniform flow)", {}, 200.0, 200000},
      {"fig4_warmup", "L 1002, n 1000, all effects, from t = 20", {"scene.n_s=1000", "scene.n=1000"}, 20.0, 20000},
      {"fig4_cluster", "fig4.ini at t = 2600: one cluster (datasets/states/fig4_clustered.h5), from 1 on",
       {"scene.n_s=1000", "scene.n=1000", "scene.sin_theta=0.45"}, 1.0, 20000, "fig4_clustered.h5"},
      {"regime_B", "n 1, sin theta 0.125, u0 1: rolling with hops", {"scene.n=1", "scene.sin_theta=0.125", "initial.u0=1"},
       20.0, 2000000},
      {"regime_C", "n 1, sin theta 0.3, u0 3: accelerating", {"scene.n=1", "scene.sin_theta=0.3", "initial.u0=3"}, 20.0,
       2000000},
      {"dense_flow", "n 25 on L 20.04, sin theta 0.35: the phase diagram's dense uniform flow (rho 1.25)",
       {"scene.n=25", "scene.sin_theta=0.35"}, 300.0, 200000},
      {"dense_pile", "n 25 at rho 5 on L 5.01, sin theta 0: all in contact",
       {"scene.n_s=5", "scene.rho=5", "scene.alpha=10", "scene.sin_theta=0"}, 40.0, 200000},
  };
  return s;
}

int bench_free_flight(int repeats, const std::vector<std::string>& only, const std::vector<std::string>& user_sets,
                      const std::vector<UserScene>& users, double warmup, bool json) {
  std::vector<std::pair<sim::Throughput, sim::Throughput>> rows;
  for (const auto& b : flight_scenes()) {
    if (!benched(b.name, only, !users.empty())) continue;
    std::vector<std::string> sets = bench_keys(b.sets, b.name, user_sets);
    if (b.state) {
      const std::string path = stored_state(b.state);
      if (path.empty()) {
        std::fprintf(stderr, "bench %s: skipped, datasets/states/%s not found\n", b.name, b.state);
        continue;
      }
      sets.push_back("initial.from=" + path);
    }
    const sim::Scene scene = sim::parse_scene_text("", b.name, sets);
    if (!json) std::fprintf(stderr, "bench %s ...\n", b.name);
    rows.push_back(sim::measure_step_and_jump(scene, warmed_up(scene, b.warmup), b.steps, repeats));
  }
  if (!only.empty() && rows.empty()) throw sim::InputError("--only: no such bench scene");
  for (const auto& u : users) {
    if (!json) std::fprintf(stderr, "bench %s (%s) ...\n", u.scene.name.c_str(), u.path.c_str());
    rows.push_back(sim::measure_step_and_jump(u.scene, warmed_up(u.scene, warmup), u.steps, repeats));
  }
  if (json) {
    std::printf("{\n");
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const auto& [a, b] = rows[r];
      std::printf("  \"%s\": {\"n\": %lld, \"warmup_time\": %g, \"steps_per_repeat\": %lld, "
                  "\"step_cpu_rate\": %.6g, \"jump_cpu_rate\": %.6g, \"speedup_cpu\": %.4g, "
                  "\"stepped_share\": %.4g, \"contact_share\": %.4g, \"events_per_time\": %.6g, "
                  "\"active_step_share\": %.4g, \"disks_per_active_step\": %.4g, "
                  "\"tries_per_time\": %.6g, \"tries_blocked_share\": %.4g, \"tries_short_share\": %.4g, "
                  "\"list_builds_per_time\": %.6g, \"list_moves_per_time\": %.6g, \"step_contacts_per_disk_step\": %.6g, "
                  "\"jump_contacts_per_disk_step\": %.6g, \"wakes_per_time\": {",
                  a.scene.c_str(), static_cast<long long>(a.n), a.warmup_time,
                  static_cast<long long>(a.steps_per_repeat), a.cpu_median(), b.cpu_median(),
                  b.cpu_median() / a.cpu_median(), b.stepped_share, b.contact_share, b.events_per_time,
                  b.active_step_share, b.disks_per_active_step, b.tries_per_time, b.tries_blocked_share,
                  b.tries_short_share, b.list_builds_per_time, b.list_moves_per_time, a.contacts_per_disk_step, b.contacts_per_disk_step);
      for (std::size_t c = 0; c < b.wakes_by_per_time.size(); ++c)
        std::printf("%s\"%s\": %.6g", c ? ", " : "", sim::kWakeCauseNames[c], b.wakes_by_per_time[c]);
      std::printf("}}%s\n", r + 1 < rows.size() ? "," : "");
    }
    std::printf("}\n");
    return 0;
  }
  std::printf("granflow %s (%s), one core, median of %d interleaved windows per mode%s\n\n", kVersion, kGitCommit,
              repeats, sets_note(user_sets).c_str());
  std::printf("%-12s %5s %8s %12s %12s %8s %9s %9s %11s %9s %9s\n", "scene", "n", "from t", "step mps/s",
              "jump mps/s", "jump/step", "stepped", "contact", "events/t", "c/ds step", "c/ds jump");
  for (const auto& [a, b] : rows)
    std::printf("%-12s %5lld %8g %12.3e %12.3e %8.2f %8.2f%% %8.2f%% %11.4g %9.4f %9.4f\n", a.scene.c_str(),
                static_cast<long long>(a.n), a.warmup_time, a.cpu_median(), b.cpu_median(),
                b.cpu_median() / a.cpu_median(), 100.0 * b.stepped_share, 100.0 * b.contact_share, b.events_per_time,
                a.contacts_per_disk_step, b.contacts_per_disk_step);
  std::printf("\nmps/s: moving-particle-steps (disks x steps) per second of the benchmark thread's CPU time.\n"
              "stepped: disk-steps integrated by stepping with jumps on; contact: of those, in contact\n"
              "(inside a dense window read on one step in %lld);\n"
              "events/t: disks freed or woken per unit of simulated time;\n"
              "c/ds: contacts (base and pairs) per disk-step in each mode's windows: the two modes' runs part\n"
              "ways (the flow is chaotic), and where these differ the windows differ in physics, not only in cost.\n",
              static_cast<long long>(sim::Run::kWindowContactEvery));
  // Where flights end: which bound wakes the disks, per unit of simulated time.
  std::printf("\nwakes per unit time, by what ended the flight; list builds: the schedule's rebuilds of the pair\n"
              "list; ref moves: disks at the list's reach whose reference alone moved (no rebuild)\n%-12s", "scene");
  for (const char* name : sim::kWakeCauseNames) std::printf(" %11s", name);
  std::printf(" %11s %11s\n", "list builds", "ref moves");
  for (const auto& [a, b] : rows) {
    std::printf("%-12s", b.scene.c_str());
    for (double w : b.wakes_by_per_time) std::printf(" %11.4g", w);
    std::printf(" %11.4g %11.4g\n", b.list_builds_per_time, b.list_moves_per_time);
  }
  // What a step's fixed cost is spread over, and what the tries to free cost.
  std::printf("\nactive steps: steps with a disk stepped (the clock jumps over the others); disks/step: disks\n"
              "stepped in each; tries/t: attempts to free a disk per unit time (each plans a flight), and the\n"
              "shares that failed: an active disk close by (blocked) or a flight under %lld steps (short)\n",
              static_cast<long long>(sim::FreeFlight::kMinHorizon));
  std::printf("%-12s %12s %10s %11s %9s %9s\n", "scene", "active steps", "disks/step", "tries/t", "blocked", "short");
  for (const auto& [a, b] : rows)
    std::printf("%-12s %11.2f%% %10.3g %11.4g %8.1f%% %8.1f%%\n", b.scene.c_str(), 100.0 * b.active_step_share,
                b.disks_per_active_step, b.tries_per_time, 100.0 * b.tries_blocked_share, 100.0 * b.tries_short_share);
  return 0;
}

}  // namespace

int cmd_bench(const std::vector<std::string>& args) {
  po::options_description opts("granflow bench [options]\n\nOptions");
  int repeats = 5;
  long long steps = 20000;
  double warmup = 20.0;
  std::vector<std::string> only, user_sets, scene_paths;
  opts.add_options()("help,h", "this help")("json", "print JSON: one object per scene, keyed by name")(
      "repeats", po::value(&repeats), "timed windows per scene (median reported; default 5)")(
      "steps", po::value(&steps), "steps per timed window (default 20000)")(
      "warmup", po::value(&warmup), "simulated time before timing starts (default 20)")(
      "only", po::value(&only)->composing(), "bench only these scenes (repeatable)")(
      "set", po::value(&user_sets)->composing(),
      "a scene key for every bench scene, after the scene's own: section.key=value (repeatable), "
      "e.g. --only dense_flow --set scene.sin_theta=0.4 for another point of the phase diagram")(
      "free-flight", "the free-flight table: each scene stepped and with jumps (numerics.free_flight), "
                     "interleaved, with the share of disk-steps stepped and in contact")(
      "scene", po::value(&scene_paths)->composing(),
      "bench this scene file too (repeatable; the built-in scenes then only if named by --only): "
      "with --free-flight stepped and with jumps, else in its own mode; after a stepped warm-up of "
      "--warmup from its own start, windows of --steps (100 times longer for fewer than 10 disks)");
  const po::variables_map vm = parse_command_line(args, opts);
  if (vm.count("help")) {
    std::cout << opts << "\nScenes:\n";
    for (const auto& b : bench_scenes()) std::cout << "  " << b.name << ": " << b.what << "\n";
    std::cout << "\nScenes of --free-flight:\n";
    for (const auto& b : flight_scenes()) std::cout << "  " << b.name << ": " << b.what << "\n";
    return 0;
  }
  if (repeats < 1) throw sim::InputError("--repeats " + std::to_string(repeats) + ": must be at least 1");
  if (steps < 1) throw sim::InputError("--steps " + std::to_string(steps) + ": must be at least 1");
  if (!(warmup >= 0)) throw sim::InputError("--warmup " + std::to_string(warmup) + ": must be >= 0");
  const bool json = vm.count("json") > 0;
  const std::vector<UserScene> users = user_scenes(scene_paths, user_sets, steps);
  if (vm.count("free-flight")) return bench_free_flight(repeats, only, user_sets, users, warmup, json);

  // The fig4 variants are timed on one configuration: fig4 warmed up to
  // t = warmup, so the table shows what each effect costs on the same disks
  // (their flows would drift apart if each were warmed up on its own).
  std::vector<sim::Throughput> results;
  std::optional<sim::State> warm;
  for (const auto& b : bench_scenes()) {
    if (!benched(b.name, only, !users.empty())) continue;
    const sim::Scene scene = sim::parse_scene_text("", b.name, bench_keys(b.sets, b.name, user_sets));
    if (!json) std::fprintf(stderr, "bench %s ...\n", b.name);
    if (scene.n < 10) {  // a lone disk steps so fast that a window of `steps` is too short to time
      results.push_back(sim::measure_throughput_from(scene, warmed_up(scene, warmup), steps * 100, repeats));
      continue;
    }
    if (!warm) {
      // The warm-up under the user's keys too (stepped, as above).
      warm = warmed_up(sim::parse_scene_text("", "fig4", bench_keys(bench_scenes().front().sets, nullptr, user_sets)),
                       warmup);
    }
    results.push_back(sim::measure_throughput_from(scene, *warm, steps, repeats));
  }
  if (!only.empty() && results.empty()) throw sim::InputError("--only: no such bench scene");
  for (const auto& u : users) {
    if (!json) std::fprintf(stderr, "bench %s (%s) ...\n", u.scene.name.c_str(), u.path.c_str());
    results.push_back(sim::measure_throughput_from(u.scene, warmed_up(u.scene, warmup), u.steps, repeats));
  }
  const double ref = results.empty() ? 0.0 : results.front().median();
  if (json) {
    std::printf("{\n");
    for (std::size_t r = 0; r < results.size(); ++r) {
      const auto& t = results[r];
      std::printf("  \"%s\": {\"moving_particle_steps_per_s\": %.6g, \"moving_particle_steps_per_cpu_s\": %.6g, "
                  "\"n\": %lld, \"steps_per_repeat\": %lld, \"warmup_time\": %g, \"repeats\": [",
                  t.scene.c_str(), t.median(), t.cpu_median(), static_cast<long long>(t.n),
                  static_cast<long long>(t.steps_per_repeat), t.warmup_time);
      for (std::size_t k = 0; k < t.rates.size(); ++k) std::printf("%s%.6g", k ? ", " : "", t.rates[k]);
      std::printf("], \"free_flight\": \"%s\", \"composition\": \"%s\"}%s\n", t.free_flight.c_str(), t.composition.c_str(),
                  r + 1 < results.size() ? "," : "");
    }
    std::printf("}\n");
  } else {
    std::printf("granflow %s (%s), one core, median of %d windows after t = %g of warm-up%s\n\n", kVersion, kGitCommit,
                repeats, warmup, sets_note(user_sets).c_str());
    std::printf("%-16s %6s %14s %14s %10s %12s\n", "scene", "n", "mps/s (wall)", "mps/s (cpu)", "vs first", "free flight");
    for (const auto& t : results)
      std::printf("%-16s %6lld %14.3e %14.3e %10.2f %12s\n", t.scene.c_str(), static_cast<long long>(t.n), t.median(),
                  t.cpu_median(), ref > 0 ? t.median() / ref : 0.0, t.free_flight.c_str());
    std::printf("\nmps: moving-particle-steps (disks x steps). cpu: per second of CPU time of the benchmark thread,\n"
                "which other processes on a loaded machine do not take away.\n");
  }
  return 0;
}

}  // namespace granflow::cli
