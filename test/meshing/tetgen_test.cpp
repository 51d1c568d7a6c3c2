#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/quality.hpp"
#include "meshing/conformity.hpp"
#include "meshing/curve_sampling.hpp"
#include "meshing/surface_assembly.hpp"
#include "meshing/tetgen_backend.hpp"
#include "meshing/wells.hpp"
#include "test/meshing/unit_cube_plc.hpp"

namespace sbrm {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Plc model_plc(const Model& m) { return build_plc(m, build_surface_mesh(m, sample_curves(m))); }
Model load(const char* rel) { return read_model(std::string(SBRM_SOURCE_DIR) + "/" + rel); }

// A unit box as 12 triangles (outward) plus extra triangles given as point triples.
Plc box_plc(const std::vector<std::array<Vec3, 3>>& extra, const std::vector<std::string>& names) {
  Plc p = test::unit_cube_plc("box");
  for (size_t e = 0; e < extra.size(); ++e) {
    const Index base = static_cast<Index>(p.points.size());
    for (const Vec3& v : extra[e]) p.points.push_back(v);
    p.triangles.push_back({base, base + 1, base + 2});
    p.surfaces.push_back({names[e], SurfaceKind::Patch, static_cast<Index>(e)});
    p.triangle_surface.push_back(static_cast<int>(e) + 1);
    p.triangle_facet.push_back(static_cast<Index>(p.triangles.size()) - 1);
  }
  p.seeds = {{0.1, 0.1, 0.1}};
  p.region_names = {"inside"};
  return p;
}

TEST(Tetgen, SelfIntersectingPlcGivesOurErrorNotAnExit) {
  // Two internal facets crossing each other, passed around our check on purpose. The installed
  // TetGen must not end this process (no exit()): it throws its code 3 or, as Debian's 1.5 does,
  // crashes on its error path inside the forked child. Either way our error names the surfaces.
  const Plc p = box_plc({{Vec3{0.2, 0.2, 0.5}, Vec3{0.8, 0.2, 0.5}, Vec3{0.5, 0.8, 0.5}},
                         {Vec3{0.5, 0.1, 0.3}, Vec3{0.5, 0.9, 0.3}, Vec3{0.5, 0.5, 0.8}}},
                        {"horizon", "fault"});
  try {
    tetgen_mesh(p, {}, {});
    FAIL() << "expected MeshingFailed";
  } catch (const MeshingFailed& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr("surfaces 'horizon' and 'fault' intersect"));
    // The failure as values: TetGen's code 3 when it threw, the signal when its error path crashed.
    EXPECT_EQ(e.kind(), FailureKind::Mesher);
    EXPECT_TRUE((e.code() == 3 && e.signal() == 0) || (e.code() == 0 && e.signal() != 0))
        << "code " << e.code() << ", signal " << e.signal();
  }
}

TEST(Tetgen, ACrashInsideTetGenBecomesAnError) {
  // A facet that pierces the box's top face with a vertex outside the box: TetGen fails; the
  // guard turns its crash or its code into MeshingFailed and names the facet's surface.
  const Plc p = box_plc({{Vec3{0.3, 0.3, 0.5}, Vec3{0.7, 0.4, 0.5}, Vec3{0.5, 0.6, 1.5}}}, {"blade"});
  EXPECT_THAT([&] { tetgen_mesh(p, {}, {}); }, ThrowsMessage<MeshingFailed>(HasSubstr("'blade'")));
}

TEST(Tetgen, TimeLimitStopsTheRun) {
  const Model m = load("data/paper/model.yaml");
  TetgenOptions o;
  o.time_limit_s = 1e-3;
  EXPECT_THAT([&] { tetgen_mesh(model_plc(m), {}, o); },
              ThrowsMessage<MeshingFailed>(HasSubstr("did not finish within the time limit")));
}

TEST(Tetgen, CrossingPairIsMeshedExactly) {
  const Model m = load("data/examples/crossing_pair.yaml");
  const Plc plc = model_plc(m);
  const TetgenRun run = tetgen_mesh(plc, {}, {});
  EXPECT_EQ(run.switches, "pq1.5/10AQ");
  check_invariants(run.mesh);
  const MeshQuality q = measure_quality(run.mesh);
  ASSERT_EQ(q.regions.size(), 4u);
  for (const auto& r : q.regions) {
    EXPECT_GT(r.tets, 0u) << r.name;
    EXPECT_NEAR(r.volume, 250000.0, 1e-9 * 250000.0) << r.name;
  }
  EXPECT_GT(q.dihedral_min, 0.5);
  const Conformity c = boundary_conformity(plc, run.mesh, 1e-6);
  EXPECT_TRUE(c.ok()) << c.max_area_rel_error;
}

TEST(Tetgen, WellsAreMeshNodesAtTheirSpacing) {
  const Model m = load("data/examples/layered_box.yaml");
  Plc plc = model_plc(m);
  const size_t plc_points_before = plc.points.size();
  const PlacedWells w = place_wells(m, plc);
  ASSERT_EQ(w.nodes.size(), 2u);
  EXPECT_GT(plc.points.size(), plc_points_before);  // the crossings became surface vertices
  TetgenExtras x;
  x.points = w.extra_points;
  x.point_well = w.extra_point_well;
  x.point_size = well_sizing(plc, w, m.well_spacing(), 0.5, m.edge_length());
  const TetgenRun run = tetgen_mesh(plc, x, {});
  check_invariants(run.mesh);
  const double spacing = m.well_spacing();
  for (size_t k = 0; k < w.nodes.size(); ++k) {
    ASSERT_GE(w.nodes[k].size(), 2u);
    for (size_t i = 0; i < w.nodes[k].size(); ++i) {
      const WellNode& n = w.nodes[k][i];
      ASSERT_GE(n.point, 0);
      EXPECT_EQ(run.mesh.points[n.point], n.position);  // the node is a mesh node, unmoved
      if (n.surface < 0) {
        EXPECT_EQ(run.mesh.point_well[n.point], static_cast<int>(k));
      }
      if (i > 0) {
        EXPECT_LE(distance(w.nodes[k][i - 1].position, n.position), spacing * (1 + 1e-9));
      }
    }
  }
  // The injector is vertical through the whole formation: its nodes cross the horizon.
  int on_surface = 0;
  for (const auto& n : w.nodes[0]) on_surface += n.surface >= 0;
  EXPECT_GE(on_surface, 3);  // bottom, horizon, top
  // The mesh is refined around the wells: edges at well nodes are shorter than on average.
  std::vector<double> at_well, all;
  for (const auto& t : run.mesh.tets)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double l = distance(run.mesh.points[t[i]], run.mesh.points[t[j]]);
        all.push_back(l);
        if (run.mesh.point_well[t[i]] != kNone || run.mesh.point_well[t[j]] != kNone) at_well.push_back(l);
      }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double e : v) s += e;
    return s / v.size();
  };
  ASSERT_FALSE(at_well.empty());
  EXPECT_LT(mean(at_well), mean(all));
  EXPECT_LT(mean(at_well), 1.5 * spacing);
  // Exact volumes survive the facet splits.
  const MeshQuality q = measure_quality(run.mesh);
  for (const auto& r : q.regions)
    EXPECT_NEAR(r.volume, plc.region_volume[r.id], 1e-9 * plc.region_volume[r.id]);
  EXPECT_TRUE(boundary_conformity(plc, run.mesh, 1e-6).ok());
}

}  // namespace
}  // namespace sbrm
