// datasets/reference/paper.ini: it parses, every entry a study compares with
// exists and says where in the paper it comes from; lists on the command line.
#include <gtest/gtest.h>

#include <cmath>

#include "studies/grid.hpp"
#include "libanalysis/present/json.hpp"
#include "libanalysis/present/table.hpp"
#include "studies/record.hpp"
#include "studies/reference.hpp"
#include "libsim/core/errors.hpp"

using namespace granflow::studies;

TEST(Reference, EveryEntryTheStudiesUseIsThere) {
  const Reference ref = Reference::load(std::string(GRANFLOW_SOURCE_DIR) + "/datasets/reference/paper.ini");
  ASSERT_TRUE(ref.loaded()) << ref.problem();
  for (const char* id :
       {"restitution.e_n", "restitution.analytic_free_pair", "restitution.analytic_glued", "regimes.A_B",
        "regimes.B_upper", "regimes.B_C_band", "regimes.C_from", "regimes.B_independent", "phase_diagram.fig2_accelerated",
        "phase_diagram.fig2_uniform", "phase_diagram.static_in_A_B", "phase_diagram.threshold_rho_0.45",
        "scaling.L1002_rho1", "scaling.onset_L1002_rho1", "scaling.L501_rho1", "scaling.L250.5_rho1",
        "scaling.L501_rho2", "scaling.L501_rho0.75", "scaling.beta", "scaling.beta_sum", "scaling.L_c"}) {
    const ReferenceEntry* e = ref.find(id);
    ASSERT_NE(e, nullptr) << id;
    EXPECT_TRUE(e->has("where")) << id;
    EXPECT_TRUE(e->has("quantity")) << id;
  }
  EXPECT_DOUBLE_EQ(ref.find("regimes.A_B")->number("value"), 0.11);
}

TEST(Reference, NumberAndClassVerdicts) {
  const Reference ref = Reference::from_text("[x]\nvalue = 1\ntolerance = 0.1\n[y]\nlow = 0\nhigh = 1\n[z]\nclass = uniform\n", "test");
  EXPECT_EQ(compare_number(ref, "x", 1.05).verdict, Verdict::agree);
  EXPECT_EQ(compare_number(ref, "x", 1.2).verdict, Verdict::disagree);
  EXPECT_EQ(compare_number(ref, "y", -0.1).verdict, Verdict::disagree);
  EXPECT_EQ(compare_number(ref, "y", NAN).verdict, Verdict::not_measured);
  EXPECT_EQ(compare_class(ref, "z", "uniform").verdict, Verdict::agree);
  EXPECT_EQ(compare_class(ref, "z", "clustered").verdict, Verdict::disagree);
  EXPECT_EQ(compare_number(ref, "missing", 1.0).verdict, Verdict::no_reference);
  EXPECT_EQ(compare_number(Reference::load("/nonexistent/paper.ini"), "x", 1.0).verdict, Verdict::no_reference);
  EXPECT_THROW(Reference::from_text("key = 1\n", "test"), granflow::sim::InputError);
}

TEST(Reference, AnIntervalStraddlingABoundIsInconclusive) {
  const Reference ref = Reference::from_text("[y]\nlow = 0\nhigh = 1\n", "test");
  EXPECT_EQ(compare_interval(ref, "y", 0.6, 0.5, 0.7, "").verdict, Verdict::agree);
  EXPECT_EQ(compare_interval(ref, "y", 1.5, 1.2, 1.8, "").verdict, Verdict::disagree);
  const Comparison c = compare_interval(ref, "y", 1.07, 0.931, 1.2, "beta = 1.07");
  EXPECT_EQ(c.verdict, Verdict::inconclusive);
  EXPECT_EQ(c.note, "the interval straddles the paper's bound 1");
  EXPECT_EQ(compare_interval(ref, "y", -0.1, -0.3, 0.2, "").verdict, Verdict::inconclusive);
  EXPECT_EQ(compare_interval(ref, "y", 0.6, NAN, NAN, "").verdict, Verdict::agree);  // no interval: the point decides
  EXPECT_EQ(compare_interval(ref, "y", NAN, NAN, NAN, "").verdict, Verdict::not_measured);
  EXPECT_EQ(comparisons_summary({c}), "0 agree, 0 disagree, 1 inconclusive");
}

