#include "meshing/plc.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "meshing/curve_sampling.hpp"
#include "meshing/exact_predicates.hpp"
#include "meshing/plc_check.hpp"
#include "meshing/surface_assembly.hpp"
#include "meshing/wells.hpp"

namespace sbrm {
namespace {

struct Built {
  Model model;
  SurfaceMesh surface;
  Plc plc;
};

Built build(const std::string& rel) {
  Built b;
  b.model = read_model(std::string(SBRM_SOURCE_DIR) + "/" + rel);
  b.surface = build_surface_mesh(b.model, sample_curves(b.model));
  b.plc = build_plc(b.model, b.surface);
  return b;
}

class ExampleModels : public ::testing::TestWithParam<const char*> {};

TEST_P(ExampleModels, PassesTheCheck) {
  const Built b = build(GetParam());
  const PlcCheckResult r = check_plc(b.plc, b.model.mesh.tolerance);
  for (const auto& p : r.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  EXPECT_TRUE(r.ok());
  EXPECT_GT(r.pairs_tested, b.plc.triangles.size());
}

// Every edge of the outer boundary (triangles with the outside on one side) is shared by exactly
// two outer facets; every region's bounding facets form a closed surface (each edge used an even
// number of times by the region's facet sides).
TEST_P(ExampleModels, OuterBoundaryAndRegionsAreClosed) {
  const Built b = build(GetParam());
  const Plc& plc = b.plc;
  std::map<std::pair<Index, Index>, int> outer;
  std::vector<std::map<std::pair<Index, Index>, int>> region(plc.seeds.size());
  for (size_t t = 0; t < plc.triangles.size(); ++t) {
    const auto& v = plc.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const auto e = std::minmax(v[k], v[(k + 1) % 3]);
      for (int side = 0; side < 2; ++side) {
        const int r = plc.triangle_regions[t][side];
        ASSERT_NE(r, kNoRegion) << "a facet side in no region";
        if (r == kOutside)
          ++outer[e];
        else
          ++region[r][e];
      }
    }
  }
  ASSERT_FALSE(outer.empty());
  for (const auto& [e, n] : outer) EXPECT_EQ(n, 2) << "outer edge " << e.first << "-" << e.second;
  for (size_t r = 0; r < region.size(); ++r) {
    ASSERT_FALSE(region[r].empty()) << "region " << r << " has no facets";
    for (const auto& [e, n] : region[r])
      EXPECT_EQ(n % 2, 0) << "region " << r << " edge " << e.first << "-" << e.second;
  }
}

TEST_P(ExampleModels, RegionVolumesSumToTheEnclosedVolume) {
  const Built b = build(GetParam());
  double sum = 0;
  for (double v : b.plc.region_volume) {
    EXPECT_GT(v, 0);
    sum += v;
  }
  EXPECT_NEAR(sum, b.plc.enclosed_volume, 1e-12 * b.plc.enclosed_volume);
  EXPECT_EQ(b.plc.num_cells, static_cast<int>(b.plc.seeds.size()));
}

TEST_P(ExampleModels, SharedCurvePointsAreOnePoint) {
  // Each curve's samples are single points of the surface mesh, used by every surface on them.
  const Built b = build(GetParam());
  for (size_t c = 0; c < b.model.curves.size(); ++c) {
    const auto& ids = b.surface.curve_points[c];
    EXPECT_EQ(std::set<Index>(ids.begin(), ids.end()).size(), ids.size()) << b.model.curves[c].name;
  }
}

INSTANTIATE_TEST_SUITE_P(Plc, ExampleModels,
                         ::testing::Values("data/paper/model.yaml", "data/examples/layered_box.yaml",
                                           "data/examples/crossing_pair.yaml"));

TEST(Plc, CrossingPairHasExactRegionVolumesAndAnXJunction) {
  const Built b = build("data/examples/crossing_pair.yaml");
  ASSERT_EQ(b.plc.region_volume.size(), 4u);
  for (double v : b.plc.region_volume) EXPECT_NEAR(v, 250000.0, 1e-9 * 250000);
  EXPECT_NEAR(b.plc.enclosed_volume, 1e6, 1e-9 * 1e6);
  // Every edge of x_line bounds four patches (horizon west/east, fault lower/upper).
  const Index xl = b.model.find_curve("x_line");
  const auto& ids = b.surface.curve_points[xl];
  ASSERT_GE(ids.size(), 2u);
  std::set<int> surfaces;
  int facets = 0;
  for (size_t t = 0; t < b.plc.triangles.size(); ++t) {
    const auto& v = b.plc.triangles[t];
    int on = 0;
    for (Index p : v) on += (p == ids[0] || p == ids[1]);
    if (on == 2) {
      ++facets;
      surfaces.insert(b.plc.triangle_surface[t]);
    }
  }
  EXPECT_EQ(facets, 4);
  EXPECT_EQ(surfaces.size(), 4u);
}

TEST(Plc, PaperModelYJunctionsAndWedges) {
  const Built b = build("data/paper/model.yaml");
  // c12 bounds s3, s4 and s6: three patch facets on each of its edges.
  const auto& ids = b.surface.curve_points[b.model.find_curve("c12")];
  for (size_t i = 0; i + 1 < ids.size(); ++i) {
    int facets = 0;
    for (const auto& v : b.plc.triangles) {
      int on = 0;
      for (Index p : v) on += (p == ids[i] || p == ids[i + 1]);
      facets += on == 2;
    }
    EXPECT_EQ(facets, 3) << "edge " << i;
  }
  // Four regions, the wedges the smallest.
  ASSERT_EQ(b.plc.region_volume.size(), 4u);
  EXPECT_LT(b.plc.region_volume[3], b.plc.region_volume[2]);
  EXPECT_LT(b.plc.region_volume[2], b.plc.region_volume[0]);
}

// A box [0, 2] x [0, 1] x [0, 2] in three regions, extruded along y from this profile in x-z:
// a horizon at z = 1 in two parts, west and east of J = (1, 1), and a fault from J down to
// B1 = (0.5, 0) on the bottom. West (0.75 m^3) and east (1.25 m^3) of the fault below the horizon,
// upper (2 m^3) above it. The seeds lie exactly over or under the junction edges: a vertical line
// through them meets three facets at once (the horizon's two and the fault at J; the bottom's two
// and the fault at B1), of which only some bound the seed's cell.
struct Junction {
  Model model;
  SurfaceMesh surface;
};
Junction y_junction(const std::vector<Vec3>& seeds) {
  Junction j;
  Model& m = j.model;
  m.box = {{0, 0, 0}, {2, 1, 2}};
  const char* names[] = {"west", "east", "upper"};
  for (size_t r = 0; r < seeds.size(); ++r) {
    RegionDef rd;
    rd.name = names[r];
    rd.seed = seeds[r];
    m.regions.push_back(rd);
  }
  SurfaceMesh& sm = j.surface;
  // Profile points: B0 B1 B2 (bottom), H0 J H2 (horizon), T0 T2 (top); point 2v at y = 0, 2v + 1 at y = 1.
  enum { B0, B1, B2, H0, J, H2, T0, T2 };
  const double px[] = {0, 0.5, 2, 0, 1, 2, 0, 2}, pz[] = {0, 0, 0, 1, 1, 1, 2, 2};
  for (int v = 0; v < 8; ++v)
    for (double y : {0.0, 1.0}) sm.points.push_back({px[v], y, pz[v]});
  const char* surfaces[] = {"bottom",    "horizon_west", "horizon_east", "fault",    "top",
                            "side_xmin", "side_xmax",    "side_ymin",    "side_ymax"};
  for (int s = 0; s < 9; ++s)
    sm.surfaces.push_back({surfaces[s], s < 5 ? SurfaceKind::Patch : SurfaceKind::Side, s});
  auto quad = [&](int u, int w, int s) {
    sm.quads.push_back({2 * u, 2 * w, 2 * w + 1, 2 * u + 1});
    sm.quad_surface.push_back(s);
  };
  quad(B0, B1, 0), quad(B1, B2, 0), quad(H0, J, 1), quad(J, H2, 2), quad(J, B1, 3), quad(T0, T2, 4);
  quad(B0, H0, 5), quad(H0, T0, 5), quad(B2, H2, 6), quad(H2, T2, 6);
  const int tris[][3] = {{B0, B1, J}, {B0, J, H0}, {B1, B2, H2}, {B1, H2, J},
                         {H0, J, T0}, {J, T2, T0}, {J, H2, T2}};
  for (const auto& t : tris)
    for (int y = 0; y < 2; ++y) {
      sm.tris.push_back({2 * t[0] + y, 2 * t[1] + y, 2 * t[2] + y});
      sm.tri_surface.push_back(7 + y);
    }
  // The sides' facets face out (build_plc takes their normals' side as the outside).
  const Vec3 out[] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}};
  auto faces_in = [&](const Vec3& a, const Vec3& b, const Vec3& c, int s) {
    return s >= 5 && dot(cross(b - a, c - a), out[s - 5]) < 0;
  };
  for (size_t q = 0; q < sm.quads.size(); ++q) {
    auto& v = sm.quads[q];
    if (faces_in(sm.points[v[0]], sm.points[v[1]], sm.points[v[2]], sm.quad_surface[q]))
      std::swap(v[1], v[3]);
  }
  for (size_t t = 0; t < sm.tris.size(); ++t) {
    auto& v = sm.tris[t];
    if (faces_in(sm.points[v[0]], sm.points[v[1]], sm.points[v[2]], sm.tri_surface[t])) std::swap(v[1], v[2]);
  }
  return j;
}

