// CGAL Mesh_3 backend and the surface-fidelity measure, against exact volumes and known distances.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/quality.hpp"
#include "meshing/cgal_mesh3_backend.hpp"
#include "meshing/curve_sampling.hpp"
#include "meshing/surface_assembly.hpp"
#include "meshing/surface_fidelity.hpp"
#include "test/meshing/unit_cube_plc.hpp"

namespace sbrm {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Model load(const char* rel) { return read_model(std::string(SBRM_SOURCE_DIR) + "/" + rel); }
Plc model_plc(const Model& m) { return build_plc(m, build_surface_mesh(m, sample_curves(m))); }

// The unit cube as 12 outward triangles, one surface, one region inside.
Plc cube() {
  Plc p = test::unit_cube_plc("cube");
  p.triangle_regions.assign(12, {kOutside, 0});  // outward normals: outside in front, the region behind
  p.seeds = {{0.5, 0.5, 0.5}};
  p.region_names = {"inside"};
  p.region_volume = {1.0};
  return p;
}

// The faces between tets of different regions, or on the outside of the tets: computed from the
// tets alone, to compare with the mesher's surface faces.
std::set<std::array<Index, 3>> region_boundary(const TetMesh& m) {
  std::map<std::array<Index, 3>, std::vector<int>> seen;
  for (size_t t = 0; t < m.tets.size(); ++t)
    for (int k = 0; k < 4; ++k) {
      std::array<Index, 3> f{m.tets[t][(k + 1) % 4], m.tets[t][(k + 2) % 4], m.tets[t][(k + 3) % 4]};
      std::sort(f.begin(), f.end());
      seen[f].push_back(m.tet_region[t]);
    }
  std::set<std::array<Index, 3>> out;
  for (const auto& [f, r] : seen)
    if (r.size() == 1 || r[0] != r[1]) out.insert(f);
  return out;
}

std::set<std::array<Index, 3>> surface_faces(const TetMesh& m) {
  std::set<std::array<Index, 3>> out;
  for (auto f : m.faces) {
    std::sort(f.begin(), f.end());
    EXPECT_TRUE(out.insert(f).second) << "a face listed twice";
  }
  return out;
}

CgalMeshOptions coarse(double h) {
  CgalMeshOptions o;
  o.facet_size = o.cell_size = h;
  o.facet_distance = h / 10;
  o.time_limit_s = 120;
  return o;
}

TEST(CgalMesh3, CubeIsMeshedWithItsExactVolumeAndMarkers) {
  const Plc p = cube();
  const CgalRun run = cgal_mesh(p, coarse(0.25), 1.0);
  check_invariants(run.mesh);
  const MeshQuality q = measure_quality(run.mesh);
  ASSERT_EQ(q.regions.size(), 1u);
  EXPECT_NEAR(q.regions[0].volume, 1.0, 1e-12);
  ASSERT_FALSE(run.mesh.faces.empty());
  for (int s : run.mesh.face_surface) EXPECT_EQ(s, 0);
  // The faces lie on the cube: the symmetric Hausdorff distance is zero up to rounding.
  const auto f = surface_fidelity(p, run.mesh);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_LT(f[0].symmetric, 1e-12);
  EXPECT_EQ(run.patches, 1);
  EXPECT_TRUE(surface_faces(run.mesh) == region_boundary(run.mesh));
}

TEST(CgalMesh3, CrossingPairKeepsTheFourRegionsAndTheirExactVolumes) {
  // A horizon and a fault crossing in an X: four regions of 250,000 m^3 each, planar surfaces,
  // so protected intersection lines give the exact volumes.
  const Model m = load("data/examples/crossing_pair.yaml");
  const Plc plc = model_plc(m);
  const CgalRun run = cgal_mesh(plc, coarse(m.edge_length()), m.edge_length());
  check_invariants(run.mesh);
  const MeshQuality q = measure_quality(run.mesh);
  ASSERT_EQ(q.regions.size(), 4u);
  for (const auto& r : q.regions) {
    EXPECT_GT(r.tets, 0u) << r.name;
    EXPECT_NEAR(r.volume, 250000.0, 1e-9 * 250000.0) << r.name;
  }
  EXPECT_TRUE(surface_faces(run.mesh) == region_boundary(run.mesh))
      << "the faces are the regions' boundaries";
  EXPECT_EQ(run.faces_unlabelled, 0);
  for (const auto& f : surface_fidelity(plc, run.mesh)) {
    EXPECT_GT(f.mesh_faces, 0u) << f.name;
    EXPECT_LT(f.symmetric, 1e-6 * m.edge_length()) << f.name;
  }
}

TEST(CgalMesh3, TheSameSeedRepeatsARunExactly) {
  const Model m = load("data/examples/crossing_pair.yaml");
  const Plc plc = model_plc(m);
  CgalMeshOptions o = coarse(m.edge_length());
  o.seed = 7;
  const CgalRun a = cgal_mesh(plc, o, m.edge_length()), b = cgal_mesh(plc, o, m.edge_length());
  ASSERT_EQ(a.mesh.points.size(), b.mesh.points.size());
  ASSERT_EQ(a.mesh.tets.size(), b.mesh.tets.size());
  EXPECT_TRUE(a.mesh.points == b.mesh.points);
  EXPECT_TRUE(a.mesh.tets == b.mesh.tets);
}

TEST(CgalMesh3, TheTimeLimitIsAnErrorNotAHang) {
  const Model m = load("data/paper/model.yaml");
  CgalMeshOptions o;
  o.facet_size = o.cell_size = 5;  // far finer than the model asks: would take minutes
  o.time_limit_s = 0.5;
  EXPECT_THAT([&] { cgal_mesh(model_plc(m), o, m.edge_length()); },
              ThrowsMessage<MeshingFailed>(HasSubstr("did not finish within the time limit of 0.5 s")));
}

TEST(SurfaceFidelity, AFaceMovedByAKnownDistanceIsMeasuredAtThatDistance) {
  // The cube's surface against a "mesh" whose faces are the cube's, with the top face lifted by
  // 0.01: both one-sided distances are 0.01 (the top's samples are 0.01 above or below).
  const Plc p = cube();
  TetMesh m;
  m.points = p.points;
  for (Vec3& v : m.points)
    if (v.z == 1) v.z = 1.01;
  m.faces = p.triangles;
  m.face_surface.assign(p.triangles.size(), 0);
  const auto f = surface_fidelity(p, m, 0.01);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(f[0].mesh_to_surface, 0.01, 1e-12);
  EXPECT_NEAR(f[0].surface_to_mesh, 0.01, 1e-12);
  EXPECT_NEAR(f[0].where.z, 1.01, 1e-12);
  EXPECT_GT(f[0].samples, 10000u);
}

}  // namespace
}  // namespace sbrm
