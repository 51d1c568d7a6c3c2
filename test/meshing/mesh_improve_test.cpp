// The improvement stage: what it keeps exactly (volumes, fixed points, surfaces, orientation) and
// that it makes the worst tets better, on TetGen meshes of the unit cube and of the example models.

#include "meshing/mesh_improve.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "core/model.hpp"
#include "core/quality.hpp"
#include "meshing/conformity.hpp"
#include "meshing/curve_sampling.hpp"
#include "meshing/exact_predicates.hpp"
#include "meshing/surface_assembly.hpp"
#include "meshing/tetgen_backend.hpp"
#include "meshing/wells.hpp"
#include "test/meshing/unit_cube_plc.hpp"

namespace sbrm {
namespace {

using ::testing::HasSubstr;

double worst_quality(const TetMesh& m) {
  double w = 1;
  for (const auto& t : m.tets)
    w = std::min(w, improve_quality(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]));
  return w;
}

size_t above(const TetMesh& m, double aspect) {
  size_t n = 0;
  for (const auto& t : m.tets)
    n += tet_quality(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]).aspect_ratio > aspect;
  return n;
}

// The unit cube with random interior points and no quality refinement: a Delaunay mesh with
// slivers, as a mesher leaves them.
TetMesh cube_with_slivers(size_t points, unsigned seed) {
  Plc p = test::unit_cube_plc("box");
  p.seeds = {{0.5, 0.5, 0.5}};
  p.region_names = {"inside"};
  p.region_volume = {1.0};
  p.triangle_regions.assign(12, {0, kOutside});
  TetgenExtras x;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  for (size_t i = 0; i < points; ++i) {
    x.points.push_back({u(rng), u(rng), u(rng)});
    x.point_well.push_back(i % 7 == 0 ? 0 : kNone);  // every seventh: a well node (fixed)
  }
  TetgenOptions o;
  o.quality = false;
  TetMesh m = tetgen_mesh(p, x, o).mesh;
  m.well_names = {"w"};
  return m;
}

TEST(MeshImprove, UnitCubeKeepsVolumeCornersWellNodesAndFaces) {
  const TetMesh before = cube_with_slivers(300, 1);
  TetMesh after = before;
  ImproveOptions o;
  const ImproveStats s = improve_mesh(after, std::vector<char>(8, 1), o);
  EXPECT_THAT(improvement_kept(before, after, 8), ::testing::IsEmpty());
  double volume = 0;
  for (const auto& t : after.tets) {
    const auto& p = after.points;
    ASSERT_GT(exact::orientation(p[t[0]], p[t[1]], p[t[2]], p[t[3]]), 0);
    volume += tet_volume(p[t[0]], p[t[1]], p[t[2]], p[t[3]]);
  }
  EXPECT_NEAR(volume, 1.0, 1e-13);  // the cube: exactly 1 m^3
  for (size_t i = 0; i < before.points.size(); ++i)
    if (before.point_well[i] != kNone) {
      EXPECT_EQ(after.points[i], before.points[i]) << "well node " << i;
    }
  EXPECT_EQ(after.faces, before.faces);
  EXPECT_GT(s.flips23 + s.edge_removals, 0u);
  EXPECT_GT(s.smoothed, 0u);
  // Better where it matters: the count of bad tets; the worst tet and the smallest dihedral angle
  // never worse (the stage creates no angle below 5 degrees or below the smallest it replaces).
  EXPECT_GE(worst_quality(after), worst_quality(before));
  EXPECT_GE(measure_quality(after).dihedral_min, measure_quality(before).dihedral_min);
  EXPECT_LT(above(after, 6), above(before, 6) / 3);
  for (size_t i = 0; i < after.points.size(); ++i)  // every point stays in the cube
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(after.points[i][k] >= 0 && after.points[i][k] <= 1);
}

TEST(MeshImprove, OffDoesNothingAndOptionsSelectTheOperations) {
  const TetMesh before = cube_with_slivers(150, 2);
  TetMesh off = before;
  ImproveOptions o;
  o.enabled = false;
  improve_mesh(off, {}, o);
  EXPECT_EQ(off.points, before.points);
  EXPECT_EQ(off.tets, before.tets);
  TetMesh flips_only = before;
  o = {};
  o.smoothing = o.facet_smoothing = false;
  const ImproveStats s = improve_mesh(flips_only, std::vector<char>(8, 1), o);
  EXPECT_EQ(flips_only.points, before.points);  // nothing moved
  EXPECT_EQ(s.smoothed + s.facet_smoothed, 0u);
  EXPECT_GT(s.flips23 + s.edge_removals, 0u);
  EXPECT_THAT(improvement_kept(before, flips_only, 8), ::testing::IsEmpty());
}

