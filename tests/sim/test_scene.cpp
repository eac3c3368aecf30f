// Scene files: defaults, overrides, and every kind of bad input with its message.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <ostream>

#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/scene/scene.hpp"

#include <unistd.h>

#include <cstdlib>

using namespace granflow;

namespace {
std::string error_of(const std::string& ini, std::vector<std::string> sets = {}) {
  try {
    sim::parse_scene_text(ini, "'t.ini'", sets);
  } catch (const sim::InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(Scene, DefaultsAreThePapers) {
  const sim::Scene s = sim::parse_scene_text("", "default");
  EXPECT_EQ(s.n_s, 20);
  EXPECT_DOUBLE_EQ(s.L(), 20.04);
  EXPECT_EQ(s.n, 20);  // rho = 1
  EXPECT_EQ(s.coefficients.k_n, 5e4);
  EXPECT_EQ(s.coefficients.k_t, 5e4 / 3);
  EXPECT_EQ(s.coefficients.eta_n, 35.68);
  EXPECT_EQ(s.coefficients.eta_t, 35.68 / 3);
  EXPECT_EQ(s.coefficients.mu, 0.5);
  EXPECT_EQ(s.epsilon, 0.001);
  EXPECT_EQ(s.dt, 1e-4);
  EXPECT_EQ(s.integrator, "gear3");
}

// The coefficients' defaults are written once, in contact::Coefficients: the
// default scene holds exactly those bits, and the keyword table (what
// `granflow keys` and the stored scene show) prints exactly those numbers,
// which are the texts granflow has always shown.
TEST(Scene, CoefficientDefaultsComeFromTheOneStruct) {
  const sim::Scene s = sim::parse_scene_text("", "default");
  const sim::contact::Coefficients c{};
  struct Row {
    const char* key;
    double scene, one;
    const char* shown;
  };
  for (const Row& r : {Row{"model.k_n", s.coefficients.k_n, c.k_n, "50000"},
                       Row{"model.k_t", s.coefficients.k_t, c.k_t, "16666.666666666668"},
                       Row{"model.eta_n", s.coefficients.eta_n, c.eta_n, "35.68"},
                       Row{"model.eta_t", s.coefficients.eta_t, c.eta_t, "11.893333333333333"},
                       Row{"model.mu", s.coefficients.mu, c.mu, "0.5"}}) {
    SCOPED_TRACE(r.key);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(r.scene), std::bit_cast<std::uint64_t>(r.one));
    const sim::Keyword* k = sim::find_keyword(r.key);
    ASSERT_NE(k, nullptr);
    EXPECT_EQ(k->default_value, sim::format_number(r.one));
    EXPECT_EQ(k->default_value, r.shown);
    EXPECT_EQ(k->get(s), k->default_value);
    const std::string key = std::string(r.key).substr(6);  // after "model."
    EXPECT_NE(sim::scene_text(s).find("\n" + key + " = " + r.shown + "\n"), std::string::npos);
    EXPECT_NE(sim::keywords_help().find("(default " + std::string(r.shown) + ")"), std::string::npos);
  }
}

TEST(Scene, RhoGivesNAsInThePaper) {
  // rho 0.5, 0.6, 0.65, 1.0 at L = 20.04 are the paper's n = 10, 12, 13, 20.
  for (auto [rho, n] : {std::pair{"0.5", 10}, {"0.6", 12}, {"0.65", 13}, {"1.0", 20}})
    EXPECT_EQ(sim::parse_scene_text(std::string("[scene]\nrho = ") + rho, "t").n, n);
}

TEST(Scene, OverridesWinAndTheTextReadsBack) {
  const sim::Scene s = sim::parse_scene_text("[scene]\nsin_theta = 0.3\n", "t", std::vector<std::string>{"scene.sin_theta=0.2", "model.normal=repulsive"});
  EXPECT_EQ(s.sin_theta, 0.2);
  EXPECT_EQ(s.normal, sim::NormalModel::repulsive);
  const sim::Scene back = sim::parse_scene_text(sim::scene_text(s), "back");
  EXPECT_EQ(sim::scene_text(back), sim::scene_text(s));
  EXPECT_EQ(back.sin_theta, 0.2);
}

struct BadInput {
  const char* ini;
  const char* set;
  const char* message;
};
// ctest and gtest print a case by its values, not its bytes.
inline void PrintTo(const BadInput& c, std::ostream* os) { *os << "ini \"" << (c.ini ? c.ini : "") << "\", --set \"" << (c.set ? c.set : "") << "\""; }

class SceneErrors : public ::testing::TestWithParam<BadInput> {};

TEST_P(SceneErrors, NameTheKeyAndTheValue) {
  const BadInput& b = GetParam();
  std::vector<std::string> sets;
  if (b.set[0]) sets.push_back(b.set);
  EXPECT_EQ(error_of(b.ini, sets), b.message);
}

INSTANTIATE_TEST_SUITE_P(
    Table, SceneErrors,
    ::testing::Values(
        BadInput{"[scene]\nfoo = 1\n", "", "unknown key 'scene.foo' in 't.ini' (see `granflow keys`)"},
        BadInput{"", "scene.bar=2", "unknown key 'scene.bar' in --set (see `granflow keys`)"},
        BadInput{"[scene]\nn = 0\n", "", "scene.n = 0: must be at least 1"},
        BadInput{"[scene]\nn = -5\n", "", "scene.n = -5: must be at least 1"},
        BadInput{"[scene]\ndt = 0\n", "", "scene.dt = 0: must be positive"},
        BadInput{"[scene]\ndt = -1e-4\n", "", "scene.dt = -1e-04: must be positive"},
        BadInput{"[scene]\nn_s = 0\n", "", "scene.n_s = '0': must be between 1 and 1e8"},
        BadInput{"[scene]\nn_s = 2\n", "",
                 "scene.n_s = 2: the periodic length L = 2.004 must be at least 2 (d + skin) = 2.6"},
        BadInput{"[scene]\ndt = abc\n", "", "scene.dt = 'abc': not a number"},
        BadInput{"[scene]\ndt = nan\n", "", "scene.dt = 'nan': must be finite"},
        BadInput{"[scene]\nt_end = inf\n", "", "scene.t_end = 'inf': must be finite"},
        BadInput{"[scene]\nt_end = 1e999\n", "", "scene.t_end = '1e999': out of the range of a double"},
        BadInput{"[scene]\nn = 2.5\n", "", "scene.n = '2.5': not a whole number"},
        BadInput{"[scene]\nn = 12\nrho = 0.5\n", "",
                 "scene.n = 12: contradicts scene.rho = 0.5 (which gives n = round(rho L) = 10 at L = 20.04); give "
                 "one of them"},
        BadInput{"[model]\nnormal = sticky\n", "", "model.normal = 'sticky': must be paper or repulsive"},
        BadInput{"[model]\nintegrator = rk4\n", "", "model.integrator = 'rk4': unknown integrator; known: gear3 | gear6 | verlet"},
        BadInput{"[effects]\nspin = maybe\n", "", "effects.spin = 'maybe': must be on or off"},
        BadInput{"[output]\ntrack = 21\n", "", "output.track = 21: no such particle (1 to n = 20)"},
        BadInput{"", "scene.sin_theta", "--set 'scene.sin_theta': expected section.key=value"},
        BadInput{"[scene]\nn = 99999999999999999999\n", "", "scene.n = '99999999999999999999': too large"},
        BadInput{"[scene]\nn = 1e9\n", "", "scene.n = '1e9': not a whole number"},
        BadInput{"[scene]\nt_end = 1e300\n", "", "scene.t_end = 1e+300: needs more steps than a counter holds at dt = 1e-04"},
        BadInput{"[scene]\ndt =\n", "", "scene.dt = '': not a number"},
        BadInput{"[scene]\nn = 5\n[initial]\nlayout = list\nx = 1,2\ny = 1,1\n", "",
                 "initial.x = 2 values: expected one per disk (n = 5)"}));

TEST(SceneErrors, SyntaxErrorsAndRepeatedKeysAreRefused) {
  EXPECT_NE(error_of("[scene\nn = 3\n").find("syntax error in 't.ini'"), std::string::npos) << error_of("[scene\nn = 3\n");
  EXPECT_NE(error_of("just words\n").find("syntax error in 't.ini'"), std::string::npos);
  EXPECT_EQ(error_of("[scene]\nn = 3\nn = 4\n"), "key 'scene.n' given twice in 't.ini'");
}

TEST(SceneErrors, EmptyFileIsRefused) {
  const std::string path = "/tmp/granflow-empty-" + std::to_string(::getpid()) + ".ini";
  std::system(("printf '\\n  \\n' > " + path).c_str());
  try {
    sim::load_scene(path);
    FAIL();
  } catch (const sim::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "scene file '" + path + "' is empty");
  }
}

TEST(SceneErrors, MissingFileAndBinaryGarbage) {
  try {
    sim::load_scene("/nonexistent/x.ini");
    FAIL();
  } catch (const sim::InputError& e) {
    EXPECT_STREQ(e.what(), "cannot open scene file '/nonexistent/x.ini'");
  }
  EXPECT_NE(error_of(std::string("[scene]\nn = \x01\xff\xfe\n")).find("scene.n = '\\x01\\xff\\xfe': not a whole number"),
            std::string::npos)
      << error_of(std::string("[scene]\nn = \x01\xff\xfe\n"));
}
