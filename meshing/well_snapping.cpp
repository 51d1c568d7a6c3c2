#include "meshing/well_snapping.hpp"

#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>

#include <cmath>
#include <tuple>

namespace sbrm {

namespace {

using K = CGAL::Simple_cartesian<double>;  // distances only: no predicate decides topology here
using Point = K::Point_3;
using Entry = std::tuple<Point, Index>;
using Traits =
    CGAL::Search_traits_adapter<Entry, CGAL::Nth_of_tuple_property_map<0, Entry>, CGAL::Search_traits_3<K>>;
using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
using Tree = Search::Tree;

}  // namespace

SnappedWells snap_wells_to_nodes(TetMesh& mesh, const PlacedWells& wells) {
  SnappedWells s;
  if (wells.nodes.empty()) return s;
  std::vector<Entry> entries;
  entries.reserve(mesh.points.size());
  for (size_t i = 0; i < mesh.points.size(); ++i) {
    const Vec3& p = mesh.points[i];
    entries.emplace_back(Point(p.x, p.y, p.z), static_cast<Index>(i));
  }
  Tree tree(entries.begin(), entries.end());
  for (const auto& nodes : wells.nodes) {
    s.nodes.emplace_back();
    for (const auto& n : nodes) {
      // The two nearest, so that an exact tie goes to the lower index whatever the tree's order.
      Search search(tree, Point(n.position.x, n.position.y, n.position.z), 2);
      Index best = kNone;
      double best_d2 = INFINITY;
      for (const auto& [entry, d2] : search)
        if (d2 < best_d2 || (d2 == best_d2 && std::get<1>(entry) < best)) {
          best = std::get<1>(entry);
          best_d2 = d2;
        }
      s.nodes.back().push_back(best);
      s.max_distance_m = std::max(s.max_distance_m, std::sqrt(best_d2));
    }
  }
  for (size_t w = 0; w < s.nodes.size(); ++w)
    for (Index i : s.nodes[w]) mesh.point_well[i] = static_cast<int>(w);
  return s;
}

}  // namespace sbrm