TEST(Plc, SeedsOverAndUnderJunctionEdgesFindTheirCells) {
  const std::vector<Vec3> seeds = {{0.5, 0.3, 0.4}, {1, 0.3, 0.6}, {1, 0.3, 1.5}};
  const Junction j = y_junction(seeds);
  const Plc plc = build_plc(j.model, j.surface);
  for (const auto& p : plc.problems) ADD_FAILURE() << to_string(p.kind) << ": " << p.message;
  EXPECT_EQ(plc.num_cells, 3);
  ASSERT_EQ(plc.region_volume.size(), 3u);
  EXPECT_NEAR(plc.region_volume[0], 0.75, 1e-12);
  EXPECT_NEAR(plc.region_volume[1], 1.25, 1e-12);
  EXPECT_NEAR(plc.region_volume[2], 2.0, 1e-12);
  EXPECT_TRUE(check_plc(plc, j.model.mesh.tolerance).ok());
  const double tol = j.model.mesh.tolerance;
  for (int r = 0; r < 3; ++r) EXPECT_EQ(region_at(plc, seeds[r], tol), r) << "seed " << r;
  // Over and under the junction edges, also where the quads' diagonals (x = y in the horizon's
  // west part and the bottom's) cross them.
  for (double y : {0.3, 0.5, 0.75, 1.0 / 3}) {
    EXPECT_EQ(region_at(plc, {1, y, 0.9}, tol), 1) << y;          // under J: east of the fault
    EXPECT_EQ(region_at(plc, {1, y, 1.1}, tol), 2) << y;          // over J
    EXPECT_EQ(region_at(plc, {0.5, y, 0.1}, tol), 0) << y;        // over B1: west of the fault
    EXPECT_EQ(region_at(plc, {0.5, y, 1.9}, tol), 2) << y;        // over the fault's foot, above the horizon
    EXPECT_EQ(region_at(plc, {0.75, y, 0.6}, tol), 0) << y;       // over the fault: west of it
    EXPECT_EQ(region_at(plc, {0.75, y, 0.4}, tol), 1) << y;       // under it: east
    EXPECT_EQ(region_at(plc, {0, y, 0.5}, tol), kNoRegion) << y;  // on the side x = 0 (vertical)
    EXPECT_EQ(region_at(plc, {2, y, 1.5}, tol), kNoRegion) << y;  // on the side x = 2
    EXPECT_EQ(region_at(plc, {1, y, 1}, tol), kNoRegion) << y;    // on J
    EXPECT_EQ(region_at(plc, {0.75, y, 0.5}, tol), kNoRegion) << y;  // on the fault
  }
  EXPECT_EQ(region_at(plc, {3, 0.5, 1}, tol), kOutside);
  // On the vertical sides y = 0 and y = 1, over the junctions' ends too: on a surface.
  for (double y : {0.0, 1.0})
    for (const Vec3& p : {Vec3{1, y, 0.9}, Vec3{0.5, y, 0.1}, Vec3{0.25, y, 0.5}})
      EXPECT_EQ(region_at(plc, p, tol), kNoRegion) << p.x << " " << p.y << " " << p.z;
}

