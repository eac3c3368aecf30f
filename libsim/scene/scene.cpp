#include "libsim/scene/scene.hpp"

#include <boost/program_options.hpp>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "libsim/core/did_you_mean.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/io/regular_file.hpp"
#include "libsim/integrate/integrator.hpp"

namespace po = boost::program_options;

namespace granflow::sim {

namespace {

std::string_view trim(std::string_view v) {
  while (!v.empty() && (v.front() == ' ' || v.front() == '\t' || v.front() == '\r')) v.remove_prefix(1);
  while (!v.empty() && (v.back() == ' ' || v.back() == '\t' || v.back() == '\r')) v.remove_suffix(1);
  return v;
}

// Printable form of a bad value for an error message (binary garbage stays readable).
std::string shown(std::string_view v) {
  std::string out;
  for (unsigned char ch : v.substr(0, 60)) {
    if (ch >= 32 && ch < 127) {
      out += static_cast<char>(ch);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", ch);
      out += buf;
    }
  }
  if (v.size() > 60) out += "...";
  return "'" + out + "'";
}

[[noreturn]] void bad(const std::string& where, std::string_view value, const std::string& why) {
  throw InputError(where + " = " + shown(value) + ": " + why);
}

double parse_real(std::string_view raw, const std::string& where) {
  std::string_view v = trim(raw);
  if (!v.empty() && v.front() == '+') v.remove_prefix(1);
  double out = 0.0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (v.empty() || ec == std::errc::invalid_argument || end != v.data() + v.size()) bad(where, raw, "not a number");
  if (ec == std::errc::result_out_of_range) bad(where, raw, "out of the range of a double");
  if (!std::isfinite(out)) bad(where, raw, "must be finite");
  return out;
}

std::int64_t parse_int(std::string_view raw, const std::string& where) {
  std::string_view v = trim(raw);
  if (!v.empty() && v.front() == '+') v.remove_prefix(1);
  std::int64_t out = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (v.empty() || ec == std::errc::invalid_argument || end != v.data() + v.size())
    bad(where, raw, "not a whole number");
  if (ec == std::errc::result_out_of_range) bad(where, raw, "too large");
  return out;
}

bool parse_switch(std::string_view raw, const std::string& where) {
  const std::string_view v = trim(raw);
  if (v == "on" || v == "true" || v == "yes" || v == "1") return true;
  if (v == "off" || v == "false" || v == "no" || v == "0") return false;
  bad(where, raw, "must be on or off");
}

std::vector<double> parse_reals(std::string_view raw, const std::string& where) {
  std::vector<double> out;
  std::string_view v = trim(raw);
  if (v.empty()) return out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = v.find(',', start);
    out.push_back(parse_real(v.substr(start, comma == std::string_view::npos ? v.npos : comma - start), where));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string fmt(double x) { return format_number(x); }
std::string fmt(std::int64_t x) { return std::to_string(x); }
std::string fmt_switch(bool b) { return b ? "on" : "off"; }
std::string fmt_list(const std::vector<double>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k) s += ',';
    s += fmt(v[k]);
  }
  return s;
}

std::string integrator_names() {
  std::string s;
  for (const auto& e : integrators()) {
    if (!s.empty()) s += " | ";
    s += e.name;
  }
  return s;
}

// One row of a choice key's table: the value's name in scene files, its line
// of help, the value. Parsing, the stored text, the error message and the
// help all read the one table of each key.
template <class V>
struct Choice {
  std::string_view name;
  std::string_view help;
  V value;
};

// A law list's table, in the list's order (contact/law_list.hpp).
template <class List, std::size_t... I>
constexpr auto law_rows(std::index_sequence<I...>) {
  return std::array{Choice<LawChoice<List>>{List::names[I], List::helps[I], LawChoice<List>{I}}...};
}
template <class List>
constexpr auto law_rows() {
  return law_rows<List>(std::make_index_sequence<List::size>{});
}

constexpr auto kNormals = law_rows<contact::NormalLaws>();
constexpr auto kTangentials = law_rows<contact::TangentialLaws>();
constexpr std::array kLayouts{
    Choice<Layout>{"paper", "the paper's eqs. for x_i(0), y_i(0)", Layout::paper},
    Choice<Layout>{"list", "x, y, u, v, omega below", Layout::list},
};
constexpr std::array kFreeFlights{
    Choice<FreeFlightMode>{"jump",
                           "a disk that touches nothing is carried along its parabola in one jump, docs/performance.md",
                           FreeFlightMode::jump},
    Choice<FreeFlightMode>{"step", "every disk stepped every step", FreeFlightMode::step},
};

template <const auto& Rows>
auto parse_choice(std::string_view raw, const std::string& where) {
  const auto t = trim(raw);
  for (const auto& r : Rows)
    if (r.name == t) return r.value;
  std::string names;  // "a or b", "a, b or c"
  for (std::size_t k = 0; k < Rows.size(); ++k)
    names += (k == 0 ? "" : k + 1 == Rows.size() ? " or " : ", ") + std::string(Rows[k].name);
  bad(where, raw, "must be " + names);
}

template <const auto& Rows, class V>
std::string_view name_of(V value) {
  for (const auto& r : Rows)
    if (r.value == value) return r.name;
  return "?";  // not reached: each table is written with its enum (or made from its law list)
}

template <const auto& Rows>
std::vector<ChoiceText> texts_of() {
  std::vector<ChoiceText> out;
  for (const auto& r : Rows) out.push_back({r.name, r.help});
  return out;
}

#define GF_REAL(field) \
  [](Scene& s, std::string_view v, const std::string& w) { s.field = parse_real(v, w); }, \
      [](const Scene& s) { return fmt(s.field); }
#define GF_SWITCH(field) \
  [](Scene& s, std::string_view v, const std::string& w) { s.effects.field = parse_switch(v, w); }, \
      [](const Scene& s) { return fmt_switch(s.effects.field); }
#define GF_LIST(field) \
  [](Scene& s, std::string_view v, const std::string& w) { s.field = parse_reals(v, w); }, \
      [](const Scene& s) { return fmt_list(s.field); }
#define GF_CHOICE(field, rows) \
  "", [](Scene& s, std::string_view v, const std::string& w) { s.field = parse_choice<rows>(v, w); }, \
      [](const Scene& s) { return std::string(name_of<rows>(s.field)); }, &texts_of<rows>
// A default that is a rule of other keys (n and flux_x), shown as none.
#define GF_NO_DEFAULT nullptr, [] { return std::string(); }

// The one table of scene keywords. Defaults are the paper's (Table 1, the
// fig. 2 set-up at rho = 1), written in Scene; keyword_default() reads them back.
const Keyword kKeywords[] = {
    {"scene", "name", "a label for this scene, stored in the run file",
     [](Scene& s, std::string_view v, const std::string& w) {
       // scene_text() must read back: INI has no escape for a comment or a line break.
       for (unsigned char ch : trim(v))
         if (ch == '#' || (ch < 32 && ch != '\t') || ch == 127) bad(w, v, "a name cannot hold '#' or control characters");
       s.name = std::string(trim(v));
     },
     [](const Scene& s) { return s.name; }},
    {"scene", "n_s", "number of glued base disks; L = (1 + 2 epsilon) d n_s",
     [](Scene& s, std::string_view v, const std::string& w) {
       const std::int64_t k = parse_int(v, w);
       if (k < 1 || k > 100000000) bad(w, v, "must be between 1 and 1e8");
       s.n_s = static_cast<int>(k);
     },
     [](const Scene& s) { return fmt(std::int64_t{s.n_s}); }},
    {"scene", "n", "number of moving disks (give n or rho)",
     [](Scene& s, std::string_view v, const std::string& w) { s.n_given = parse_int(v, w); },
     [](const Scene& s) { return fmt(s.n); }, GF_NO_DEFAULT},
    {"scene", "rho", "density n / L (give n or rho); n = round(rho L)",
     [](Scene& s, std::string_view v, const std::string& w) { s.rho_given = parse_real(v, w); },
     [](const Scene& s) { return fmt(s.rho()); },  // the density the disks have: n / L
     nullptr, [] { return fmt(Scene::kDefaultRho); }},
    {"scene", "sin_theta", "sine of the slope angle; g = (sin theta, -cos theta)", GF_REAL(sin_theta)},
    {"scene", "alpha", "spread of initial heights: y_i(0) = (1 + 2 epsilon) d + alpha xi_i", GF_REAL(alpha)},
    {"scene", "seed", "seed of the initial condition (granflow's own generator)",
     [](Scene& s, std::string_view v, const std::string& w) {
       const std::int64_t k = parse_int(v, w);
       if (k < 0) bad(w, v, "must be a whole number >= 0");
       s.seed = static_cast<std::uint64_t>(k);
     },
     [](const Scene& s) { return std::to_string(s.seed); }},
    {"scene", "t_end", "simulated time to run", GF_REAL(t_end)},
    {"scene", "dt", "time step", GF_REAL(dt)},
    {"model", "k_n", "normal spring constant", GF_REAL(coefficients.k_n)},
    {"model", "k_t", "tangential spring constant", GF_REAL(coefficients.k_t)},
    {"model", "eta_n", "normal damping", GF_REAL(coefficients.eta_n)},
    {"model", "eta_t", "tangential damping", GF_REAL(coefficients.eta_t)},
    {"model", "mu", "Coulomb friction coefficient", GF_REAL(coefficients.mu)},
    {"model", "epsilon", "half gap of the base: glued disks 2 epsilon d apart", GF_REAL(epsilon)},
    {"model", "normal", GF_CHOICE(normal, kNormals)},
    {"model", "tangential", GF_CHOICE(tangential, kTangentials)},
    {"model", "integrator", "time integrator (see `granflow integrators`)",
     [](Scene& s, std::string_view v, const std::string& w) {
       const auto t = trim(v);
       if (!make_integrator(t)) bad(w, v, "unknown integrator; known: " + integrator_names());
       s.integrator = std::string(t);
     },
     [](const Scene& s) { return s.integrator; }},
    {"effects", "gravity", "gravity g (sin theta, -cos theta)", GF_SWITCH(gravity)},
    {"effects", "base", "contacts with the rough base", GF_SWITCH(base)},
    {"effects", "pairs", "contacts between moving disks", GF_SWITCH(pairs)},
    {"effects", "friction", "tangential forces (off: no history kept, no spin)", GF_SWITCH(friction)},
    {"effects", "spin", "rotation of the disks (needs friction)", GF_SWITCH(spin)},
    {"initial", "layout", GF_CHOICE(layout, kLayouts)},
    {"initial", "from",
     "a finished run file: start from its final positions, velocities and spins (same n; x scaled to this L)",
     [](Scene& s, std::string_view v, const std::string& w) {
       // Absolute: the scene text in the run file must still name it when resumed from elsewhere.
       const auto t = trim(v);
       for (unsigned char ch : t)  // scene_text() must read back, as for the name
         if (ch == '#' || ch < 32 || ch == 127) bad(w, v, "a path cannot hold '#' or control characters here");
       s.initial_from = t.empty() ? std::string() : std::filesystem::absolute(std::string(t)).lexically_normal().string();
     },
     [](const Scene& s) { return s.initial_from; }},
    {"initial", "u0", "paper layout: initial x velocity of every disk", GF_REAL(u0)},
    {"initial", "v0", "paper layout: initial y velocity of every disk", GF_REAL(v0)},
    {"initial", "omega0", "paper layout: initial spin of every disk", GF_REAL(omega0)},
    {"initial", "x", "list layout: comma-separated x of each disk", GF_LIST(list_x)},
    {"initial", "y", "list layout: y of each disk", GF_LIST(list_y)},
    {"initial", "u", "list layout: x velocity of each disk (default 0)", GF_LIST(list_u)},
    {"initial", "v", "list layout: y velocity of each disk (default 0)", GF_LIST(list_v)},
    {"initial", "omega", "list layout: spin of each disk (default 0)", GF_LIST(list_omega)},
    {"output", "energy_every", "interval in time of mean E(t) and E_i(t)", GF_REAL(energy_every)},
    {"output", "track", "particles whose E_i(t) is recorded (1-based, comma-separated; empty: none)",
     [](Scene& s, std::string_view v, const std::string& w) {
       s.track.clear();
       for (double d : parse_reals(v, w)) {
         if (d != std::floor(d)) bad(w, v, "particle numbers must be whole");
         if (std::fabs(d) > 1e15) bad(w, v, "no such particle");  // before the cast, which would overflow
         s.track.push_back(static_cast<std::int64_t>(d));
       }
     },
     [](const Scene& s) {
       std::string o;
       for (std::size_t k = 0; k < s.track.size(); ++k) {
         if (k) o += ',';
         o += std::to_string(s.track[k]);
       }
       return o;
     }},
    {"output", "flux_x", "x of the plane whose crossings are recorded (default L/2)",
     [](Scene& s, std::string_view v, const std::string& w) {
       if (trim(v).empty()) s.flux_x.reset();
       else s.flux_x = parse_real(v, w);
     },
     [](const Scene& s) { return fmt(s.flux_plane()); }, GF_NO_DEFAULT},
    {"output", "snapshot_every", "interval in time of snapshots of all disks (0: none)", GF_REAL(snapshot_every)},
    {"output", "checkpoint_every", "interval in simulated time of checkpoints (0: none)", GF_REAL(checkpoint_every)},
    {"output", "checkpoint_wall", "wall-clock seconds between checkpoints (0: none)", GF_REAL(checkpoint_wall)},
    {"output", "thermo_every",
     "interval in time of thermo rows (t, mean E, mean velocity, granular temperature, contacts) in thermo/ (0: none)",
     GF_REAL(thermo_every)},
    {"stop", "mean_E_above", "stop the run when mean E exceeds this (0: never)", GF_REAL(stop_mean_E_above)},
    {"stop", "mean_E_below", "stop the run when mean E falls below this (0: never)", GF_REAL(stop_mean_E_below)},
    {"stop", "below_after", "the mean_E_below test applies from this time on", GF_REAL(stop_below_after)},
    {"numerics", "skin", "Verlet-list skin: pairs closer than d + skin are listed (default 1 where L >= 4, else 0.3)",
     [](Scene& s, std::string_view v, const std::string& w) { s.skin_given = parse_real(v, w); },
     [](const Scene& s) { return fmt(s.skin); }, GF_NO_DEFAULT},
    {"numerics", "free_flight", GF_CHOICE(free_flight, kFreeFlights)},
};

#undef GF_REAL
#undef GF_SWITCH
#undef GF_LIST
#undef GF_CHOICE
#undef GF_NO_DEFAULT

std::string full_key(const Keyword& k) { return std::string(k.section) + "." + std::string(k.key); }

void require(bool ok, const std::string& key, const std::string& value, const std::string& why) {
  if (!ok) throw InputError(key + " = " + value + ": " + why);
}

}  // namespace

