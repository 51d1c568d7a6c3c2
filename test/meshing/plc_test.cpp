#include "meshing/plc.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "meshing/curve_sampling.hpp"
#include "meshing/plc_check.hpp"
#include "meshing/surface_assembly.hpp"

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

TEST(Plc, QuadNonPlanarity) {
  EXPECT_DOUBLE_EQ(quad_nonplanarity({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}), 0.0);
  // Corners at z = +h, -h, +h, -h: distance h from the mid plane, diagonal sqrt(2 + 4h^2).
  const double h = 0.1;
  EXPECT_NEAR(quad_nonplanarity({0, 0, h}, {1, 0, -h}, {1, 1, h}, {0, 1, -h}), h / std::sqrt(2.0), 1e-15);
}

}  // namespace
}  // namespace sbrm
