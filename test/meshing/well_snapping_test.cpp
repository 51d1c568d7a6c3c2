// Well nodes snapped to mesh nodes with CGAL's kd-tree, against a brute-force search.

#include "meshing/well_snapping.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace sbrm {
namespace {

TEST(WellSnapping, NearestNodesAgreeWithABruteForceSearch) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 100);
  TetMesh m;
  for (int i = 0; i < 2000; ++i) m.points.push_back({u(rng), u(rng), u(rng)});
  m.point_well.assign(m.points.size(), kNone);
  PlacedWells w;
  for (int k = 0; k < 3; ++k) {
    w.nodes.emplace_back();
    for (int j = 0; j < 50; ++j) w.nodes.back().push_back({kNone, {u(rng), u(rng), u(rng)}, -1});
  }
  w.nodes[0][0].position = m.points[123];  // a well node on a mesh node: distance 0
  const SnappedWells s = snap_wells_to_nodes(m, w);
  ASSERT_EQ(s.nodes.size(), 3u);
  double worst = 0;
  for (size_t k = 0; k < w.nodes.size(); ++k)
    for (size_t j = 0; j < w.nodes[k].size(); ++j) {
      Index best = 0;
      double d = INFINITY;
      for (size_t i = 0; i < m.points.size(); ++i)
        if (const double e = dot(m.points[i] - w.nodes[k][j].position, m.points[i] - w.nodes[k][j].position);
            e < d) {
          d = e;
          best = static_cast<Index>(i);
        }
      EXPECT_EQ(s.nodes[k][j], best) << "well " << k << " node " << j;
      EXPECT_EQ(m.point_well[s.nodes[k][j]] >= 0, true);
      worst = std::max(worst, std::sqrt(d));
    }
  EXPECT_EQ(s.nodes[0][0], 123);
  EXPECT_DOUBLE_EQ(s.max_distance_m, worst);
}

}  // namespace
}  // namespace sbrm