TEST(Plc, AWellThroughAJunctionEdgeCrossesItOnce) {
  // A vertical well through J, where the horizon's two parts and the fault meet: one crossing,
  // inserted on the edge (its three facets split), the well above it in the upper region and
  // below it east of the fault.
  Junction j = y_junction({{0.25, 0.5, 0.5}, {1.5, 0.5, 0.5}, {1, 0.5, 1.5}});
  WellDef w;
  w.name = "W";
  w.polyline = {{1, 0.4, 1.8}, {1, 0.4, 0.2}};
  j.model.wells.push_back(w);
  j.model.mesh.well_spacing = 0.2;
  Plc plc = build_plc(j.model, j.surface);
  ASSERT_TRUE(plc.problems.empty());
  const size_t facets = plc.triangles.size();
  const PlacedWells placed = place_wells(j.model, plc);
  EXPECT_EQ(placed.crossings, 1u);
  EXPECT_EQ(plc.triangles.size(), facets + 3);
  EXPECT_TRUE(check_plc(plc, j.model.mesh.tolerance).ok());
  ASSERT_EQ(placed.nodes.size(), 1u);
  int on_surface = 0;
  for (const WellNode& n : placed.nodes[0]) {
    if (n.surface >= 0) {
      ++on_surface;
      EXPECT_EQ(n.position, (Vec3{1, 0.4, 1}));
      continue;
    }
    EXPECT_EQ(region_at(plc, n.position, j.model.mesh.tolerance), n.position.z > 1 ? 2 : 1) << n.position.z;
  }
  EXPECT_EQ(on_surface, 1);
}

