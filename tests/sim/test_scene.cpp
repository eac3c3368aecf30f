// Scene files: defaults, overrides, and every kind of bad input with its message.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>
#include <ostream>

#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/integrate/integrator.hpp"
#include "libsim/scene/scene.hpp"
#include "../common/temp_dir.hpp"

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
    EXPECT_EQ(sim::keyword_default(*k), sim::format_number(r.one));
    EXPECT_EQ(sim::keyword_default(*k), r.shown);
    EXPECT_EQ(k->get(s), sim::keyword_default(*k));
    const std::string key = std::string(r.key).substr(6);  // after "model."
    EXPECT_NE(sim::scene_text(s).find("\n" + key + " = " + r.shown + "\n"), std::string::npos);
    EXPECT_NE(sim::keywords_help().find("(default " + std::string(r.shown) + ")"), std::string::npos);
  }
}

// Every default is written once, in Scene: what `granflow keys` shows is the
// default scene's own value read back by the key's get, but for the three
// keys whose default is a rule (n, flux_x and skin follow other keys; rho is
// what validate() falls back on, not the n / L the disks then have).
TEST(Scene, EveryShownDefaultIsTheDefaultScenesValue) {
  const sim::Scene s = sim::parse_scene_text("", "default");
  for (const sim::Keyword& k : sim::keywords()) {
    const std::string key = std::string(k.section) + "." + std::string(k.key);
    SCOPED_TRACE(key);
    if (key == "scene.n" || key == "output.flux_x" || key == "numerics.skin") EXPECT_EQ(sim::keyword_default(k), "");
    else if (key == "scene.rho") EXPECT_EQ(sim::keyword_default(k), sim::format_number(sim::Scene::kDefaultRho));
    else EXPECT_EQ(sim::keyword_default(k), k.get(s));
  }
  EXPECT_EQ(s.n, std::llround(sim::Scene::kDefaultRho * s.L()));  // the rule rho's default stands for
}

// The registry's description names the default integrator; it must be the
// default scene's (Scene::integrator is the one default).
TEST(Scene, TheIntegratorCalledDefaultIsTheScenes) {
  int called_default = 0;
  for (const auto& e : sim::integrators())
    if (std::string(e.description).find("(default)") != std::string::npos) {
      ++called_default;
      EXPECT_EQ(e.name, sim::Scene{}.integrator);
    }
  EXPECT_EQ(called_default, 1);
}

// A choice key's help, its stored text and its error all come from its one
// table: each value reads in, is written back as itself, is listed in the
// help with its line, and the error for an unknown value lists every value.
TEST(Scene, EveryChoiceValueReadsInAndBack) {
  int axes = 0;
  for (const sim::Keyword& k : sim::keywords()) {
    if (!k.choices) continue;
    ++axes;
    const std::string key = std::string(k.section) + "." + std::string(k.key);
    std::string all;
    const auto values = k.choices();
    ASSERT_GE(values.size(), 2u) << key;
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::string name(values[i].name);
      SCOPED_TRACE(key + " = " + name);
      all += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + name;
      std::vector<std::string> sets{key + "=" + name};
      if (key == "initial.layout" && name == "list") sets.insert(sets.end(), {"scene.n=1", "initial.x=1", "initial.y=2"});
      const sim::Scene s = sim::parse_scene_text("", "t", sets);
      EXPECT_EQ(k.get(s), name);
      const std::string line = std::string("\n").append(k.key).append(" = ").append(name).append("\n");
      EXPECT_NE(sim::scene_text(s).find(line), std::string::npos);
      EXPECT_NE(sim::keyword_doc(k).find(name + " (" + std::string(values[i].help) + ")"), std::string::npos);
    }
    EXPECT_EQ(error_of("", {key + "=sticky"}), key + " = 'sticky': must be " + all);
  }
  EXPECT_EQ(axes, 4);  // model.normal, model.tangential, initial.layout, numerics.free_flight
}

