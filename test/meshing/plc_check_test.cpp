// The exact PLC check (meshing/plc_check.cpp) on hand-built PLCs: one configuration per branch of
// the check, the clean ones that must pass and the broken ones with the kind, the place and the
// words of the problem reported; then the listing rules (per class and pair of surfaces, in all).

#include "meshing/plc_check.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <ostream>
#include <string>
#include <vector>

#include "test/meshing/unit_cube_plc.hpp"

namespace sbrm {
namespace {

using K = PlcProblemKind;

// Surfaces of the hand-built PLCs: triangles name them by index.
constexpr int kHorizon = 0, kFault = 1;

struct Case {
  const char* name;
  std::vector<Vec3> points;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<int> surfaces;  ///< per triangle
  double tolerance;
  std::vector<K> kinds;              ///< every kind reported, in the order listed; empty: passes
  std::vector<Vec3> at;              ///< where the first problem is: one of these (empty: not checked)
  std::vector<std::string> message;  ///< parts of the first problem's message
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.name; }

Plc make_plc(const Case& c) {
  Plc p;
  p.points = c.points;
  p.triangles = c.triangles;
  p.triangle_surface = c.surfaces;
  p.surfaces = {{"horizon", SurfaceKind::Patch, 0}, {"fault", SurfaceKind::Patch, 1}};
  for (size_t t = 0; t < c.triangles.size(); ++t) p.triangle_facet.push_back(static_cast<Index>(t));
  return p;
}

std::string pt(const Vec3& p) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x, p.y, p.z); }

// The triangle T = (0,0,0) (1,0,0) (0,1,0) on the horizon (points 0-2), and a second triangle on
// the fault: its own points follow (3...), or it shares some of T's.
const std::vector<Vec3> kT = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
std::vector<Vec3> with_t(std::vector<Vec3> more) {
  std::vector<Vec3> p = kT;
  p.insert(p.end(), more.begin(), more.end());
  return p;
}