TEST(Grid, ListsAndRanges) {
  EXPECT_EQ(parse_values("0.3,0.45", "--x"), (std::vector<double>{0.3, 0.45}));
  EXPECT_EQ(parse_values("0.2:0.5:0.05", "--x"), (std::vector<double>{0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5}));
  EXPECT_EQ(parse_values("0.1, 0.2:0.3:0.05", "--x"), (std::vector<double>{0.1, 0.2, 0.25, 0.3}));
  EXPECT_EQ(parse_values("0.05:0.25:0.005", "--x").size(), 41u);
  for (const char* bad : {"", "a", "0.1:0.2", "0.2:0.1:0.05", "0.1:0.2:0", "0.1,,0.2", "1:2:3:4"})
    EXPECT_THROW(parse_values(bad, "--x"), granflow::sim::InputError) << bad;
}

TEST(Record, RoundTripsEveryDoubleAndText) {
  Record r;
  r.set("third", 1.0 / 3.0);
  r.set("tiny", 4.9e-324);
  r.set("nan", NAN);
  r.set("text", std::string("two\nlines \\ here"));
  r.set_list("list", {0.1, -2.5e-300, 7.0});
  const auto back = Record::from_text(r.to_text());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->real("third"), 1.0 / 3.0);
  EXPECT_EQ(back->real("tiny"), 4.9e-324);
  EXPECT_TRUE(std::isnan(back->real("nan")));
  EXPECT_EQ(back->text("text"), "two\nlines \\ here");
  EXPECT_EQ(back->list("list"), (std::vector<double>{0.1, -2.5e-300, 7.0}));
  EXPECT_FALSE(Record::from_text("torn = no newline"));
}

TEST(Json, NullForNonFiniteAndStableText) {
  Json j = Json::object();
  j["a"] = 0.1;
  j["b"] = NAN;
  j["c"] = Json(std::vector<double>{1.0, 2.5});
  j["d"] = "q\"uote";
  EXPECT_EQ(j.dump(), "{\n  \"a\": 0.1,\n  \"b\": null,\n  \"c\": [1, 2.5],\n  \"d\": \"q\\\"uote\"\n}\n");
}

// A value and the streaming writer give one text: studies and the analyze
// report share the writer, arrays of objects one element a line, plain ones flat.
TEST(Json, ValueAndStreamWriteTheSameText) {
  Json j = Json::object({{"rows", Json::array()}, {"xs", Json(std::vector<double>{1.0, 0.5})}, {"none", nullptr}});
  j["rows"].push(Json::object({{"k", 1}, {"ok", true}}));
  j["rows"].push(Json::array());
  granflow::present::JsonWriter w;
  w.begin_object().key("rows").begin_array();
  w.begin_object().field("k", 1).field("ok", true).end_object();
  w.begin_array(true).end_array();
  w.end_array().list("xs", std::vector<double>{1.0, 0.5}).key("none").null().end_object();
  EXPECT_EQ(j.dump(), w.str() + "\n");
  EXPECT_EQ(w.str(), "{\n  \"rows\": [\n    {\n      \"k\": 1,\n      \"ok\": true\n    },\n    []\n  ],\n"
                     "  \"xs\": [1, 0.5],\n  \"none\": null\n}");
}

// The fixed layout is printf's %-Ns: padded, overflowing, a short row a note.
TEST(Table, FixedColumnsAsPrintf) {
  granflow::present::Table t = granflow::present::Table::fixed({"a", "bb", "c"}, {3, 2, 4});
  t.row({"x", "long", "y"});
  t.row({"z", "beyond the columns"});
  EXPECT_EQ(t.text(), "a   bb c   \nx   long y   \nz   beyond the columns\n");
  granflow::present::Table fitted({"n", "value"});
  fitted.row({"10", "x"});
  EXPECT_EQ(fitted.text(), " n  value\n---------\n10      x\n");
}