std::span<const Keyword> keywords() { return kKeywords; }

const Keyword* find_keyword(std::string_view fk) {
  for (const auto& k : kKeywords)
    if (full_key(k) == fk) return &k;
  return nullptr;
}

std::string_view to_string(NormalModel m) { return name_of<kNormals>(m); }
std::string_view to_string(TangentialModel m) { return name_of<kTangentials>(m); }
std::string_view to_string(FreeFlightMode m) { return name_of<kFreeFlights>(m); }
std::string_view to_string(Layout m) { return name_of<kLayouts>(m); }

std::string keyword_default(const Keyword& k) {
  if (k.shown_default) return k.shown_default();
  static const Scene defaults = parse_scene_text("", "the built-in default scene");
  return k.get(defaults);
}

std::string keyword_doc(const Keyword& k) {
  if (!k.choices) return std::string(k.doc);
  std::string values;
  for (const ChoiceText& c : k.choices())
    values += (values.empty() ? "" : " | ") + std::string(c.name) + " (" + std::string(c.help) + ")";
  return k.doc.empty() ? values : std::string(k.doc) + ": " + values;
}

std::int64_t Scene::every_steps(double interval) const {
  return std::max<std::int64_t>(1, std::llround(interval / dt));
}
std::int64_t Scene::total_steps() const { return std::llround(t_end / dt); }

