#include "core/model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"

namespace sbrm {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::string kPaper = std::string(SBRM_SOURCE_DIR) + "/data/paper/model.yaml";

TEST(Model, ReadsThePaperModel) {
  const Model m = read_model(kPaper);
  EXPECT_EQ(m.name, "paper");
  EXPECT_EQ(m.curves.size(), 24u);
  EXPECT_EQ(m.patches.size(), 7u);
  EXPECT_EQ(m.regions.size(), 4u);
  EXPECT_EQ(m.box.max.x, 1000);
  EXPECT_EQ(m.box.max.y, 500);
  // c1 knots 0 0 0 1/3 1/2 2/3 1 1 1, read from fractions.
  const Index c1 = m.find_curve("c1");
  ASSERT_NE(c1, kNone);
  EXPECT_EQ(m.curves[c1].curve.knots()[3], 1.0 / 3);
  EXPECT_EQ(m.curves[c1].curve.degree(), 2);
  // Every patch's curves meet exactly at its corners (the script's curves share end points).
  for (const auto& p : m.patches) EXPECT_EQ(p.patch.orientation().max_gap(), 0.0) << p.name;
  // Region 2's seed, from paper-model.md.
  EXPECT_EQ(m.regions[2].seed, (Vec3{950, 100, 150}));
}

const char* kSmall = R"(
box: {x: [0, 10], y: [0, 10], z: [0, 10]}
curves:
  - {name: s, degree: 1, control_points: [[0, 0, 1], [10, 0, 1]]}
  - {name: n, degree: 1, control_points: [[0, 10, 1], [10, 10, 1]]}
  - {name: w, degree: 1, control_points: [[0, 0, 1], [0, 10, 1]]}
  - {name: e, degree: 1, control_points: [[10, 0, 1], [10, 10, 1]]}
patches:
  - {name: bottom, curves: [s, n, w, e]}
)";

TEST(Model, ReadsJsonToo) {
  const std::string json = R"({"box": {"x": [0, 10], "y": [0, 10], "z": [0, 10]},
    "curves": [{"name": "s", "degree": 1, "control_points": [[0, 0, 1], [10, 0, 1]]},
               {"name": "n", "degree": 1, "control_points": [[0, 10, 1], [10, 10, 1]]},
               {"name": "w", "degree": 1, "control_points": [[0, 0, 1], [0, 10, 1]]},
               {"name": "e", "degree": 1, "control_points": [[10, 0, 1], [10, 10, 1]]}],
    "patches": [{"name": "bottom", "curves": ["s", "n", "w", "e"]}]})";
  const Model a = parse_model(json, "m.json");
  const Model b = parse_model(kSmall, "m.yaml");
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (size_t i = 0; i < a.curves.size(); ++i)
    EXPECT_EQ(a.curves[i].curve.control_points(), b.curves[i].curve.control_points());
  EXPECT_EQ(a.patches.size(), 1u);
}

TEST(Model, ReadsTheImprovementStageOptions) {
  EXPECT_TRUE(parse_model(kSmall, "m.yaml").mesh.improve.enabled);  // on by default
  EXPECT_FALSE(parse_model(std::string(kSmall) + "mesh: {improve: false}\n", "m.yaml").mesh.improve.enabled);
  const Model m = parse_model(
      std::string(kSmall) + "mesh: {improve: {max_passes: 3, aspect_work: 4, flips: false}}\n", "m.yaml");
  EXPECT_EQ(m.mesh.improve.max_passes, 3);
  EXPECT_EQ(m.mesh.improve.aspect_work, 4.0);
  EXPECT_FALSE(m.mesh.improve.flips);
  EXPECT_TRUE(m.mesh.improve.smoothing);
  EXPECT_THAT(
      [&] { parse_model(std::string(kSmall) + "mesh: {improve: {aspect_work: 1.2}}\n", "m.yaml"); },
      ThrowsMessage<InvalidInput>(AllOf(HasSubstr("m.yaml:10:"), HasSubstr("aspect_work 1.2 must exceed"))));
  EXPECT_THAT([&] { parse_model(std::string(kSmall) + "mesh: {improve: {max_passes: 2.5}}\n", "m.yaml"); },
              ThrowsMessage<InvalidInput>(HasSubstr("max_passes 2.5 must be a whole number")));
  EXPECT_THAT([&] { parse_model(std::string(kSmall) + "mesh: {improve: {smooth: true}}\n", "m.yaml"); },
              ThrowsMessage<InvalidInput>(HasSubstr("did you mean 'smoothing'")));
}

TEST(Model, ReportsLineColumnAndSuggestion) {
  std::string text = kSmall;
  text.replace(text.find("control_points: [[0, 10"), 14, "contorl_points");
  EXPECT_THAT([&] { parse_model(text, "typo.yaml"); },
              ThrowsMessage<InvalidInput>(AllOf(HasSubstr("typo.yaml:5:"), HasSubstr("curve 'n'"),
                                                HasSubstr("unknown key 'contorl_points'"),
                                                HasSubstr("did you mean 'control_points'"))));
}

TEST(Model, CollectsEveryProblem) {
  std::string text = kSmall;
  text.replace(text.find("[s, n, w, e]"), 12, "[s, nn, w, x]");
  try {
    parse_model(text, "m.yaml");
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    ASSERT_EQ(e.diagnostics().size(), 2u);
    EXPECT_THAT(e.diagnostics()[0].message, HasSubstr("curve 'nn' does not exist (did you mean 'n'?)"));
    EXPECT_THAT(e.diagnostics()[1].message, HasSubstr("curve 'x' does not exist"));
    EXPECT_EQ(e.diagnostics()[0].where.line, 9);  // kSmall starts with a newline
    EXPECT_EQ(e.diagnostics()[0].object, "patch 'bottom'");
  }
}

TEST(Model, FitCurveThroughPicks) {
  std::string text = kSmall;
  text += R"(
  - name: horizon
    curves: [h, n, w2, e2]
)";
  // a fitted southern edge through picks, meeting straight western and eastern edges at z = 1..
  text.replace(text.find("curves:\n"), 8, R"(curves:
  - name: h
    fit: {method: least_squares, degree: 2, num_control_points: 4,
          points: [[0, 0, 2], [2, 0, 2.5], [4, 0, 3.1], [6, 0, 2.9], [8, 0, 2.2], [10, 0, 2]]}
  - {name: w2, degree: 1, control_points: [[0, 0, 2], [0, 10, 1]]}
  - {name: e2, degree: 1, control_points: [[10, 0, 2], [10, 10, 1]]}
)");
  const Model m = parse_model(text, "fit.yaml");
  const Index h = m.find_curve("h");
  ASSERT_NE(h, kNone);
  EXPECT_EQ(m.curves[h].source, "fit:least_squares");
  EXPECT_EQ(m.curves[h].curve.num_control_points(), 4);
  EXPECT_EQ(m.patches.size(), 2u);
}

TEST(Model, EmptyAndNonYaml) {
  EXPECT_THAT([] { parse_model("# only a comment\n", "e.yaml"); },
              ThrowsMessage<InvalidInput>(HasSubstr("the file is empty")));
  EXPECT_THAT([] { parse_model("box: {x: [0, 1]\ncurves: [", "b.yaml"); },
              ThrowsMessage<InvalidInput>(AllOf(HasSubstr("b.yaml:"), HasSubstr("not valid YAML"))));
  EXPECT_THAT([] { read_model("/nonexistent/model.yaml"); },
              ThrowsMessage<InvalidInput>(HasSubstr("cannot open")));
}

}  // namespace
}  // namespace sbrm
