// CGAL constrained Delaunay triangulation + Mesh_2 refinement without edge refinement.
// The one translation unit of sbrm that includes CGAL's 2D triangulation headers.

#include "meshing/cdt2.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_no_edge_refinement_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace sbrm {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VInfo {
  Index id = kNone;  // PSLG point index; kNone for Steiner points
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VInfo, K, CGAL::Delaunay_mesh_vertex_base_2<K>>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Constraints must not cross: crossing curves are a model error, found before insertion.
using Cdt =
    CGAL::Constrained_Delaunay_triangulation_2<K, Tds,
                                               CGAL::No_constraint_intersection_requiring_constructions_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;
using Mesher = CGAL::Delaunay_mesher_no_edge_refinement_2<Cdt, Criteria>;

K::Point_2 pt(const Point2& p) { return {p[0], p[1]}; }

}  // namespace

std::optional<SegmentCrossing> find_crossing(const Pslg2& g) {
  const size_t n = g.segments.size();
  struct Box {
    double x0, x1, y0, y1;
  };
  std::vector<Box> box(n);
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) {
    const Point2 &a = g.points[g.segments[i][0]], &b = g.points[g.segments[i][1]];
    box[i] = {std::min(a[0], b[0]), std::max(a[0], b[0]), std::min(a[1], b[1]), std::max(a[1], b[1])};
    order[i] = i;
  }
  // Sweep in x: only pairs whose x ranges overlap are tested, exactly.
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return box[a].x0 < box[b].x0; });
  for (size_t oi = 0; oi < n; ++oi) {
    const size_t i = order[oi];
    for (size_t oj = oi + 1; oj < n && box[order[oj]].x0 <= box[i].x1; ++oj) {
      const size_t j = order[oj];
      if (box[j].y0 > box[i].y1 || box[j].y1 < box[i].y0) continue;
      const auto& si = g.segments[i];
      const auto& sj = g.segments[j];
      const K::Segment_2 a(pt(g.points[si[0]]), pt(g.points[si[1]]));
      const K::Segment_2 b(pt(g.points[sj[0]]), pt(g.points[sj[1]]));
      // Shared end point: they may only meet there (not overlap along a line).
      Index shared = kNone, oa = kNone, ob = kNone;
      for (int u = 0; u < 2; ++u)
        for (int v = 0; v < 2; ++v)
          if (si[u] == sj[v]) {
            shared = si[u];
            oa = si[1 - u];
            ob = sj[1 - v];
          }
      bool crosses = false;
      Point2 where{};
      if (shared != kNone) {
        if (oa == ob) {
          crosses = true;  // the same segment twice
          where = g.points[oa];
        } else {
          const auto p = pt(g.points[shared]), qa = pt(g.points[oa]), qb = pt(g.points[ob]);
          if (CGAL::collinear(p, qa, qb) && !CGAL::collinear_are_strictly_ordered_along_line(qa, p, qb)) {
            crosses = true;
            where = g.points[shared];
          }
        }
      } else if (CGAL::do_intersect(a, b)) {
        crosses = true;
        const auto r = CGAL::intersection(a, b);
        if (r) {
          if (const K::Point_2* p = boost::get<K::Point_2>(&*r))
            where = {p->x(), p->y()};
          else if (const K::Segment_2* s = boost::get<K::Segment_2>(&*r))
            where = {s->source().x(), s->source().y()};
        }
      }
      if (crosses) {
        SegmentCrossing c;
        c.tag_a = g.segment_tag.empty() ? -1 : g.segment_tag[i];
        c.tag_b = g.segment_tag.empty() ? -1 : g.segment_tag[j];
        c.segment_a = static_cast<Index>(i);
        c.segment_b = static_cast<Index>(j);
        c.point = where;
        return c;
      }
    }
  }
  return std::nullopt;
}

TriMesh2 constrained_delaunay(const Pslg2& g, const CdtOptions& o) {
  SBRM_REQUIRE(o.min_angle_deg >= 0 && o.min_angle_deg <= 20.7,
               "triangle angle bound " << o.min_angle_deg
                                       << " degrees is outside [0, 20.7] (Mesh_2 may not terminate above)");
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> vh(g.points.size());
  for (size_t i = 0; i < g.points.size(); ++i) {
    vh[i] = cdt.insert(pt(g.points[i]));
    SBRM_CHECK(vh[i]->info().id == kNone || vh[i]->info().id == static_cast<Index>(i),
               "PSLG points " << vh[i]->info().id << " and " << i << " coincide");
    vh[i]->info().id = static_cast<Index>(i);
  }
  try {
    for (const auto& s : g.segments) cdt.insert_constraint(vh[s[0]], vh[s[1]]);
    const double sin_min = std::sin(o.min_angle_deg * std::numbers::pi / 180.0);
    Mesher mesher(cdt, Criteria(sin_min * sin_min, o.max_edge));
    // CGAL 5.5 leaves the mesher's seeds_mark uninitialised and refine_mesh() passes it on as a
    // bool (undefined behaviour; UBSan: "load of value 32, which is not a valid value for type
    // 'bool'"): clear_seeds() sets it. No seeds: the whole convex hull is meshed, as before.
    mesher.clear_seeds();
    mesher.refine_mesh();
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    throw InvalidInput("constraints of the planar graph cross (CGAL: intersection of constraints)");
  }
  TriMesh2 out;
  out.points = g.points;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    if (v->info().id == kNone) {
      v->info().id = static_cast<Index>(out.points.size());
      out.points.push_back({v->point().x(), v->point().y()});
    }
  }
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    out.triangles.push_back({f->vertex(0)->info().id, f->vertex(1)->info().id, f->vertex(2)->info().id});
  }
  return out;
}

}  // namespace sbrm