// The law lists are the choice tables: their names in their order, and the
// names the laws give the composed law (law_name in the run file).
TEST(Scene, LawChoicesAreTheLawLists) {
  const auto normals = sim::find_keyword("model.normal")->choices();
  ASSERT_EQ(normals.size(), sim::contact::NormalLaws::size);
  for (std::size_t i = 0; i < normals.size(); ++i) {
    EXPECT_EQ(normals[i].name, sim::contact::NormalLaws::names[i]);
    EXPECT_EQ(sim::to_string(sim::NormalModel{i}), sim::contact::NormalLaws::names[i]);
  }
  const auto tangentials = sim::find_keyword("model.tangential")->choices();
  ASSERT_EQ(tangentials.size(), sim::contact::TangentialLaws::size);
  for (std::size_t i = 0; i < tangentials.size(); ++i) EXPECT_EQ(tangentials[i].name, sim::contact::TangentialLaws::names[i]);
  EXPECT_EQ(sim::NormalModel::of<sim::contact::NormalRepulsive>().name(), "repulsive");
  EXPECT_EQ(sim::TangentialModel::of<sim::contact::TangentialCapped>().name(), "capped");
}

// granflow has always shown these lines; the tables must keep them.
TEST(Scene, ChoiceHelpLinesAreUnchanged) {
  EXPECT_EQ(sim::keyword_doc(*sim::find_keyword("model.normal")),
            "paper (F_n as written, may pull) | repulsive (F_n clamped to push only)");
  EXPECT_EQ(sim::keyword_doc(*sim::find_keyword("model.tangential")),
            "paper (u_t as written) | capped (u_t reset to the Coulomb cap, as LAMMPS)");
  EXPECT_EQ(sim::keyword_doc(*sim::find_keyword("initial.layout")),
            "paper (the paper's eqs. for x_i(0), y_i(0)) | list (x, y, u, v, omega below)");
  EXPECT_EQ(sim::keyword_doc(*sim::find_keyword("numerics.free_flight")),
            "jump (a disk that touches nothing is carried along its parabola in one jump, docs/performance.md) | step "
            "(every disk stepped every step)");
}

TEST(Scene, RhoGivesNAsInThePaper) {
  // rho 0.5, 0.6, 0.65, 1.0 at L = 20.04 are the paper's n = 10, 12, 13, 20.
  for (auto [rho, n] : {std::pair{"0.5", 10}, {"0.6", 12}, {"0.65", 13}, {"1.0", 20}})
    EXPECT_EQ(sim::parse_scene_text(std::string("[scene]\nrho = ") + rho, "t").n, n);
}

TEST(Scene, OverridesWinAndTheTextReadsBack) {
  const sim::Scene s = sim::parse_scene_text("[scene]\nsin_theta = 0.3\n", "t", std::vector<std::string>{"scene.sin_theta=0.2", "model.normal=repulsive"});
  EXPECT_EQ(s.sin_theta, 0.2);
  EXPECT_EQ(s.normal, sim::NormalModel::of<sim::contact::NormalRepulsive>());
  const sim::Scene back = sim::parse_scene_text(sim::scene_text(s), "back");
  EXPECT_EQ(sim::scene_text(back), sim::scene_text(s));
  EXPECT_EQ(back.sin_theta, 0.2);
}

// A new scene jumps by default; the scene a file recorded before the key
// existed (no numerics.free_flight in its text) was stepped and stays so,
// while a recorded text that names a mode, or an override, keeps it.
TEST(Scene, FreeFlightJumpsByDefaultAndARecordedSceneWithoutTheKeySteps) {
  using sim::FreeFlightMode;
  EXPECT_EQ(sim::parse_scene_text("", "t").free_flight, FreeFlightMode::jump);
  EXPECT_EQ(sim::parse_recorded_scene("[scene]\nn = 12\n", "t").free_flight, FreeFlightMode::step);
  EXPECT_EQ(sim::parse_recorded_scene("[numerics]\nfree_flight = jump\n", "t").free_flight, FreeFlightMode::jump);
  EXPECT_EQ(sim::parse_recorded_scene("", "t", std::vector<std::string>{"numerics.free_flight=jump"}).free_flight,
            FreeFlightMode::jump);
  // What granflow writes now names the mode, so it reads back as written.
  const sim::Scene now = sim::parse_scene_text("", "t");
  EXPECT_NE(sim::scene_text(now).find("free_flight = jump"), std::string::npos);
  EXPECT_EQ(sim::scene_text(sim::parse_recorded_scene(sim::scene_text(now), "t")), sim::scene_text(now));
  // Everything else of a recorded text is read as parse_scene_text reads it.
  EXPECT_EQ(sim::parse_recorded_scene("[scene]\nn = 12\n", "t").n, 12);
}

