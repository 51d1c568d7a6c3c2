#include "meshing/curve_sampling.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

namespace sbrm {
namespace {

const std::string kPaper = std::string(SBRM_SOURCE_DIR) + "/data/paper/model.yaml";

TEST(CurveSampling, PaperModelCountsFollowTheScriptGrids) {
  const Model m = read_model(kPaper);
  const CurveSampling s = sample_curves(m);
  // c12 and c15 bound three patches each, all with 20 points along v.
  EXPECT_EQ(s.curves[m.find_curve("c12")].points.size(), 20u);
  EXPECT_EQ(s.curves[m.find_curve("c15")].points.size(), 20u);
  EXPECT_EQ(s.curves[m.find_curve("c9")].points.size(), 10u);
  EXPECT_EQ(s.curves[m.find_curve("c1")].points.size(), 20u);
}

TEST(CurveSampling, SharedCurvesAreBitIdenticalInEveryPatchGrid) {
  const Model m = read_model(kPaper);
  const CurveSampling s = sample_curves(m);
  // For every curve: the points it contributes to every grid it bounds are the same doubles.
  std::map<Index, std::vector<std::vector<Vec3>>> seen;
  for (size_t p = 0; p < m.patches.size(); ++p) {
    const StructuredGrid g = patch_grid(m, s, static_cast<Index>(p));
    const auto& pd = m.patches[p];
    auto row = [&](int e) {
      std::vector<Vec3> pts;
      if (e < 2)
        for (int i = 0; i < g.nu; ++i) pts.push_back(g.at(i, e == 0 ? 0 : g.nv - 1));
      else
        for (int j = 0; j < g.nv; ++j) pts.push_back(g.at(e == 2 ? 0 : g.nu - 1, j));
      if (pd.patch.reversed(e)) std::reverse(pts.begin(), pts.end());
      return pts;
    };
    for (int e = 0; e < 4; ++e) seen[pd.curves[e]].push_back(row(e));
  }
  const Index c12 = m.find_curve("c12");
  ASSERT_EQ(seen[c12].size(), 3u);
  for (const auto& [c, rows] : seen)
    for (const auto& r : rows) EXPECT_EQ(r, s.curves[c].points) << m.curves[c].name;
}

TEST(CurveSampling, CountsFromTargetLengthAreConsistent) {
  // Opposite edges of different lengths get the count of the longer one.
  const char* text = R"(
box: {x: [0, 100], y: [0, 40], z: [0, 10]}
mesh: {target_edge_length: 10}
curves:
  - {name: s, degree: 1, control_points: [[0, 0, 1], [100, 0, 1]]}
  - {name: n, degree: 2, control_points: [[0, 40, 1], [50, 40, 9], [100, 40, 1]]}
  - {name: w, degree: 1, control_points: [[0, 0, 1], [0, 40, 1]]}
  - {name: e, degree: 1, control_points: [[100, 0, 1], [100, 40, 1]]}
patches:
  - {name: p, curves: [s, n, w, e]}
)";
  const Model m = parse_model(text, "t.yaml");
  const CurveSampling s = sample_curves(m);
  const auto& cs = s.curves[m.find_curve("s")];
  const auto& cn = s.curves[m.find_curve("n")];
  EXPECT_EQ(cs.points.size(), cn.points.size());
  const double ln = m.curves[m.find_curve("n")].curve.length();
  EXPECT_EQ(cn.points.size(), static_cast<size_t>(std::ceil(ln / 10)) + 1);
  EXPECT_EQ(s.curves[m.find_curve("w")].points.size(), 5u);
}

TEST(CurveSampling, ConflictingGridsAreReported) {
  const char* text = R"(
box: {x: [0, 20], y: [0, 10], z: [0, 10]}
curves:
  - {name: s1, degree: 1, control_points: [[0, 0, 1], [10, 0, 1]]}
  - {name: n1, degree: 1, control_points: [[0, 10, 1], [10, 10, 1]]}
  - {name: w, degree: 1, control_points: [[0, 0, 1], [0, 10, 1]]}
  - {name: mid, degree: 1, control_points: [[10, 0, 1], [10, 10, 1]]}
  - {name: s2, degree: 1, control_points: [[10, 0, 1], [20, 0, 1]]}
  - {name: n2, degree: 1, control_points: [[10, 10, 1], [20, 10, 1]]}
  - {name: e, degree: 1, control_points: [[20, 0, 1], [20, 10, 1]]}
patches:
  - {name: west, curves: [s1, n1, w, mid], grid: [5, 6]}
  - {name: east, curves: [s2, n2, mid, e], grid: [5, 8]}
)";
  const Model m = parse_model(text, "t.yaml");
  EXPECT_THAT([&] { sample_curves(m); },
              ::testing::ThrowsMessage<InvalidInput>(
                  ::testing::AllOf(::testing::HasSubstr("patch 'east'"), ::testing::HasSubstr("patch 'west'"),
                                   ::testing::HasSubstr("8 points"), ::testing::HasSubstr("6 points"))));
}

}  // namespace
}  // namespace sbrm
