#include "meshing/intersections.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include "core/model_writer.hpp"
#include "meshing/curve_sampling.hpp"
#include "meshing/plc.hpp"
#include "meshing/plc_check.hpp"
#include "meshing/surface_assembly.hpp"

namespace sbrm {
namespace {

using ::testing::HasSubstr;

std::string source(const std::string& rel) {
  std::ifstream in(std::string(SBRM_SOURCE_DIR) + "/" + rel);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// crossing_pair_auto.yaml with `from` replaced by `to` (each must occur).
std::string variant(std::vector<std::pair<std::string, std::string>> edits) {
  std::string t = source("data/examples/crossing_pair_auto.yaml");
  for (const auto& [from, to] : edits) {
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
  }
  return t;
}

struct Built {
  Model model;
  SurfaceMesh surface;
  Plc plc;
  PlcCheckResult check;
};

Built build(const Model& resolved) {
  Built b;
  b.model = resolved;
  b.surface = build_surface_mesh(b.model, sample_curves(b.model));
  b.plc = build_plc(b.model, b.surface);
  b.check = check_plc(b.plc, b.model.mesh.tolerance);
  return b;
}

const std::string kRule =
    "  - {cross: [horizon, fault]}   # an X-junction: both surfaces continue through the other";

double volume_of(const Built& b, const std::string& region) {
  for (size_t r = 0; r < b.plc.region_names.size(); ++r)
    if (b.plc.region_names[r] == region) return b.plc.region_volume[r];
  ADD_FAILURE() << "no region " << region;
  return 0;
}

// The facets on each edge of the derived curve, and the surfaces they belong to.
std::pair<int, size_t> facets_on_first_edge(const Built& b, const std::string& curve) {
  const Index c = b.model.find_curve(curve);
  EXPECT_NE(c, kNone) << curve;
  if (c == kNone) return {0, 0};
  const auto& ids = b.surface.curve_points[c];
  std::set<int> surfaces;
  int facets = 0;
  for (size_t t = 0; t < b.plc.triangles.size(); ++t) {
    int on = 0;
    for (Index p : b.plc.triangles[t]) on += (p == ids[0] || p == ids[1]);
    if (on == 2) {
      ++facets;
      surfaces.insert(b.plc.triangle_surface[t]);
    }
  }
  return {facets, surfaces.size()};
}

TEST(Intersections, PlanarXDerivedCurveIsExact) {
  const Model m = resolve_intersections(
      read_model(std::string(SBRM_SOURCE_DIR) + "/data/examples/crossing_pair_auto.yaml"));
  ASSERT_EQ(m.intersections.size(), 1u);
  const DerivedIntersection& x = m.intersections[0];
  EXPECT_EQ(x.surface_a, "horizon");
  EXPECT_EQ(x.surface_b, "fault");
  EXPECT_EQ(x.rule, IntersectionRuleKind::Cross);
  EXPECT_TRUE(x.exact);
  EXPECT_EQ(x.from, (Vec3{50, 0, 50}));
  EXPECT_EQ(x.to, (Vec3{50, 100, 50}));
  EXPECT_EQ(x.length_m, 100.0);
  EXPECT_EQ(x.from_on[0], "h_s");
  EXPECT_EQ(x.from_on[1], "f_s");
  // Every sample of the derived curve is exactly on x = 50, z = 50.
  const Index c = m.find_curve("horizon|fault");
  ASSERT_NE(c, kNone);
  const CurveSampling s = sample_curves(m);
  ASSERT_GE(s.curves[c].points.size(), 3u);
  for (const Vec3& p : s.curves[c].points) {
    EXPECT_EQ(p.x, 50.0);
    EXPECT_EQ(p.z, 50.0);
  }
  // Four patches on it; the cut curves are gone, their halves are there.
  int on = 0;
  for (const auto& p : m.patches) on += std::count(p.curves.begin(), p.curves.end(), c) > 0;
  EXPECT_EQ(on, 4);
  EXPECT_EQ(m.find_curve("h_s"), kNone);
  EXPECT_NE(m.find_curve("h_s:1"), kNone);
  EXPECT_NE(m.find_curve("f_n:2"), kNone);
}

TEST(Intersections, CrossGivesFourRegionsAsTheHandMadeModel) {
  const Built b = build(resolve_intersections(
      read_model(std::string(SBRM_SOURCE_DIR) + "/data/examples/crossing_pair_auto.yaml")));
  for (const auto& p : b.check.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  ASSERT_EQ(b.plc.region_volume.size(), 4u);
  for (double v : b.plc.region_volume) EXPECT_NEAR(v, 250000.0, 1e-12 * 250000);
  EXPECT_NEAR(b.plc.enclosed_volume, 1e6, 1e-12 * 1e6);
  EXPECT_EQ(facets_on_first_edge(b, "horizon|fault"), (std::pair<int, size_t>{4, 4}));
  // The same PLC as the model drawn by hand.
  Model hand = read_model(std::string(SBRM_SOURCE_DIR) + "/data/examples/crossing_pair.yaml");
  const Built h = build(hand);
  // The facets on the model's surfaces are the same, point for point; the box sides' Steiner
  // points may differ (the sides' refinement depends on the order in which their curves come).
  auto on_patches = [](const Plc& p, size_t t) {
    return p.surfaces[p.triangle_surface[t]].name.rfind("side_", 0) != 0;
  };
  auto points = [&](const Plc& p) {
    std::set<std::array<double, 3>> v;
    for (size_t t = 0; t < p.triangles.size(); ++t)
      if (on_patches(p, t))
        for (Index i : p.triangles[t]) v.insert({p.points[i].x, p.points[i].y, p.points[i].z});
    return v;
  };
  auto triangles = [&](const Plc& p) {
    std::vector<std::array<std::array<double, 3>, 3>> v;
    for (size_t tt = 0; tt < p.triangles.size(); ++tt) {
      if (!on_patches(p, tt)) continue;
      const auto& t = p.triangles[tt];
      std::array<std::array<double, 3>, 3> c;
      for (int k = 0; k < 3; ++k) c[k] = {p.points[t[k]].x, p.points[t[k]].y, p.points[t[k]].z};
      std::sort(c.begin(), c.end());
      v.push_back(c);
    }
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(points(b.plc), points(h.plc));
  EXPECT_EQ(triangles(b.plc), triangles(h.plc));
}

TEST(Intersections, ObliquePlanesHaveTheirAnalyticVolumes) {
  // The horizon tilted: z = 40 + 0.2 x; the fault x = 50 meets it at z = 50.
  const std::string t = variant({{"[[0, 0, 50], [100, 0, 50]]", "[[0, 0, 40], [100, 0, 60]]"},
                                 {"[[0, 100, 50], [100, 100, 50]]", "[[0, 100, 40], [100, 100, 60]]"},
                                 {"[[0, 0, 50], [0, 100, 50]]", "[[0, 0, 40], [0, 100, 40]]"},
                                 {"[[100, 0, 50], [100, 100, 50]]", "[[100, 0, 60], [100, 100, 60]]"}});
  const Built b = build(resolve_intersections(parse_model(t, "oblique.yaml")));
  for (const auto& p : b.check.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  ASSERT_EQ(b.model.intersections.size(), 1u);
  EXPECT_EQ(b.model.intersections[0].from, (Vec3{50, 0, 50}));
  EXPECT_NEAR(volume_of(b, "lower_west"), 225000.0, 1e-12 * 225000);
  EXPECT_NEAR(volume_of(b, "upper_west"), 275000.0, 1e-12 * 275000);
  EXPECT_NEAR(volume_of(b, "lower_east"), 275000.0, 1e-12 * 275000);
  EXPECT_NEAR(volume_of(b, "upper_east"), 225000.0, 1e-12 * 225000);
}

const std::string kThreeRegions = R"(regions:
  - {name: lower_west, seed: [25, 50, 25]}
  - {name: upper_west, seed: [25, 50, 75]}
  - {name: east, seed: [75, 50, 50]}
)";

std::string regions_replaced(std::string t, const std::string& regions) {
  return t.substr(0, t.find("regions:")) + regions;
}

TEST(Intersections, HorizonEndsAtTheFaultThreeRegions) {
  const std::string t = regions_replaced(
      variant({{kRule, "  - {surface: horizon, ends_at: fault, keep: [25, 50, 50]}"}}), kThreeRegions);
  const Built b = build(resolve_intersections(parse_model(t, "ends_at.yaml")));
  for (const auto& p : b.check.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  ASSERT_EQ(b.plc.region_volume.size(), 3u);
  EXPECT_NEAR(volume_of(b, "lower_west"), 250000.0, 1e-12 * 250000);
  EXPECT_NEAR(volume_of(b, "upper_west"), 250000.0, 1e-12 * 250000);
  EXPECT_NEAR(volume_of(b, "east"), 500000.0, 1e-12 * 500000);
  EXPECT_EQ(facets_on_first_edge(b, "horizon|fault"), (std::pair<int, size_t>{3, 3}));
  EXPECT_EQ(b.model.find_curve("h_e"), kNone);  // only the dropped part used it
  EXPECT_EQ(b.model.find_curve("h_s:2"), kNone);
  EXPECT_NE(b.model.find_curve("h_s:1"), kNone);
  EXPECT_EQ(b.model.intersections[0].rule, IntersectionRuleKind::EndsAt);
}

TEST(Intersections, FaultEndsAtTheHorizonBelowIt) {
  const std::string t =
      regions_replaced(variant({{kRule, "  - {surface: fault, ends_at: horizon, keep: [75, 50, 25]}"}}),
                       R"(regions:
  - {name: lower_west, seed: [25, 50, 25]}
  - {name: lower_east, seed: [75, 50, 25]}
  - {name: upper, seed: [50, 50, 75]}
)");
  // The top is then one surface across x = 50: its two halves still meet along t_mid, which no
  // fault bounds any more; the PLC stays watertight.
  const Built b = build(resolve_intersections(parse_model(t, "fault_ends.yaml")));
  for (const auto& p : b.check.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  EXPECT_NEAR(volume_of(b, "lower_west"), 250000.0, 1e-12 * 250000);
  EXPECT_NEAR(volume_of(b, "lower_east"), 250000.0, 1e-12 * 250000);
  EXPECT_NEAR(volume_of(b, "upper"), 500000.0, 1e-12 * 500000);
}

TEST(Intersections, CrossingWithoutARuleIsRefusedWithTheCurveAndTheRule) {
  const std::string t = variant({{"intersections:\n" + kRule + "\n", ""}});
  const Model m = parse_model(t, "no_rule.yaml");
  try {
    resolve_intersections(m);
    FAIL() << "a crossing without a rule was accepted";
  } catch (const InvalidInput& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    const Diagnostic& d = e.diagnostics()[0];
    EXPECT_EQ(d.where.file, "no_rule.yaml");
    EXPECT_GT(d.where.line, 0);
    EXPECT_THAT(
        d.message,
        HasSubstr("'horizon' and 'fault' cross along a straight curve from (50, 0, 50) to (50, 100, 50)"));
    EXPECT_THAT(d.message, HasSubstr("{cross: [horizon, fault]}"));
    EXPECT_THAT(d.message, HasSubstr("ends_at: fault"));
  }
}

TEST(Intersections, RulesThatCannotApplyAreRefused) {
  {
    const Model m =
        parse_model(variant({{kRule, "  - {cross: [horizon, fault]}\n  - {cross: [bottom_west, top_east]}"}}),
                    "never.yaml");
    try {
      resolve_intersections(m);
      FAIL();
    } catch (const InvalidInput& e) {
      ASSERT_EQ(e.diagnostics().size(), 1u);
      EXPECT_THAT(e.diagnostics()[0].message, HasSubstr("'bottom_west' and 'top_east' never cross"));
    }
  }
  {
    const Model m = parse_model(
        variant({{kRule, "  - {surface: horizon, ends_at: fault, keep: [50, 20, 20]}"}}), "on.yaml");
    try {
      resolve_intersections(m);
      FAIL();
    } catch (const InvalidInput& e) {
      EXPECT_THAT(e.diagnostics()[0].message, HasSubstr("lies on 'fault' itself"));
    }
  }
}

TEST(Intersections, RuleMistakesAreLocatedByTheReader) {
  struct Case {
    std::string rule, expected;
  };
  const std::vector<Case> cases = {
      {"  - {cross: [horizn, fault]}", "patch 'horizn' does not exist (did you mean 'horizon'?)"},
      {"  - {cross: [horizon, fault], ends_at: fault}", "not both"},
      {"  - {surface: horizon, ends_at: fault}", "keep"},
      {"  - {surface: horizon, ends_at: fault, keep: [500, 50, 50]}", "outside the box"},
      {"  - {cross: [horizon, fault]}\n  - {cross: [fault, horizon]}",
       "a second rule for 'fault' and 'horizon'"},
      {"  - {cross: [horizon, horizon]}", "'horizon' twice"},
      {"  - {crosss: [horizon, fault]}", "did you mean 'cross'"},
  };
  for (const Case& c : cases) {
    try {
      parse_model(variant({{kRule, c.rule}}), "rules.yaml");
      ADD_FAILURE() << "accepted: " << c.rule;
    } catch (const InvalidInput& e) {
      const Diagnostic& d = e.diagnostics().front();
      EXPECT_THAT(d.str(), HasSubstr(c.expected)) << c.rule;
      EXPECT_GE(d.where.line, 38) << c.rule;  // on the rule's line, not the file's start
    }
  }
}

class ModelsWithoutCrossings : public ::testing::TestWithParam<const char*> {};

TEST_P(ModelsWithoutCrossings, ComeBackUnchangedWithABitIdenticalPlc) {
  const Model m = read_model(std::string(SBRM_SOURCE_DIR) + "/" + GetParam());
  const Model r = resolve_intersections(m);
  EXPECT_TRUE(r.intersections.empty());
  EXPECT_TRUE(r.intersections_resolved);
  ASSERT_EQ(r.curves.size(), m.curves.size());
  ASSERT_EQ(r.patches.size(), m.patches.size());
  for (size_t c = 0; c < m.curves.size(); ++c) EXPECT_EQ(r.curves[c].name, m.curves[c].name);
  for (size_t p = 0; p < m.patches.size(); ++p) EXPECT_EQ(r.patches[p].curves, m.patches[p].curves);
  const Built a = build(m), b = build(r);
  EXPECT_EQ(a.plc.points, b.plc.points);
  EXPECT_EQ(a.plc.triangles, b.plc.triangles);
}

INSTANTIATE_TEST_SUITE_P(Intersections, ModelsWithoutCrossings,
                         ::testing::Values("data/paper/model.yaml", "data/examples/layered_box.yaml",
                                           "data/examples/crossing_pair.yaml",
                                           "data/hostile/flat_layers.yaml",
                                           "data/buckley_leverett/model.yaml"));

}  // namespace
}  // namespace sbrm

namespace sbrm {
namespace {

// sbrm build --write-model: the resolved model written out reads back to the same curves and
// patches, in the same order, so its PLC is the resolved model's, bit for bit.
TEST(Intersections, TheWrittenModelReadsBackToTheSamePlc) {
  for (const std::string& rule :
       {kRule, std::string("  - {surface: horizon, ends_at: fault, keep: [25, 50, 50]}")}) {
    std::string text = variant({{kRule, rule}});
    if (rule != kRule) text = regions_replaced(text, kThreeRegions);
    const Model derived = resolve_intersections(parse_model(text, "auto.yaml"));
    const std::string written = resolved_model_yaml(derived, text);
    EXPECT_EQ(written.find("\nintersections:"), std::string::npos) << written;
    const Model again = resolve_intersections(parse_model(written, "written.yaml"));
    EXPECT_TRUE(again.intersections.empty());
    ASSERT_EQ(again.curves.size(), derived.curves.size());
    for (size_t c = 0; c < derived.curves.size(); ++c) {
      EXPECT_EQ(again.curves[c].name, derived.curves[c].name);
      EXPECT_EQ(again.curves[c].curve.control_points(), derived.curves[c].curve.control_points());
    }
    const Built a = build(derived), b = build(again);
    EXPECT_TRUE(b.check.ok());
    EXPECT_EQ(a.plc.points, b.plc.points);
    EXPECT_EQ(a.plc.triangles, b.plc.triangles);
    EXPECT_EQ(a.plc.region_volume, b.plc.region_volume);
  }
}

}  // namespace
}  // namespace sbrm

namespace sbrm {
namespace {

// ---- curved patches (meshing/intersections_curved.hpp) ----------------------------------------

// data/examples/twisted_fault_auto.yaml: the crossing of the bilinear fault and the plane
// z = 40 + 0.2 y is the parabola x = 48 + 8 s (1 - s), y = 100 s, z = 40 + 20 s.
Vec3 parabola(double s) { return {48 + 8 * s * (1 - s), 100 * s, 40 + 20 * s}; }
double twisted_x(double y, double z) { return 40 + 0.2 * z + 0.2 * y - 0.004 * y * z; }

std::string twisted(double edge_length) {
  std::string t = source("data/examples/twisted_fault_auto.yaml");
  const std::string from = "target_edge_length: 12.5";
  t.replace(t.find(from), from.size(), fmt::format("target_edge_length: {}", edge_length));
  return t;
}

double point_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp(dot(p - a, d) / dot(d, d), 0.0, 1.0);
  return distance(p, a + t * d);
}

// Hausdorff distance between the derived curve's samples (the mesh edges along it) and the
// analytic parabola.
double hausdorff_to_parabola(const Model& m, const std::string& curve) {
  const CurveSampling s = sample_curves(m);
  const auto& pts = s.curves[m.find_curve(curve)].points;
  double h = 0;
  constexpr int kDense = 4000;
  for (int k = 0; k <= kDense; ++k) {  // the parabola to the polyline
    const Vec3 q = parabola(static_cast<double>(k) / kDense);
    double d = 1e300;
    for (size_t i = 1; i < pts.size(); ++i) d = std::min(d, point_segment(q, pts[i - 1], pts[i]));
    h = std::max(h, d);
  }
  for (const Vec3& p : pts) {  // the polyline's vertices to the parabola (they should lie on it)
    const double s0 = p.y / 100;
    h = std::max(h, distance(p, parabola(s0)));
  }
  return h;
}

TEST(IntersectionsCurved, TwistedFaultAndPlaneCrossOnTheAnalyticParabola) {
  const Model m = resolve_intersections(parse_model(twisted(12.5), "twisted.yaml"));
  ASSERT_EQ(m.intersections.size(), 1u);
  const DerivedIntersection& x = m.intersections[0];
  EXPECT_FALSE(x.exact);
  EXPECT_EQ(x.curve, "horizon|fault");
  EXPECT_NEAR(distance(x.from, parabola(0)), 0, 1e-9);
  EXPECT_NEAR(distance(x.to, parabola(1)), 0, 1e-9);
  EXPECT_EQ(x.from.y, 0.0);  // on the box side y = 0, exactly
  EXPECT_EQ(x.to.y, 100.0);
  EXPECT_LT(x.max_distance_m, 1e-9);
  // Every sample of the derived curve lies on both surfaces: the curve is the cubic through points
  // on both, parametrised by the fault's v, in which this crossing is a quadratic; the cubic
  // reproduces it to rounding.
  const CurveSampling s = sample_curves(m);
  const auto& pts = s.curves[m.find_curve("horizon|fault")].points;
  ASSERT_GE(pts.size(), 9u);
  for (const Vec3& p : pts) {
    EXPECT_NEAR(p.z, 40 + 0.2 * p.y, 1e-9);
    EXPECT_NEAR(p.x, twisted_x(p.y, p.z), 1e-9);
  }
  // Four patches on it: the fault's two parts follow the twisted surface, not a new Coons patch.
  int on = 0;
  for (const auto& p : m.patches) {
    on += std::count(p.curves.begin(), p.curves.end(), m.find_curve("horizon|fault")) > 0;
    if (p.origin == "fault") {
      ASSERT_TRUE(p.within) << p.name;
      const StructuredGrid g = patch_grid(m, s, static_cast<Index>(&p - m.patches.data()));
      for (const Vec3& q : g.points) EXPECT_NEAR(q.x, twisted_x(q.y, q.z), 1e-9) << p.name;
    }
  }
  EXPECT_EQ(on, 4);
}

TEST(IntersectionsCurved, DerivedCurveConvergesAtSecondOrderInTheEdgeLength) {
  // The mesh edges along the curve are chords of the parabola: their distance to it is of order
  // h^2 (h^2 |x''| / 8), so halving h divides it by 4.
  std::vector<double> d;
  for (double h : {12.5, 6.25, 3.125}) {
    const Model m = resolve_intersections(parse_model(twisted(h), "twisted.yaml"));
    d.push_back(hausdorff_to_parabola(m, "horizon|fault"));
  }
  for (size_t k = 1; k < d.size(); ++k) {
    const double order = std::log2(d[k - 1] / d[k]);
    EXPECT_GE(order, 1.8) << d[k - 1] << " -> " << d[k];
  }
  EXPECT_GT(d.back(), 0.0);
}

TEST(IntersectionsCurved, TwistedFaultPlcIsWatertightWithExactVolumesBelowThePlane) {
  const Built b = build(resolve_intersections(parse_model(twisted(12.5), "twisted.yaml")));
  for (const auto& p : b.check.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  ASSERT_EQ(b.plc.region_volume.size(), 4u);
  // The horizon is a plane: what lies below it is 100 * (40 + 60) / 2 * 100 m^3, whatever the fault.
  EXPECT_NEAR(volume_of(b, "lower_west") + volume_of(b, "lower_east"), 500000.0, 1e-12 * 500000);
  EXPECT_NEAR(b.plc.enclosed_volume, 1e6, 1e-12 * 1e6);
  // West of the fault below the plane: the integral of x_f(y, z) over y in [0, 100], z in
  // [0, 40 + 0.2 y]; the PLC's fault is a triangulated saddle, so this holds to its chord error.
  double west = 0;
  constexpr int n = 400;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double y = 100.0 * (i + 0.5) / n, zt = 40 + 0.2 * y, z = zt * (j + 0.5) / n;
      west += twisted_x(y, z) * (100.0 / n) * (zt / n);
    }
  EXPECT_NEAR(volume_of(b, "lower_west"), west, 1e-3 * west);
  EXPECT_EQ(facets_on_first_edge(b, "horizon|fault"), (std::pair<int, size_t>{4, 4}));
}

TEST(IntersectionsCurved, TwistedFaultEndsAtTheHorizon) {
  std::string t = twisted(12.5);
  t.replace(t.find("{cross: [horizon, fault]}"), std::string("{cross: [horizon, fault]}").size(),
            "{surface: fault, ends_at: horizon, keep: [50, 50, 10]}");
  t = regions_replaced(t,
                       "regions:\n  - {name: lower_west, seed: [10, 50, 10]}\n"
                       "  - {name: lower_east, seed: [90, 50, 10]}\n  - {name: upper, seed: [50, 50, 90]}\n");
  const Built b = build(resolve_intersections(parse_model(t, "twisted_ends.yaml")));
  for (const auto& p : b.check.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  ASSERT_EQ(b.plc.region_volume.size(), 3u);
  EXPECT_NEAR(volume_of(b, "upper"), 500000.0, 1e-12 * 500000);
  EXPECT_EQ(facets_on_first_edge(b, "horizon|fault"), (std::pair<int, size_t>{3, 3}));
}

TEST(IntersectionsCurved, TheTwoOrdersOfAPairGiveTheSamePlc) {
  // The fault listed before the horizon: the same crossing, the same PLC points.
  std::string t = twisted(12.5);
  const std::string h = "  - {name: horizon, role: horizon, curves: [h_s, h_n, h_w, h_e]}\n";
  const std::string f = "  - {name: fault, role: fault, curves: [f_s, f_n, b_mid, t_mid]}\n";
  std::string swapped = t;
  swapped.erase(swapped.find(h), h.size());
  swapped.insert(swapped.find(f) + f.size(), h);
  const Built a = build(resolve_intersections(parse_model(t, "a.yaml")));
  const Built b = build(resolve_intersections(parse_model(swapped, "b.yaml")));
  // The facets of the model's surfaces, point for point (the box sides' Steiner points depend on
  // the order in which their curves come, as in CrossGivesFourRegionsAsTheHandMadeModel).
  auto facets = [](const Plc& p) {
    std::vector<std::array<std::array<double, 3>, 3>> v;
    for (size_t tri = 0; tri < p.triangles.size(); ++tri) {
      if (p.surfaces[p.triangle_surface[tri]].name.rfind("side_", 0) == 0) continue;
      std::array<std::array<double, 3>, 3> c;
      for (int k = 0; k < 3; ++k) {
        const Vec3& q = p.points[p.triangles[tri][k]];
        c[k] = {q.x, q.y, q.z};
      }
      std::sort(c.begin(), c.end());
      v.push_back(c);
    }
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(facets(a.plc), facets(b.plc));
  EXPECT_EQ(a.model.intersections[0].curve, "horizon|fault");
  EXPECT_EQ(b.model.intersections[0].curve, "fault|horizon");
  EXPECT_EQ(a.model.intersections[0].from, b.model.intersections[0].from);
}

}  // namespace
}  // namespace sbrm

namespace sbrm {
namespace {

// data/paper/model_auto.yaml: the paper's pinch-outs computed instead of drawn.
std::set<std::pair<std::string, std::string>> neighbours(const Built& b) {
  std::set<std::pair<std::string, std::string>> n;
  for (const auto& r : b.plc.triangle_regions)
    if (r[0] >= 0 && r[1] >= 0 && r[0] != r[1]) {
      auto a = b.plc.region_names[r[0]], c = b.plc.region_names[r[1]];
      if (c < a) std::swap(a, c);
      n.insert({a, c});
    }
  return n;
}

TEST(IntersectionsCurved, PaperAutoHasThePapersRegionsNeighboursAndVolumes) {
  const Built a =
      build(resolve_intersections(read_model(std::string(SBRM_SOURCE_DIR) + "/data/paper/model_auto.yaml")));
  for (const auto& p : a.check.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  const Built h = build(read_model(std::string(SBRM_SOURCE_DIR) + "/data/paper/model.yaml"));
  ASSERT_EQ(a.model.intersections.size(), 2u);
  for (const DerivedIntersection& x : a.model.intersections) {
    EXPECT_EQ(x.rule, IntersectionRuleKind::EndsAt);
    // Within a hundredth of mesh.tolerance of both smooth surfaces, as the fit guarantees (it puts
    // its points closer where the crossing bends at the patches' knot lines).
    EXPECT_LE(x.max_distance_m, 0.01 * a.model.mesh.tolerance) << x.curve;
    // From side y = 0 to side y = 500 (in the order of their (x, y, z)), on the model's curves.
    EXPECT_EQ(std::min(x.from.y, x.to.y), 0.0) << x.curve;
    EXPECT_EQ(std::max(x.from.y, x.to.y), 500.0) << x.curve;
  }
  EXPECT_EQ(a.model.intersections[0].curve, "s4|s6");
  EXPECT_EQ(a.model.intersections[1].curve, "s5|s7");
  EXPECT_EQ(a.plc.region_names, h.plc.region_names);
  EXPECT_EQ(neighbours(a), neighbours(h));
  for (size_t r = 0; r < h.plc.region_volume.size(); ++r)
    EXPECT_NEAR(a.plc.region_volume[r], h.plc.region_volume[r], 0.02 * h.plc.region_volume[r])
        << h.plc.region_names[r];
  // The upper horizon and everything above it are the paper's: R1 to rounding of the facets that
  // the cut adds to s4 and s5 (1e-4 relative).
  EXPECT_NEAR(a.plc.region_volume[1], h.plc.region_volume[1], 1e-4 * h.plc.region_volume[1]);
  EXPECT_NEAR(a.plc.enclosed_volume, h.plc.enclosed_volume, 1e-9 * h.plc.enclosed_volume);
}

}  // namespace
}  // namespace sbrm

namespace sbrm {
namespace {

// ---- erosion rules: {surface: U, removes: above|below, of: [...]}, {stratigraphic: [...]} -------

// Two planar horizons in a 100 m box: h1 z = 30 + 0.4 x (older) and h2 z = 50, crossing exactly
// along x = 50, z = 50.
std::string two_horizons(const std::string& rules, const std::string& regions) {
  return R"(name: two_horizons
box: {x: [0, 100], y: [0, 100], z: [0, 100]}
mesh: {target_edge_length: 12.5}
curves:
  - {name: b_s, degree: 1, control_points: [[0, 0, 0], [100, 0, 0]]}
  - {name: b_n, degree: 1, control_points: [[0, 100, 0], [100, 100, 0]]}
  - {name: b_w, degree: 1, control_points: [[0, 0, 0], [0, 100, 0]]}
  - {name: b_e, degree: 1, control_points: [[100, 0, 0], [100, 100, 0]]}
  - {name: t_s, degree: 1, control_points: [[0, 0, 100], [100, 0, 100]]}
  - {name: t_n, degree: 1, control_points: [[0, 100, 100], [100, 100, 100]]}
  - {name: t_w, degree: 1, control_points: [[0, 0, 100], [0, 100, 100]]}
  - {name: t_e, degree: 1, control_points: [[100, 0, 100], [100, 100, 100]]}
  - {name: h1_s, degree: 1, control_points: [[0, 0, 30], [100, 0, 70]]}
  - {name: h1_n, degree: 1, control_points: [[0, 100, 30], [100, 100, 70]]}
  - {name: h1_w, degree: 1, control_points: [[0, 0, 30], [0, 100, 30]]}
  - {name: h1_e, degree: 1, control_points: [[100, 0, 70], [100, 100, 70]]}
  - {name: h2_s, degree: 1, control_points: [[0, 0, 50], [100, 0, 50]]}
  - {name: h2_n, degree: 1, control_points: [[0, 100, 50], [100, 100, 50]]}
  - {name: h2_w, degree: 1, control_points: [[0, 0, 50], [0, 100, 50]]}
  - {name: h2_e, degree: 1, control_points: [[100, 0, 50], [100, 100, 50]]}
patches:
  - {name: bottom, role: bottom, curves: [b_s, b_n, b_w, b_e]}
  - {name: h1, role: horizon, curves: [h1_s, h1_n, h1_w, h1_e]}
  - {name: h2, role: horizon, curves: [h2_s, h2_n, h2_w, h2_e]}
  - {name: top, role: top, curves: [t_s, t_n, t_w, t_e]}
intersections:
)" + rules +
         "\nregions:\n" + regions;
}

TEST(IntersectionsErosion, YoungerErodesOlderInTheStratigraphicOrder) {
  // h2 younger: h1 ends at h2 and keeps its part below it (x < 50).
  const std::string regions =
      "  - {name: below, seed: [80, 50, 20]}\n  - {name: wedge, seed: [10, 50, 45]}\n  - {name: above, seed: "
      "[50, 50, 80]}\n";
  for (const std::string rule :
       {"  - {stratigraphic: [h1, h2]}", "  - {surface: h2, removes: above, of: [h1]}"}) {
    const Built b = build(resolve_intersections(parse_model(two_horizons(rule, regions), "erosion.yaml")));
    for (const auto& p : b.check.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
    ASSERT_EQ(b.model.intersections.size(), 1u) << rule;
    EXPECT_EQ(b.model.intersections[0].surface_a, "h1");
    EXPECT_EQ(b.model.intersections[0].rule, IntersectionRuleKind::EndsAt);
    EXPECT_EQ(b.model.intersections[0].from, (Vec3{50, 0, 50}));
    // below: under h1 west of 50 and under h2 east of it; wedge: between them west of 50.
    EXPECT_NEAR(volume_of(b, "below"), 450000.0, 1e-12 * 450000) << rule;
    EXPECT_NEAR(volume_of(b, "wedge"), 50000.0, 1e-12 * 50000) << rule;
    EXPECT_NEAR(volume_of(b, "above"), 500000.0, 1e-12 * 500000) << rule;
  }
}

TEST(IntersectionsErosion, RemovesBelowKeepsThePartAbove) {
  const std::string regions =
      "  - {name: below, seed: [50, 50, 20]}\n  - {name: wedge, seed: [90, 50, 55]}\n  - {name: above, seed: "
      "[20, 50, 80]}\n";
  const Built b = build(resolve_intersections(parse_model(
      two_horizons("  - {surface: h2, removes: below, of: [h1, bottom, top]}", regions), "below.yaml")));
  for (const auto& p : b.check.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  EXPECT_NEAR(volume_of(b, "below"), 500000.0, 1e-12 * 500000);
  EXPECT_NEAR(volume_of(b, "wedge"), 50000.0, 1e-12 * 50000);
  EXPECT_NEAR(volume_of(b, "above"), 450000.0, 1e-12 * 450000);
  // bottom and top are listed but never cross h2: no error for an erosion rule's pair.
  EXPECT_EQ(b.model.intersections.size(), 1u);
}

TEST(IntersectionsErosion, AnOwnRuleWinsOverTheStratigraphicDefault) {
  const std::string regions =
      "  - {name: below, seed: [50, 50, 10]}\n  - {name: above, seed: [50, 50, 90]}\n"
      "  - {name: west, seed: [10, 50, 45]}\n  - {name: east, seed: [90, 50, 55]}\n";
  const Model m = resolve_intersections(
      parse_model(two_horizons("  - {stratigraphic: [h1, h2]}\n  - {cross: [h1, h2]}", regions), "own.yaml"));
  ASSERT_EQ(m.intersections.size(), 1u);
  EXPECT_EQ(m.intersections[0].rule, IntersectionRuleKind::Cross);
}

TEST(IntersectionsErosion, AVerticalSurfaceHasNoBelowAndIsRefused) {
  // crossing_pair_auto.yaml: the fault x = 50 is vertical; "the horizon ends at the fault, below it"
  // means nothing.
  const Model m = parse_model(variant({{kRule, "  - {stratigraphic: [horizon, fault]}"}}), "vertical.yaml");
  try {
    resolve_intersections(m);
    FAIL() << "accepted";
  } catch (const InvalidInput& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_THAT(e.diagnostics()[0].message, HasSubstr("'fault' is vertical where 'horizon' crosses it"));
    EXPECT_THAT(e.diagnostics()[0].message, HasSubstr("keep: [x, y, z]"));
    EXPECT_EQ(e.diagnostics()[0].where.file, "vertical.yaml");
  }
}

TEST(IntersectionsErosion, PaperAutoByTheStratigraphicOrderIsTheSameModel) {
  // model_auto.yaml's two ends_at rules are what "s4 and s5 erode s6 and s7" says.
  std::string t = source("data/paper/model_auto.yaml");
  const std::string a = "  - {surface: s6, ends_at: s4, keep: [500, 100, 100]}";
  const std::string b = "  - {surface: s7, ends_at: s5, keep: [950, 100, 150]}";
  ASSERT_NE(t.find(a), std::string::npos);
  ASSERT_NE(t.find(b), std::string::npos);
  std::string strat = t;
  strat.replace(strat.find(a), a.size(), "  - {stratigraphic: [s6, s7, s3, s4, s5]}");
  strat.erase(strat.find(b), b.size());
  const Built x = build(resolve_intersections(parse_model(t, "explicit.yaml")));
  const Built y = build(resolve_intersections(parse_model(strat, "strat.yaml")));
  for (const auto& p : y.check.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  EXPECT_EQ(x.plc.points, y.plc.points);
  EXPECT_EQ(x.plc.triangles, y.plc.triangles);
  EXPECT_EQ(x.plc.region_volume, y.plc.region_volume);
}

TEST(IntersectionsErosion, RuleMistakesAreLocated) {
  const std::string regions = "  - {name: r, seed: [50, 50, 10]}\n";
  struct Case {
    std::string rule, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"  - {stratigraphic: [h1]}", "at least two patches"},
           {"  - {stratigraphic: [h1, h1]}", "'h1' twice"},
           {"  - {stratigraphic: [h1, h3]}", "patch 'h3' does not exist"},
           {"  - {surface: h2, removes: sideways, of: [h1]}", "removes"},
           {"  - {surface: h2, removes: above}", "of"},
           {"  - {surface: h2, removes: above, of: [h2]}", "cannot remove a part of itself"},
           {"  - {stratigraphic: [h1, h2], keep: [1, 1, 1]}", "does not belong to a stratigraphic rule"},
       }) {
    try {
      parse_model(two_horizons(c.rule, regions), "rules.yaml");
      ADD_FAILURE() << "accepted: " << c.rule;
    } catch (const InvalidInput& e) {
      EXPECT_THAT(e.diagnostics().front().str(), HasSubstr(c.expected)) << c.rule;
      EXPECT_GE(e.diagnostics().front().where.line, 24) << c.rule;
    }
  }
}

}  // namespace
}  // namespace sbrm

namespace sbrm {
namespace {

TEST(IntersectionsCurved, TheHalfKeptIsJudgedAtTheCrossingNotAtAFarEdge) {
  // data/sweeps/regressions/auto_a10_v2_kept_stub.yaml: s6's west stub must go (it lies above s4).
  const Built b = build(resolve_intersections(
      read_model(std::string(SBRM_SOURCE_DIR) + "/data/sweeps/regressions/auto_a10_v2_kept_stub.yaml")));
  for (const auto& p : b.check.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  std::set<std::string> names;
  for (const auto& p : b.model.patches) names.insert(p.name);
  EXPECT_EQ(names.count("s6:1"), 0u);
  EXPECT_EQ(names.count("s6:2"), 1u);
  EXPECT_EQ(names.count("s7:1"), 0u);
  EXPECT_EQ(b.plc.region_volume.size(), 4u);
}

}  // namespace
}  // namespace sbrm

namespace sbrm {
namespace {

TEST(IntersectionsCurved, TangentSurfacesAreRefusedAsTangent) {
  // h1 bulges up to touch the plane h2 (z = 50) along x = 50 without crossing it: a rule for the
  // pair is refused, and the message says where they touch.
  std::string t = two_horizons("  - {cross: [h1, h2]}", "  - {name: r, seed: [50, 50, 10]}\n");
  const std::string s_old = "{name: h1_s, degree: 1, control_points: [[0, 0, 30], [100, 0, 70]]}";
  const std::string n_old = "{name: h1_n, degree: 1, control_points: [[0, 100, 30], [100, 100, 70]]}";
  const std::string e_old = "{name: h1_e, degree: 1, control_points: [[100, 0, 70], [100, 100, 70]]}";
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {s_old, "{name: h1_s, degree: 2, control_points: [[0, 0, 30], [50, 0, 70], [100, 0, 30]]}"},
           {n_old, "{name: h1_n, degree: 2, control_points: [[0, 100, 30], [50, 100, 70], [100, 100, 30]]}"},
           {e_old, "{name: h1_e, degree: 1, control_points: [[100, 0, 30], [100, 100, 30]]}"}}) {
    ASSERT_NE(t.find(from), std::string::npos) << from;
    t.replace(t.find(from), from.size(), to);
  }
  try {
    resolve_intersections(parse_model(t, "tangent.yaml"));
    FAIL() << "a tangent pair was resolved";
  } catch (const InvalidInput& e) {
    ASSERT_FALSE(e.diagnostics().empty());
    const Diagnostic& d = e.diagnostics()[0];
    EXPECT_THAT(d.message, HasSubstr("tangent"));
    EXPECT_THAT(d.message, HasSubstr("'h1'"));
    EXPECT_EQ(d.where.file, "tangent.yaml");
  }
}

}  // namespace
}  // namespace sbrm