// "; did you mean 'scene.rho'?" for a mistyped key, or "".
static std::string key_suggestion(const std::string& key) {
  std::vector<std::string> names;
  for (const auto& k : kKeywords) names.push_back(full_key(k));
  // As close as a third of the key's own name (after the section), so that
  // scene.foo is taken for no key while scene.rhoo is scene.rho.
  const std::size_t dot = key.rfind('.');
  const std::size_t name_length = dot == std::string::npos ? key.size() : key.size() - dot - 1;
  return suggestion(key, names, std::max<std::size_t>(1, name_length / 3));
}

void apply_override(Scene& s, std::string_view assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos)
    throw InputError("--set " + shown(assignment) + ": expected section.key=value");
  const std::string key(trim(assignment.substr(0, eq)));
  const Keyword* k = find_keyword(key);
  if (!k) throw InputError("unknown key '" + key + "' in --set" + key_suggestion(key) + " (see `granflow keys`)");
  k->set(s, assignment.substr(eq + 1), key);
}

namespace {
// The text's keys over `s` (a default scene), then the overrides, validated.
Scene parse_scene_over(Scene s, std::string_view text, std::string_view origin, std::span<const std::string> overrides) {
  po::options_description desc;
  for (const auto& k : kKeywords) desc.add_options()(full_key(k).c_str(), po::value<std::string>());
  po::variables_map vm;
  std::istringstream in{std::string(text)};
  try {
    po::store(po::parse_config_file(in, desc, /*allow_unregistered=*/false), vm);
  } catch (const po::unknown_option& e) {
    throw InputError("unknown key '" + e.get_option_name() + "' in " + std::string(origin) +
                     key_suggestion(e.get_option_name()) + " (see `granflow keys`)");
  } catch (const po::invalid_config_file_syntax& e) {
    // Not e.what(): Boost 1.74 substitutes the line into its template until no
    // "%invalid_line%" is left, which never ends for a line that holds one.
    throw InputError("syntax error in " + std::string(origin) + ": invalid line " + shown(e.tokens()) +
                     " (expected key = value or [section])");
  } catch (const po::multiple_occurrences& e) {
    throw InputError("key '" + e.get_option_name() + "' given twice in " + std::string(origin));
  } catch (const po::error& e) {
    throw InputError("cannot read scene " + std::string(origin) + ": " + e.what());
  }
  for (const auto& k : kKeywords) {
    const std::string fk = full_key(k);
    if (vm.count(fk)) k.set(s, vm[fk].as<std::string>(), fk);
  }
  for (const auto& o : overrides) apply_override(s, o);
  validate(s);
  return s;
}
}  // namespace

