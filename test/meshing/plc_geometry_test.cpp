// The geometric bound's building blocks (meshing/plc_geometry.hpp, exact_predicates.hpp) on hand-built
// configurations whose answers are known exactly: the order of half-planes around an edge, and near
// contacts decided exactly at the tolerance.

#include "meshing/plc_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "meshing/exact_predicates.hpp"

namespace sbrm {
namespace {

Plc two_triangles(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
  Plc p;
  p.points = {a[0], a[1], a[2], b[0], b[1], b[2]};
  p.triangles = {{0, 1, 2}, {3, 4, 5}};
  p.triangle_surface = {0, 1};
  p.triangle_facet = {0, 1};
  p.surfaces = {{"horizon", SurfaceKind::Patch, 0}, {"fault", SurfaceKind::Patch, 1}};
  return p;
}

TEST(OrderAroundEdge, CounterClockwiseFromTheFirstCorner) {
  // Half-planes about the z axis at 0, 300, 90 and 200 degrees; a corner on the axis comes first.
  const Vec3 a{0, 0, 0}, b{0, 0, 1};
  auto at = [](double deg) { return Vec3{std::cos(deg * M_PI / 180), std::sin(deg * M_PI / 180), 0.5}; };
  const std::vector<Vec3> corners = {at(0), at(300), at(90), Vec3{0, 0, 2}, at(200)};
  EXPECT_EQ(exact::order_around_edge(a, b, corners), (std::vector<size_t>{3, 0, 2, 4, 1}));
  // Reversing the axis reverses the turn.
  EXPECT_EQ(exact::order_around_edge(b, a, corners), (std::vector<size_t>{3, 0, 1, 4, 2}));
}

TEST(NearContacts, DecidedExactlyAtTheTolerance) {
  // Two coplanar triangles whose distance is exactly sqrt(1/2): the corner (1.5, 0.5, 0) of the
  // second from the edge x + y = 1 of the first. sqrt(0.5) in double lies above sqrt(1/2), the
  // double below it beneath: only the first tolerance is larger than the gap.
  const Plc plc = two_triangles({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}},
                                {Vec3{1.5, 0.5, 0}, Vec3{2.5, 0.5, 0}, Vec3{1.5, 1.5, 0}});
  const double tol = std::sqrt(0.5);
  const auto found = near_contacts(plc, tol);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].gap_m, tol, 1e-15);
  EXPECT_EQ(found[0].surface_a, 0);
  EXPECT_EQ(found[0].surface_b, 1);
  EXPECT_TRUE(near_contacts(plc, std::nextafter(tol, 0.0)).empty());
  EXPECT_TRUE(near_contacts(plc, 0.0).empty());
}

TEST(NearContacts, FacetsThatMeetAreNotNearContacts) {
  // A corner of the second triangle on the first (a T-junction, the check's) and a crossing.
  const Plc touch = two_triangles({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}},
                                  {Vec3{0.2, 0.2, 0}, Vec3{0.2, 0.2, 1}, Vec3{1, 1, 1}});
  EXPECT_TRUE(near_contacts(touch, 1e-3).empty());
  const Plc cross = two_triangles({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}},
                                  {Vec3{0.2, 0.2, -1}, Vec3{0.2, 0.2, 1}, Vec3{1, 1, 1}});
  EXPECT_TRUE(near_contacts(cross, 1e-3).empty());
  // Parallel, 1e-4 apart: a near contact with the gap and the closest points.
  const Plc parallel =
      two_triangles({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}},
                    {Vec3{0.25, 0.25, 0.0001}, Vec3{1.25, 0.25, 0.0001}, Vec3{0.25, 1.25, 0.0001}});
  const auto found = near_contacts(parallel, 1e-3);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].gap_m, 1e-4, 1e-15);
  EXPECT_NEAR(found[0].on_b.z - found[0].on_a.z, 1e-4, 1e-15);
}

TEST(NearContacts, NeighboursOnOneSurfaceAreNot) {
  // Two triangles of one surface with a common neighbour vertex: near on the surface, not a contact.
  Plc p = two_triangles({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}},
                        {Vec3{1.0001, 0, 0}, Vec3{2, 0, 0}, Vec3{1.0001, 1, 0}});
  p.triangle_surface = {0, 0};
  p.points.push_back({1.00005, 0.5, 0});
  p.triangles.push_back({1, 3, 6});  // joins them: vertex 1 and vertex 3 are edge neighbours
  p.triangle_surface.push_back(0);
  p.triangle_facet.push_back(2);
  EXPECT_TRUE(near_contacts(p, 1e-3).empty());
  p.triangle_surface = {0, 1, 0};  // on two surfaces they are a near contact
  EXPECT_FALSE(near_contacts(p, 1e-3).empty());
}

}  // namespace
}  // namespace sbrm