TEST(Plc, AWellThroughAVertexOrADiagonalCrossesOnce) {
  // Crossings decided exactly: a trajectory point on the horizon (both segments meet it there),
  // and a trajectory through the diagonal of a horizon quad (both triangles meet it there).
  for (const std::vector<Vec3>& path : {std::vector<Vec3>{{0.25, 0.3, 1.5}, {0.25, 0.3, 1}, {0.25, 0.3, 0.5}},
                                        std::vector<Vec3>{{0.25, 0.25, 1.5}, {0.25, 0.25, 0.5}}}) {
    Junction j = y_junction({{0.1, 0.5, 0.5}, {1.5, 0.5, 0.5}, {1, 0.5, 1.5}});
    WellDef w;
    w.name = "W";
    w.polyline = path;
    j.model.wells.push_back(w);
    j.model.mesh.well_spacing = 0.2;
    Plc plc = build_plc(j.model, j.surface);
    const PlacedWells placed = place_wells(j.model, plc);
    EXPECT_EQ(placed.crossings, 1u) << path[0].y;
    EXPECT_TRUE(check_plc(plc, j.model.mesh.tolerance).ok());
  }
}

TEST(Plc, SeedOnAVerticalFacetIsOnTheSurface) {
  // The vertical line through the seed runs in the side x = 2: no distance along it, yet on it.
  const Junction j = y_junction({{0.25, 0.5, 0.5}, {2, 0.5, 0.5}, {1, 0.5, 1.5}});
  const Plc plc = build_plc(j.model, j.surface);
  ASSERT_FALSE(plc.problems.empty());
  EXPECT_EQ(plc.problems[0].kind, PlcProblemKind::SeedOnSurface);
  EXPECT_NE(plc.problems[0].message.find("region 'east': seed (2, 0.5, 0.5) lies on surface 'side_xmax'"),
            std::string::npos)
      << plc.problems[0].message;
}