Scene parse_scene_text(std::string_view text, std::string_view origin, std::span<const std::string> overrides) {
  return parse_scene_over(Scene{}, text, origin, overrides);
}

Scene parse_recorded_scene(std::string_view text, std::string_view origin, std::span<const std::string> overrides) {
  // A file written before numerics.free_flight existed names no mode, and
  // every disk was stepped then: its run goes on (or is extended) as it was made.
  Scene start;
  start.free_flight = FreeFlightMode::step;
  // One that names no skin (granflow writes the key in every file it makes)
  // predates the default rule of validate(): 0.3 was the default then.
  start.skin_given = Scene::kSmallBoxSkin;
  return parse_scene_over(start, text, origin, overrides);
}

Scene load_scene(const std::string& path, std::span<const std::string> overrides) {
  if (path.empty()) return parse_scene_text("", "the built-in default scene", overrides);
  if (!std::filesystem::exists(path)) throw InputError("cannot open scene file '" + path + "'");
  require_regular_file(path, "scene file ");
  std::error_code ec;
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot open scene file '" + path + "'");
  // 64 MiB holds a list layout of about 10^6 disks. Read at most one byte more
  // than the file's size, so that a file that grows while it is read is
  // bounded too.
  constexpr std::size_t kMaxSceneBytes = 64u << 20;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  std::string text(ec ? 0 : static_cast<std::size_t>(std::min<std::uintmax_t>(size, kMaxSceneBytes)) + 1, '\0');
  f.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(f.gcount()));
  if (!ec && size > kMaxSceneBytes)
    throw InputError("scene file '" + path + "' is larger than 64 MiB; granflow reads scene files up to that size");
  if (text.find('\0') != std::string::npos) throw InputError("scene file '" + path + "' is not text (it holds NUL bytes)");
  // An empty file is more likely a mistake than a wish for every default (which
  // `granflow run` without a scene gives).
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError("scene file '" + path + "' is empty");
  Scene s = parse_scene_text(text, "'" + path + "'", overrides);
  if (s.name == "default") {  // name a scene after its file unless it names itself
    std::string stem = path.substr(path.find_last_of('/') + 1);
    s.name = stem.substr(0, stem.rfind(".ini"));
    for (char& ch : s.name)  // what the name key refuses (scene_text() must read back)
      if (ch == '#' || (static_cast<unsigned char>(ch) < 32 && ch != '\t') || ch == 127) ch = '_';
  }
  return s;
}