const Case kCases[] = {
    // ---- clean: must pass ----
    {"SharedEdgeBent", with_t({{0, 0, 1}}), {{0, 1, 2}, {0, 3, 1}}, {kHorizon, kFault}, 1e-3, {}, {}, {}},
    {"SharedEdgeFlat",
     with_t({{0.5, -1, 0}}),
     {{0, 1, 2}, {0, 3, 1}},
     {kHorizon, kHorizon},
     1e-3,
     {},
     {},
     {}},
    {"SharedVertexOnly",
     with_t({{-1, 0, 0.5}, {0, -1, 0.5}}),
     {{0, 1, 2}, {0, 3, 4}},
     {kHorizon, kFault},
     1e-3,
     {},
     {},
     {}},
    // Coplanar, the second in the opposite quadrant: its edges run along T's edges' lines, away from T.
    {"SharedVertexCoplanarOpposite",
     with_t({{-1, 0, 0}, {0, -1, 0}}),
     {{0, 1, 2}, {0, 3, 4}},
     {kHorizon, kFault},
     1e-3,
     {},
     {},
     {}},
    // Four half-planes around one edge (an X junction).
    {"FourFacetsAroundAnEdge",
     {{0, 0, 0}, {0, 0, 1}, {1, 0, 0.5}, {0, 1, 0.5}, {-1, 0, 0.5}, {0, -1, 0.5}},
     {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}, {0, 1, 5}},
     {kHorizon, kFault, kHorizon, kFault},
     1e-3,
     {},
     {},
     {}},
    // Coplanar, the boxes overlap, the triangles do not touch (x + y >= 1.2 > 1).
    {"CoplanarApart",
     with_t({{0.6, 0.6, 0}, {1, 0.6, 0}, {0.6, 1, 0}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     1e-3,
     {},
     {},
     {}},
    {"ParallelAbove",
     with_t({{0, 0, 0.5}, {1, 0, 0.5}, {0, 1, 0.5}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     0.1,
     {},
     {},
     {}},
    // Points 5e-4 apart are distinct points with no tolerance (the TetGen backend's call).
    {"ClosePointsWithoutTolerance",
     with_t({{0, 0, 0.0005}, {-1, 0, 1}, {0, -1, 1}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     0,
     {},
     {},
     {}},
    // ---- points ----
    {"DuplicatePoints",
     with_t({{0, 0, 0.0005}, {-1, 0, 1}, {0, -1, 1}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     1e-3,
     {K::DuplicatePoints},
     {{0, 0, 0.0005}},
     {"points (0, 0, 0) and (0, 0, 0.0005) are 0.0005 m apart, closer than the tolerance 0.001 m"}},
    // At exactly the tolerance: still the same point.
    {"DuplicatePointsAtTheTolerance",
     with_t({{0, 0, 0.5}, {-1, 0, 1}, {0, -1, 1}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     0.5,
     {K::DuplicatePoints},
     {{0, 0, 0.5}},
     {"0.5 m apart, closer than the tolerance 0.5 m"}},
    // Two points at one place that the facets do not share: also a vertex of one on the other.
    {"CoincidentPointsNotShared",
     with_t({{0, 0, 0}, {-1, 0, 1}, {0, -1, 1}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     1e-3,
     {K::DuplicatePoints, K::TJunction},
     {{0, 0, 0}},
     {"points (0, 0, 0) and (0, 0, 0) are 0 m apart"}},
    // ---- degenerate facets: reported, and left out of the pair tests ----
    {"CollinearFacet",
     with_t({{2, 0, 0}}),
     {{0, 1, 2}, {0, 1, 3}},
     {kHorizon, kFault},
     1e-3,
     {K::DegenerateFacet},
     {{0, 0, 0}},
     {"a facet of surface 'fault' at (0, 0, 0) has collinear corners"}},
    {"RepeatedCorner",
     with_t({{0.5, 0.5, 1}}),
     {{0, 1, 2}, {3, 3, 1}},
     {kHorizon, kFault},
     1e-3,
     {K::DegenerateFacet},
     {{0.5, 0.5, 1}},
     {"a facet of surface 'fault' at (0.5, 0.5, 1) has collinear corners"}},
    {"CollinearFacetThroughAnother",
     with_t({{0.25, 0.25, -1}, {0.25, 0.25, 0}, {0.25, 0.25, 1}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     1e-3,
     {K::DegenerateFacet},
     {{0.25, 0.25, -1}},
     {"surface 'fault'"}},
    // ---- pairs sharing three corners ----
    {"DuplicateFacet",
     kT,
     {{0, 1, 2}, {0, 2, 1}},
     {kHorizon, kFault},
     1e-3,
     {K::DuplicateFacet},
     {{0, 0, 0}},
     {"repeat a facet near (0, 0, 0)", "'horizon'", "'fault'"}},
    {"DuplicateFacetOnOneSurface",
     kT,
     {{0, 1, 2}, {1, 2, 0}},
     {kHorizon, kHorizon},
     1e-3,
     {K::DuplicateFacet},
     {{0, 0, 0}, {1, 0, 0}},
     {"two facets of surface 'horizon' repeat a facet"}},
    // ---- pairs sharing an edge ----
    {"SharedEdgeOverlap",
     with_t({{0.25, 0.25, 0}}),
     {{0, 1, 2}, {0, 1, 3}},
     {kHorizon, kFault},
     1e-3,
     {K::Overlap},
     {{0, 1, 0}, {0.25, 0.25, 0}},
     {"overlap near"}},
    // ---- pairs sharing a vertex ----
    // Coplanar with overlapping corners at the shared vertex, no other corner on the other facet.
    {"SharedVertexOverlap",
     with_t({{2, 0.5, 0}, {0.5, 2, 0}}),
     {{0, 1, 2}, {0, 3, 4}},
     {kHorizon, kFault},
     1e-3,
     {K::Overlap},
     {{0, 0, 0}},
     {"overlap near (0, 0, 0)"}},
    {"SharedVertexCornerOnTheFace",
     with_t({{0.25, 0.25, 0}, {0, 0, 1}}),
     {{0, 1, 2}, {0, 3, 4}},
     {kHorizon, kFault},
     1e-3,
     {K::TJunction},
     {{0.25, 0.25, 0}},
     {"meet in a T-junction", "near (0.25, 0.25, 0)"}},
    {"SharedVertexCornerOnAnEdge",
     with_t({{0.5, 0.5, 0}, {0, 0, 1}}),
     {{0, 1, 2}, {0, 3, 4}},
     {kHorizon, kFault},
     1e-3,
     {K::TJunction},
     {{0.5, 0.5, 0}},
     {"meet in a T-junction", "near (0.5, 0.5, 0)"}},
    // The second facet's far edge pierces T at (0.25, 0.25, 0), the edge's midpoint.
    {"SharedVertexCrossing",
     with_t({{0.25, 0.25, -1}, {0.25, 0.25, 1}}),
     {{0, 1, 2}, {0, 3, 4}},
     {kHorizon, kFault},
     1e-3,
     {K::Intersection},
     {{0.25, 0.25, 0}},
     {"surfaces '", "intersect near (0.25, 0.25, 0)"}},
    // ---- pairs sharing nothing ----
    {"CornerOnAnEdge",
     with_t({{0.5, 0.5, 0}, {1, 1, 1}, {0, 1, 1}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     1e-3,
     {K::TJunction},
     {{0.5, 0.5, 0}},
     {"meet in a T-junction (a vertex of one lies on the other but is not its vertex) near (0.5, 0.5, 0)"}},
    {"CornerOnTheFace",
     with_t({{0.25, 0.25, 0}, {1, 1, 1}, {0, 1, 1}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     1e-3,
     {K::TJunction},
     {{0.25, 0.25, 0}},
     {"meet in a T-junction", "near (0.25, 0.25, 0)"}},
    // A small coplanar triangle inside T: its corners lie on T's face.
    {"CoplanarInside",
     with_t({{0.125, 0.125, 0}, {0.375, 0.125, 0}, {0.125, 0.375, 0}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     1e-3,
     {K::TJunction},
     {{0.125, 0.125, 0}},
     {"meet in a T-junction"}},
    // The plane y = 0.25 through T: they cross along (0.25, 0.25, 0)-(0.75, 0.25, 0).
    {"Crossing",
     with_t({{0.25, 0.25, -1}, {0.25, 0.25, 1}, {2, 0.25, 0}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     1e-3,
     {K::Intersection},
     {{0.25, 0.25, 0}, {0.75, 0.25, 0}},
     {"surfaces '", "intersect near", "define the intersection curve"}},
    {"CrossingOnOneSurface",
     with_t({{0.25, 0.25, -1}, {0.25, 0.25, 1}, {2, 0.25, 0}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kHorizon},
     1e-3,
     {K::Intersection},
     {{0.25, 0.25, 0}, {0.75, 0.25, 0}},
     {"two facets of surface 'horizon' intersect near"}},
    // Coplanar, a six-pointed star: no corner on the other, the edges cross; the place is a corner
    // of the overlap.
    {"CoplanarStar",
     with_t({{-0.25, 0.5, 0}, {0.5, -0.25, 0}, {0.625, 0.625, 0}}),
     {{0, 1, 2}, {3, 4, 5}},
     {kHorizon, kFault},
     1e-3,
     {K::Intersection},
     {},
     {"intersect near"}},
};

class CheckCases : public ::testing::TestWithParam<Case> {};

TEST_P(CheckCases, ReportsTheKindWhereAndWhat) {
  const Case& c = GetParam();
  const PlcCheckResult r = check_plc(make_plc(c), c.tolerance);
  std::vector<K> kinds;
  for (const auto& p : r.problems) kinds.push_back(p.kind);
  auto names = [](const std::vector<K>& ks) {
    std::string s;
    for (K k : ks) s += to_string(k) + " ";
    return s;
  };
  ASSERT_EQ(names(kinds), names(c.kinds)) << (r.problems.empty() ? "" : r.problems[0].message);
  EXPECT_EQ(r.ok(), c.kinds.empty());
  EXPECT_EQ(r.num_problems_found, c.kinds.size());
  if (c.kinds.empty()) return;
  const PlcProblem& p = r.problems[0];
  if (!c.at.empty()) {
    EXPECT_TRUE(std::find(c.at.begin(), c.at.end(), p.where) != c.at.end()) << pt(p.where);
    EXPECT_NE(p.message.find(pt(p.where)), std::string::npos) << p.message;
  }
  for (const auto& part : c.message) EXPECT_NE(p.message.find(part), std::string::npos) << p.message;
  // The surfaces involved: the fault's facet in every broken configuration, the horizon's too
  // where a pair of surfaces is at fault.
  if (p.kind != K::DuplicatePoints) {
    EXPECT_FALSE(p.surfaces.empty());
    for (int s : p.surfaces) EXPECT_TRUE(s == kHorizon || s == kFault);
  }
}

INSTANTIATE_TEST_SUITE_P(PlcCheck, CheckCases, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

TEST(PlcCheck, UnitCubePasses) {
  const PlcCheckResult r = check_plc(test::unit_cube_plc("box"), 1e-3);
  EXPECT_TRUE(r.ok());
  EXPECT_GT(r.pairs_tested, 12u);
}

TEST(PlcCheck, TheBuildersProblemsComeFirst) {
  Case c = kCases[0];
  c.triangles.push_back({3, 4, 4});  // degenerate
  c.points.push_back({5, 5, 5});
  c.points.push_back({6, 5, 5});
  c.surfaces.push_back(kFault);
  Plc plc = make_plc(c);
  plc.problems.push_back({K::OpenEdge, "open edge from here to there", {1, 2, 3}, {kFault}});
  const PlcCheckResult r = check_plc(plc, 1e-3);
  ASSERT_EQ(r.problems.size(), 2u);
  EXPECT_EQ(r.problems[0].kind, K::OpenEdge);
  EXPECT_EQ(r.problems[0].message, "open edge from here to there");
  EXPECT_EQ(r.problems[1].kind, K::DegenerateFacet);
  EXPECT_EQ(r.num_problems_found, 1u);  // the check's own
}

// n crossings of one pair of surfaces: a fan of n thin vertical triangles on the fault, each
// through the horizon's big triangle.
Plc fan_of_crossings(int n) {
  Case c{"fan", {{0, 0, 0}, {100, 0, 0}, {0, 100, 0}}, {{0, 1, 2}}, {kHorizon}, 1e-3, {}, {}, {}};
  for (int i = 0; i < n; ++i) {
    const double x = 1 + i;
    const Index b = static_cast<Index>(c.points.size());
    c.points.insert(c.points.end(), {{x, 1, -1}, {x, 1, 1}, {x, 2, 0.5}});
    c.triangles.push_back({b, b + 1, b + 2});
    c.surfaces.push_back(kFault);
  }
  return make_plc(c);
}

TEST(PlcCheck, ThreeProblemsPerClassAndPairThenASummary) {
  const PlcCheckResult r = check_plc(fan_of_crossings(7), 1e-3);
  EXPECT_EQ(r.num_problems_found, 7u);
  ASSERT_EQ(r.problems.size(), 4u);
  for (const auto& p : r.problems) EXPECT_EQ(p.kind, K::Intersection);
  EXPECT_NE(r.problems[3].message.find("... 7 intersection problems in all between 'horizon' and 'fault'"),
            std::string::npos)
      << r.problems[3].message;
}

TEST(PlcCheck, AProblemNamesItsSurfacesInTheOrderOfTheirIds) {
  // Three crossings as in the fan (the horizon's facet first), and one more of a fault facet that
  // comes before the horizon facet it crosses: one pair of surfaces, named in the order of their
  // ids whichever order the facets or the broad phase give, and summarised together.
  Plc plc = fan_of_crossings(3);
  const Index b = static_cast<Index>(plc.points.size());
  plc.points.insert(plc.points.end(),
                    {{40, 10, 4}, {60, 10, 4}, {50, 10, 6}, {50, 0, 5}, {100, 0, 5}, {50, 50, 5}});
  plc.triangles.push_back({b, b + 1, b + 2});
  plc.triangles.push_back({b + 3, b + 4, b + 5});
  plc.triangle_surface.insert(plc.triangle_surface.end(), {kFault, kHorizon});
  const PlcCheckResult r = check_plc(plc, 1e-3);
  EXPECT_EQ(r.num_problems_found, 4u);
  ASSERT_EQ(r.problems.size(), 4u);
  for (const auto& p : r.problems) {
    EXPECT_NE(p.message.find("'horizon' and 'fault'"), std::string::npos) << p.message;
    EXPECT_EQ(p.surfaces, (std::vector<int>{kHorizon, kFault}));
  }
  EXPECT_NE(r.problems[3].message.find("... 4 intersection problems in all"), std::string::npos)
      << r.problems[3].message;
}

TEST(PlcCheck, AtMostMaxReportedListedAndEveryClassNamed) {
  // A degenerate facet and two crossings, one problem listed: the crossings still show, summarised.
  Plc plc = fan_of_crossings(2);
  plc.points.push_back({50, 50, 50});
  plc.triangles.push_back({0, 0, static_cast<Index>(plc.points.size() - 1)});
  plc.triangle_surface.push_back(kHorizon);
  plc.triangle_facet.push_back(static_cast<Index>(plc.triangles.size() - 1));
  const PlcCheckResult r = check_plc(plc, 1e-3, 1);
  EXPECT_EQ(r.num_problems_found, 3u);
  ASSERT_EQ(r.problems.size(), 2u);
  EXPECT_EQ(r.problems[0].kind, K::DegenerateFacet);
  EXPECT_EQ(r.problems[1].kind, K::Intersection);
  EXPECT_NE(r.problems[1].message.find("... 2 intersection problems in all between"), std::string::npos)
      << r.problems[1].message;
}

TEST(PlcCheck, OneProblemAtOnePlaceIsListedOnce) {
  // A corner of the fault on the edge between two horizon facets: a T-junction with both.
  Case c{"twice",
         {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0}, {1, 1, 1}, {0, 1, 1}},
         {{0, 1, 2}, {1, 3, 2}, {4, 5, 6}},
         {kHorizon, kHorizon, kFault},
         1e-3,
         {},
         {},
         {}};
  const PlcCheckResult r = check_plc(make_plc(c), 1e-3);
  EXPECT_EQ(r.num_problems_found, 2u);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].kind, K::TJunction);
  EXPECT_EQ(r.problems[0].where, (Vec3{0.5, 0.5, 0}));
}

TEST(PlcCheck, KindsAreSpelledAsInTheReports) {
  EXPECT_EQ(to_string(K::OpenEdge), "open_edge");
  EXPECT_EQ(to_string(K::SeedOutside), "seed_outside");
  EXPECT_EQ(to_string(K::SeedOnSurface), "seed_on_surface");
  EXPECT_EQ(to_string(K::TwoSeeds), "two_seeds");
  EXPECT_EQ(to_string(K::NoSeed), "no_seed");
  EXPECT_EQ(to_string(K::DuplicatePoints), "duplicate_points");
  EXPECT_EQ(to_string(K::DegenerateFacet), "degenerate_facet");
  EXPECT_EQ(to_string(K::DuplicateFacet), "duplicate_facet");
  EXPECT_EQ(to_string(K::Overlap), "overlap");
  EXPECT_EQ(to_string(K::TJunction), "t_junction");
  EXPECT_EQ(to_string(K::Intersection), "intersection");
}

}  // namespace
}  // namespace sbrm