TEST(Plc, SeedOnAJunctionEdgeIsOnTheSurface) {
  const Junction j = y_junction({{0.25, 0.5, 0.5}, {1.5, 0.5, 0.5}, {1, 0.5, 1}});
  const Plc plc = build_plc(j.model, j.surface);
  ASSERT_FALSE(plc.problems.empty());
  EXPECT_EQ(plc.problems[0].kind, PlcProblemKind::SeedOnSurface);
  EXPECT_NE(plc.problems[0].message.find("region 'upper': seed (1, 0.5, 1) lies on surface"),
            std::string::npos)
      << plc.problems[0].message;
}

TEST(ExactPredicates, SignsAndPerturbation) {
  const Vec3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  EXPECT_EQ(exact::orientation(o, x, y, z), 1);  // on the side of the normal (x - o) x (y - o)
  EXPECT_EQ(exact::orientation(o, y, x, z), -1);
  EXPECT_EQ(exact::orientation(o, x, y, {0.3, 0.7, 0}), 0);
  EXPECT_EQ(exact::coplanar_orientation(o, x, y, {5, 1e-300, 0}), 1);  // same side of line o-x as y
  EXPECT_EQ(exact::coplanar_orientation(o, x, y, {5, -1e-300, 0}), -1);
  EXPECT_EQ(exact::coplanar_orientation(o, x, y, {5, 0, 0}), 0);
  EXPECT_TRUE(exact::collinear(o, x, {0.1, 0, 0}));
  EXPECT_EQ(exact::orientation_xy(o, x, {0, 1, -7}), 1);
  // 0.1 + 0.2 != 0.3 in doubles: the exact answer for the doubles given, not for the decimals.
  EXPECT_NE(exact::orientation_xy(o, {0.1, 0.1, 0}, {0.1 + 0.2, 0.3, 0}), 0);
  EXPECT_TRUE(exact::segment_meets_triangle({0.5, 0.5, -1}, {0.5, 0.5, 1}, o, x, y));  // through an edge
  EXPECT_TRUE(exact::segment_meets_triangle({0, 0, 0}, {0, 0, 1}, o, x, y));           // from a corner
  EXPECT_FALSE(exact::segment_meets_triangle({0.5, 0.5 + 1e-16, -1}, {0.5, 0.5 + 1e-16, 1}, o, x, y));
  // Vertical distances from s = (0.5, 0.5, 0): a horizontal plane at z = 1 and one through
  // (0.5, 0.5, 1) rising in x: equal over s, the perturbation in +x prefers the horizontal one.
  const Vec3 s{0.5, 0.5, 0};
  const exact::Triangle flat{{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}},
      rising{{{0, 0, 0.5}, {1, 0, 1.5}, {0, 1, 0.5}}};
  EXPECT_EQ(exact::compare_vertical_distance(s, flat, rising, 0, 0), 0);
  EXPECT_EQ(exact::compare_vertical_distance(s, flat, rising, 1, 1), -1);
  EXPECT_EQ(exact::compare_vertical_distance(s, flat, rising, -1, 1), 1);
  EXPECT_EQ(exact::vertical_distance(s, rising), 1.0);
}

TEST(Plc, QuadNonPlanarity) {
  EXPECT_DOUBLE_EQ(quad_nonplanarity({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}), 0.0);
  // Corners at z = +h, -h, +h, -h: distance h from the mid plane, diagonal sqrt(2 + 4h^2).
  const double h = 0.1;
  EXPECT_NEAR(quad_nonplanarity({0, 0, h}, {1, 0, -h}, {1, 1, h}, {0, 1, -h}), h / std::sqrt(2.0), 1e-15);
}

}  // namespace
}  // namespace sbrm
