#pragma once
// A scene is data: plain, validated values with the paper's defaults. One
// keyword table (keywords()) gives parsing, defaults, `--help` and the error
// messages; compose() in run/compose.cpp is the one place that turns its choices into types.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "libsim/base/rough_base.hpp"
#include "libsim/contact/coefficients.hpp"
#include "libsim/contact/normal.hpp"
#include "libsim/contact/tangential.hpp"

namespace granflow::sim {

// A scene's pick of one law of a contact::LawList, by its place in the list:
// a plain value here, a type only in compose() (List::visit).
template <class List>
struct LawChoice {
  std::size_t index;
  template <class L>
  static constexpr LawChoice of() {
    static_assert(List::template index_of<L>() < List::size, "not a law of this list");
    return {List::template index_of<L>()};
  }
  std::string_view name() const { return List::names[index]; }
  bool operator==(const LawChoice&) const = default;
};
using NormalModel = LawChoice<contact::NormalLaws>;
using TangentialModel = LawChoice<contact::TangentialLaws>;

enum class Layout { paper, list };
enum class FreeFlightMode { step, jump };

struct Effects {
  bool gravity = true;
  bool base = true;
  bool pairs = true;
  bool friction = true;
  bool spin = true;  // only with friction: without it nothing torques a disk
  bool spin_active() const { return spin && friction; }
};

struct Scene {
  // [scene]
  std::string name = "default";
  int n_s = 20;
  std::optional<std::int64_t> n_given;  // n or rho: one of them (or both, agreeing)
  std::optional<double> rho_given;
  static constexpr double kDefaultRho = 1.0;  // when neither n nor rho is given
  double sin_theta = 0.45;
  double alpha = 3.0;
  std::uint64_t seed = 1;
  double t_end = 100.0;
  double dt = 1e-4;
  // [model]
  contact::Coefficients coefficients;
  double epsilon = 0.001;
  NormalModel normal = NormalModel::of<contact::NormalPaper>();
  TangentialModel tangential = TangentialModel::of<contact::TangentialPaper>();
  std::string integrator = "gear3";
  // [effects]
  Effects effects;
  // [initial]
  Layout layout = Layout::paper;
  double u0 = 0.0, v0 = 0.0, omega0 = 0.0;        // paper layout: the same velocity for every disk
  std::vector<double> list_x, list_y, list_u, list_v, list_omega;  // list layout, one entry per disk
  std::string initial_from;  // a finished run file whose final state starts this scene (absolute path); empty: none
  // [output]
  double energy_every = 1.0;
  std::vector<std::int64_t> track{1};  // paper's particle numbers, 1-based
  std::optional<double> flux_x;        // default L/2
  double snapshot_every = 10.0;        // 0: none
  double checkpoint_every = 0.0;       // simulated time; 0: none
  double checkpoint_wall = 60.0;       // wall-clock seconds; 0: none
  double thermo_every = 0.0;           // interval in time of the thermo rows (observe/thermo.hpp); 0: none
  // [stop]
  double stop_mean_E_above = 0.0;  // 0: off. The phase diagram's "accelerated" (500)
  double stop_mean_E_below = 0.0;  // 0: off. Its "static" threshold
  double stop_below_after = 10.0;  // the "below" test starts here (every run starts at rest)
  // [numerics]
  // The pair list's skin: as given, or by the default rule (validate()): 1
  // where the box holds it (L >= 2 (d + 1)), else 0.3. A larger skin means
  // fewer rebuilds of the list for a dilute flow with jumps; the all-disk
  // pair pass reads only the pairs within d + 0.3 (ClosePairs), so a dense
  // flow does not pay for it.
  static constexpr double kDefaultSkin = 1.0, kSmallBoxSkin = 0.3;
  std::optional<double> skin_given;
  double skin = kDefaultSkin;  // resolved by validate()
  FreeFlightMode free_flight = FreeFlightMode::jump;

  // Derived.
  std::int64_t n = 20;  // resolved by validate()
  RoughBase base() const { return RoughBase{n_s, epsilon}; }
  double L() const { return base().length(); }
  double rho() const { return static_cast<double>(n) / L(); }
  double flux_plane() const { return flux_x ? *flux_x : 0.5 * L(); }
  std::int64_t total_steps() const;
  std::int64_t every_steps(double interval) const;  // an interval in time as a whole number of steps, >= 1
};

// One value of a choice key (model.normal, numerics.free_flight, ...) with its
// line of help.
struct ChoiceText {
  std::string_view name;
  std::string_view help;
};

// A key's default is the default Scene's value, read back by get: it is
// written once, in Scene (and contact::Coefficients) above.
struct Keyword {
  std::string_view section;
  std::string_view key;
  std::string_view doc;  // for a choice key, what comes before its values' list (often nothing)
  void (*set)(Scene&, std::string_view value, const std::string& where);
  std::string (*get)(const Scene&);
  std::vector<ChoiceText> (*choices)() = nullptr;  // a choice key's values, in the order help lists them
  std::string (*shown_default)() = nullptr;        // a default that is a rule, not the default scene's value
};

std::span<const Keyword> keywords();
const Keyword* find_keyword(std::string_view full_key);  // "section.key"
std::string keyword_default(const Keyword& k);  // as `granflow keys` shows it; "" for none
std::string keyword_doc(const Keyword& k);      // with a choice key's values, "a (help) | b (help)"

// Reads an INI file (empty path: the built-in default scene, fig2 at rho 1),
// then applies "section.key=value" overrides, then validates. Throws InputError
// naming the key and the value.
Scene load_scene(const std::string& path, std::span<const std::string> overrides = {});
Scene parse_scene_text(std::string_view ini_text, std::string_view origin, std::span<const std::string> overrides = {});
// The scene a run file or checkpoint records (its scene_text): the same,
// except that a text naming no numerics.free_flight is read as `step`, the
// only mode of the engines that wrote such files (the default is `jump`).
Scene parse_recorded_scene(std::string_view ini_text, std::string_view origin, std::span<const std::string> overrides = {});
void apply_override(Scene& s, std::string_view assignment);
void validate(Scene& s);

// Every key with its effective value, as INI text that load_scene reads back.
std::string scene_text(const Scene& s);
// Whether scene_text holds key k for this scene (rho is held as n; the list
// keys only for a list layout).
bool recorded(const Keyword& k, const Scene& s);
std::string keywords_help();

// The value's name in a scene file (what scene_text() writes).
std::string_view to_string(NormalModel m);
std::string_view to_string(TangentialModel m);
std::string_view to_string(FreeFlightMode m);
std::string_view to_string(Layout m);

}  // namespace granflow::sim