// The skin's default is a rule: 1 where the box holds it (L >= 2 (d + 1)),
// else 0.3; a given skin is taken as given; what granflow writes names the
// skin it ran with; a recorded text that names none predates the rule (0.3).
TEST(Scene, TheSkinIsOneWhereTheBoxHoldsItElseThePreviousDefault) {
  auto skin = [](std::vector<std::string> sets) { return sim::parse_scene_text("", "t", sets).skin; };
  EXPECT_EQ(skin({}), 1.0);                     // L = 20.04
  EXPECT_EQ(skin({"scene.n_s=4", "scene.n=2"}), 1.0);  // L = 4.008
  EXPECT_EQ(skin({"scene.n_s=3", "scene.n=2"}), 0.3);  // L = 3.006 < 4
  EXPECT_EQ(skin({"scene.n_s=3", "scene.n=2", "numerics.skin=0.5"}), 0.5);
  EXPECT_EQ(skin({"numerics.skin=0.3"}), 0.3);
  const sim::Scene now = sim::parse_scene_text("", "t");
  EXPECT_NE(sim::scene_text(now).find("\nskin = 1\n"), std::string::npos) << sim::scene_text(now);
  EXPECT_EQ(sim::parse_recorded_scene(sim::scene_text(now), "t").skin, 1.0);
  EXPECT_EQ(sim::parse_recorded_scene("[scene]\nn = 12\n", "t").skin, 0.3);
  // The rule follows the box it is resolved for, each time.
  sim::Scene small = now;
  small.n_s = 3;
  small.n_given = 2;
  sim::validate(small);
  EXPECT_EQ(small.skin, 0.3);
}

struct BadInput {
  std::string ini;
  std::string set;
  std::string message;
};
// ctest and gtest print a case by its values, not its bytes.
inline void PrintTo(const BadInput& c, std::ostream* os) { *os << "ini \"" << c.ini << "\", --set \"" << c.set << "\""; }

class SceneErrors : public ::testing::TestWithParam<BadInput> {};

TEST_P(SceneErrors, NameTheKeyAndTheValue) {
  const BadInput& b = GetParam();
  std::vector<std::string> sets;
  if (!b.set.empty()) sets.push_back(b.set);
  EXPECT_EQ(error_of(b.ini, sets), b.message);
}

// The cases, one block each, in tests/sim/scene_errors.txt: a table of
// messages is read more easily as text than as rows of literals.
std::vector<BadInput> scene_error_cases() {
  std::ifstream in(std::string(GRANFLOW_SOURCE_DIR) + "/tests/sim/scene_errors.txt");
  std::vector<BadInput> out;
  BadInput c;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("ini: ", 0) == 0 || line == "ini:") {
      c = BadInput{};
      for (std::size_t k = 5; k < line.size(); ++k) {
        if (line.compare(k, 2, "\\n") == 0) {
          c.ini += '\n';
          ++k;
        } else {
          c.ini += line[k];
        }
      }
    } else if (line.rfind("set:", 0) == 0) {
      c.set = line.size() > 5 ? line.substr(5) : "";
    } else if (line.rfind("error: ", 0) == 0) {
      c.message = line.substr(7);
      out.push_back(c);
    }
  }
  return out;
}

TEST(SceneErrors, TheCaseFileIsRead) { EXPECT_GE(scene_error_cases().size(), 24u); }

INSTANTIATE_TEST_SUITE_P(Table, SceneErrors, ::testing::ValuesIn(scene_error_cases()));

TEST(SceneErrors, SyntaxErrorsAndRepeatedKeysAreRefused) {
  EXPECT_NE(error_of("[scene\nn = 3\n").find("syntax error in 't.ini'"), std::string::npos) << error_of("[scene\nn = 3\n");
  EXPECT_NE(error_of("just words\n").find("syntax error in 't.ini'"), std::string::npos);
  EXPECT_EQ(error_of("[scene]\nn = 3\nn = 4\n"), "key 'scene.n' given twice in 't.ini'");
}

TEST(SceneErrors, EmptyFileIsRefused) {
  const std::string path = test::fresh_temp_dir("granflow-test-", "empty") + "/empty.ini";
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