TEST(MeshImprove, TheCheckNamesWhatBroke) {
  const TetMesh before = cube_with_slivers(100, 3);
  TetMesh moved = before;
  moved.points[3].x += 1e-9;
  EXPECT_THAT(improvement_kept(before, moved, 8),
              ::testing::Contains(HasSubstr("PLC vertex or well node 3 moved")));
  TetMesh inverted = before;
  std::swap(inverted.tets[5][0], inverted.tets[5][1]);
  const auto broken = improvement_kept(before, inverted, 8);
  EXPECT_THAT(broken, ::testing::Contains(HasSubstr("tet 5 is flat or inverted")));
  EXPECT_THAT(broken, ::testing::Contains(HasSubstr("region inside has volume")));
  TetMesh relabelled = before;
  relabelled.face_surface[0] = 7;
  EXPECT_THAT(improvement_kept(before, relabelled, 8),
              ::testing::Contains(HasSubstr("surface markers changed")));
}

// Example models through the real pipeline: two regions and their interface, a crossing pair of
// surfaces (junction edges), wells. Conformity and the exact PLC volumes after improvement.
class ImproveOnModels : public ::testing::TestWithParam<const char*> {};

TEST_P(ImproveOnModels, ExactVolumesConformityAndBetterTets) {
  const Model m = read_model(std::string(SBRM_SOURCE_DIR) + "/" + GetParam());
  Plc plc = build_plc(m, build_surface_mesh(m, sample_curves(m)));
  const PlacedWells w = place_wells(m, plc);
  TetgenExtras x;
  x.points = w.extra_points;
  x.point_well = w.extra_point_well;
  const TetMesh before = tetgen_mesh(plc, x, m.mesh.tetgen).mesh;
  TetMesh after = before;
  const size_t fixed = plc.points.size() + w.extra_points.size();
  const ImproveStats s = improve_mesh(after, std::vector<char>(fixed, 1), m.mesh.improve);
  EXPECT_THAT(improvement_kept(before, after, fixed), ::testing::IsEmpty());
  EXPECT_GT(s.facet_smoothed, 0u);  // TetGen's Steiner points on the box sides (coordinate planes)
  size_t moved_on_sides = 0;        // and they stayed on them: one coordinate kept exactly
  for (size_t i = fixed; i < after.points.size(); ++i) {
    if (after.points[i] == before.points[i]) continue;
    for (int k = 0; k < 3; ++k)
      moved_on_sides += after.points[i][k] == before.points[i][k] &&
                        (after.points[i][k] == m.box.min[k] || after.points[i][k] == m.box.max[k]);
  }
  EXPECT_GT(moved_on_sides, 0u);
  const MeshQuality q = measure_quality(after);
  for (size_t r = 0; r < q.regions.size(); ++r)
    EXPECT_NEAR(q.regions[r].volume, plc.region_volume[r], 1e-12 * plc.region_volume[r]) << q.regions[r].name;
  const Conformity c = boundary_conformity(plc, after, 1e-9 * norm(m.box.extent()));
  EXPECT_TRUE(c.ok(1e-12)) << "largest relative area error " << c.max_area_rel_error;
  EXPECT_GE(worst_quality(after), worst_quality(before));
  EXPECT_GE(q.dihedral_min, measure_quality(before).dihedral_min);
  EXPECT_LE(above(after, 6), above(before, 6));
  // No control volume (a quarter of each tet per corner) ends below both its own size before and
  // 1/100 of the median before: the smallest one never shrinks.
  auto control_volumes = [](const TetMesh& mesh) {
    std::vector<double> cv(mesh.points.size(), 0.0);
    for (const auto& t : mesh.tets)
      for (Index v : t)
        cv[v] += tet_volume(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]) / 4;
    return cv;
  };
  const std::vector<double> cv0 = control_volumes(before), cv1 = control_volumes(after);
  std::vector<double> sorted = cv0;
  std::sort(sorted.begin(), sorted.end());
  const double floor = sorted[sorted.size() / 2] / 100;
  for (size_t v = 0; v < cv0.size(); ++v)
    ASSERT_GE(cv1[v], std::min(cv0[v], floor) * (1 - 1e-9)) << "node " << v;
}

INSTANTIATE_TEST_SUITE_P(Examples, ImproveOnModels,
                         ::testing::Values("data/examples/layered_box.yaml",
                                           "data/examples/crossing_pair.yaml", "data/paper/model.yaml"),
                         [](const auto& p) {
                           std::string s = p.param;
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

}  // namespace
}  // namespace sbrm