void validate(Scene& s) {
  auto v = [](double x) { return fmt(x); };
  require(s.n_s >= 1, "scene.n_s", std::to_string(s.n_s), "must be at least 1");
  const double L = s.L();
  // The pair list needs the box to hold twice its cutoff, d + skin.
  const auto least_L = [](double skin) { return 2.0 * (1.0 + skin); };
  s.skin = s.skin_given                         ? *s.skin_given
           : L >= least_L(Scene::kDefaultSkin) ? Scene::kDefaultSkin
                                               : Scene::kSmallBoxSkin;
  require(s.skin > 0.0 && s.skin <= 10.0, "numerics.skin", v(s.skin), "must be in (0, 10]");
  require(L >= least_L(s.skin), "scene.n_s", std::to_string(s.n_s),
          "the periodic length L = " + v(L) + " must be at least 2 (d + skin) = " + v(least_L(s.skin)));
  if (s.n_given && s.rho_given) {
    const std::int64_t from_rho = std::llround(*s.rho_given * L);
    require(from_rho == *s.n_given, "scene.n", std::to_string(*s.n_given),
            "contradicts scene.rho = " + v(*s.rho_given) + " (which gives n = round(rho L) = " +
                std::to_string(from_rho) + " at L = " + v(L) + "); give one of them");
  }
  if (s.n_given) {
    s.n = *s.n_given;
    require(s.n >= 1, "scene.n", std::to_string(s.n), "must be at least 1");
  } else {
    const double rho = s.rho_given ? *s.rho_given : Scene::kDefaultRho;
    require(rho > 0.0, "scene.rho", v(rho), "must be positive");
    require(rho * L < 1e8, "scene.rho", v(rho), "gives more than 1e8 disks");
    s.n = std::llround(rho * L);
    require(s.n >= 1, "scene.rho", v(rho), "gives n = round(rho L) = 0 disks at L = " + v(L));
  }
  require(s.n <= 100000000, "scene.n", std::to_string(s.n), "must be at most 1e8");
  require(s.sin_theta >= -1.0 && s.sin_theta <= 1.0, "scene.sin_theta", v(s.sin_theta), "must be in [-1, 1]");
  require(s.alpha >= 0.0, "scene.alpha", v(s.alpha), "must be >= 0");
  require(s.dt > 0.0, "scene.dt", v(s.dt), "must be positive");
  require(s.t_end > 0.0, "scene.t_end", v(s.t_end), "must be positive");
  require(s.t_end / s.dt < 9e15, "scene.t_end", v(s.t_end), "needs more steps than a counter holds at dt = " + v(s.dt));
  require(s.total_steps() >= 1, "scene.t_end", v(s.t_end), "is shorter than one step dt = " + v(s.dt));
  const auto& c = s.coefficients;
  require(c.k_n > 0.0, "model.k_n", v(c.k_n), "must be positive");
  require(c.k_t >= 0.0, "model.k_t", v(c.k_t), "must be >= 0");
  require(c.eta_n >= 0.0, "model.eta_n", v(c.eta_n), "must be >= 0");
  require(c.eta_t >= 0.0, "model.eta_t", v(c.eta_t), "must be >= 0");
  require(c.mu >= 0.0, "model.mu", v(c.mu), "must be >= 0");
  const bool needs_k_t =
      contact::TangentialLaws::visit(s.tangential.index, [](auto law) { return decltype(law)::kNeedsStiffness; });
  if (needs_k_t && s.effects.friction)
    require(c.k_t > 0.0, "model.k_t", v(c.k_t), "must be positive with tangential = " + std::string(to_string(s.tangential)));
  require(s.epsilon >= 0.0 && s.epsilon < 1.0, "model.epsilon", v(s.epsilon), "must be in [0, 1)");
  require(s.energy_every > 0.0, "output.energy_every", v(s.energy_every), "must be positive");
  require(s.snapshot_every >= 0.0, "output.snapshot_every", v(s.snapshot_every), "must be >= 0");
  require(s.checkpoint_every >= 0.0, "output.checkpoint_every", v(s.checkpoint_every), "must be >= 0");
  require(s.checkpoint_wall >= 0.0, "output.checkpoint_wall", v(s.checkpoint_wall), "must be >= 0");
  require(s.thermo_every >= 0.0, "output.thermo_every", v(s.thermo_every), "must be >= 0");
  require(s.stop_mean_E_above >= 0.0, "stop.mean_E_above", v(s.stop_mean_E_above), "must be >= 0");
  require(s.stop_mean_E_below >= 0.0, "stop.mean_E_below", v(s.stop_mean_E_below), "must be >= 0");
  const double fx = s.flux_plane();
  require(fx >= 0.0 && fx < L, "output.flux_x", v(fx), "must be in [0, L) with L = " + v(L));
  for (std::int64_t p : s.track)
    require(p >= 1 && p <= s.n, "output.track", std::to_string(p), "no such particle (1 to n = " + std::to_string(s.n) + ")");
  if (!s.initial_from.empty()) {
    require(s.layout == Layout::paper, "initial.from", s.initial_from,
            "contradicts initial.layout = list (the disks come from the run); give one of them");
    require(s.u0 == 0.0 && s.v0 == 0.0 && s.omega0 == 0.0, "initial.from", s.initial_from,
            "contradicts initial.u0, v0 or omega0 (the velocities come from the run); give one of them");
  }
  if (s.layout == Layout::list) {
    const std::size_t n = static_cast<std::size_t>(s.n);
    auto check_len = [&](const std::vector<double>& l, const char* key, bool optional) {
      require(l.size() == n || (optional && l.empty()), std::string("initial.") + key,
              std::to_string(l.size()) + " values", "expected one per disk (n = " + std::to_string(n) + ")");
    };
    check_len(s.list_x, "x", false);
    check_len(s.list_y, "y", false);
    check_len(s.list_u, "u", true);
    check_len(s.list_v, "v", true);
    check_len(s.list_omega, "omega", true);
  }
}

bool recorded(const Keyword& k, const Scene& s) {
  if (k.section == "scene" && k.key == "rho") return false;  // n is the resolved one; rho = n / L follows
  const bool list_key = k.section == "initial" && (k.key == "x" || k.key == "y" || k.key == "u" || k.key == "v" ||
                                                   k.key == "omega");
  return !(s.layout == Layout::paper && list_key);  // the lists mean nothing for the paper layout
}

std::string scene_text(const Scene& s) {
  std::string out, section;
  for (const auto& k : kKeywords) {
    if (k.section != section) {
      section = std::string(k.section);
      out += out.empty() ? "[" : "\n[";
      out += section + "]\n";
    }
    if (recorded(k, s)) out += std::string(k.key) + " = " + k.get(s) + "\n";
  }
  return out;
}

std::string keywords_help() {
  std::string out, section;
  for (const auto& k : kKeywords) {
    if (k.section != section) {
      section = std::string(k.section);
      out += "[" + section + "]\n";
    }
    std::string line = "  " + std::string(k.key);
    line.resize(20, ' ');
    const std::string d = keyword_default(k);
    out += line + keyword_doc(k) + (d.empty() ? "" : " (default " + d + ")") + "\n";
  }
  return out;
}

}  // namespace granflow::sim
