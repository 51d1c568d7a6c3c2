// Crossing patches: the exact crossing of two planar patches, and the model cut along it
// (intersections.hpp). CGAL stays inside this file.

#include "meshing/intersections.hpp"

#include <CGAL/Exact_rational.h>
#include <CGAL/Simple_cartesian.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "core/nurbs_fit.hpp"
#include "meshing/intersections_curved.hpp"

namespace sbrm {
namespace {

// Exact rational constructions: where a patch edge meets the other patch's plane.
using QK = CGAL::Simple_cartesian<CGAL::Exact_rational>;
using QP = QK::Point_3;

QP q(const Vec3& p) { return {p.x, p.y, p.z}; }
Vec3 rounded(const QP& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}; }
bool exactly(const QP& p) { return q(rounded(p)) == p; }
std::string fmt_point(const Vec3& p) { return fmt::format("({:.9g}, {:.9g}, {:.9g})", p.x, p.y, p.z); }

// The patch corners (u, v) = (0,0), (1,0), (0,1), (1,1) in order around the patch, and the edge
// (PatchEdge order: v=0, v=1, u=0, u=1) from each to the next.
constexpr int kAround[4] = {0, 1, 3, 2};
constexpr int kEdgeAfter[4] = {0, 3, 1, 2};  // edge from kAround[k] to kAround[k+1]
constexpr int kOpposite[4] = {1, 0, 3, 2};

// A patch that is a plane quadrilateral bounded by four straight curves.
struct Quad {
  Index patch = kNone;
  std::array<QP, 4> corner;  // by corner index (u,v) order
  BBox3 box;
  QK::Plane_3 plane;
};

std::optional<Quad> planar_quad(const Model& m, Index p) {
  const PatchDef& pd = m.patches[p];
  for (Index c : pd.curves) {
    const NurbsCurve& cv = m.curves[c].curve;
    if (cv.degree() != 1 || cv.num_control_points() != 2) return std::nullopt;
  }
  Quad qd;
  qd.patch = p;
  for (int c = 0; c < 4; ++c) qd.corner[c] = q(pd.patch.corner(c));
  if (CGAL::collinear(qd.corner[0], qd.corner[1], qd.corner[2])) return std::nullopt;
  if (!CGAL::coplanar(qd.corner[0], qd.corner[1], qd.corner[2], qd.corner[3])) return std::nullopt;
  qd.plane = QK::Plane_3(qd.corner[0], qd.corner[1], qd.corner[2]);
  qd.box = {pd.patch.corner(0), pd.patch.corner(0)};
  for (int c = 1; c < 4; ++c) {
    const Vec3 v = pd.patch.corner(c);
    for (int k = 0; k < 3; ++k) {
      qd.box.min[k] = std::min(qd.box.min[k], v[k]);
      qd.box.max[k] = std::max(qd.box.max[k], v[k]);
    }
  }
  return qd;
}

bool boxes_overlap(const BBox3& a, const BBox3& b) {
  for (int k = 0; k < 3; ++k)
    if (a.max[k] < b.min[k] || b.max[k] < a.min[k]) return false;
  return true;
}

// Where a quad's boundary meets a plane that separates its corners: two points inside two of its
// edges. nullopt when the plane does not separate the corners (no crossing, or only a touch: a
// shared curve, a corner on the plane with the rest on one side).
struct Cut {
  std::array<QP, 2> point;
  std::array<int, 2> edge;  // PatchEdge of each point
  bool through_corner = false;
};
std::optional<Cut> cut_by_plane(const Quad& a, const QK::Plane_3& plane) {
  std::array<CGAL::Oriented_side, 4> s;
  bool pos = false, neg = false, zero = false;
  for (int c = 0; c < 4; ++c) {
    s[c] = plane.oriented_side(a.corner[c]);
    pos |= s[c] == CGAL::ON_POSITIVE_SIDE;
    neg |= s[c] == CGAL::ON_NEGATIVE_SIDE;
    zero |= s[c] == CGAL::ON_ORIENTED_BOUNDARY;
  }
  if (!pos || !neg) return std::nullopt;
  Cut cut;
  if (zero) {
    cut.through_corner = true;
    return cut;
  }
  int n = 0;
  for (int k = 0; k < 4; ++k) {
    const int i = kAround[k], j = kAround[(k + 1) % 4];
    if (s[i] == s[j]) continue;
    if (n == 2) return std::nullopt;  // not convex: refused below as unsupported
    const auto x = CGAL::intersection(QK::Segment_3(a.corner[i], a.corner[j]), plane);
    const QP* p = x ? boost::get<QP>(&*x) : nullptr;
    if (!p) return std::nullopt;
    cut.point[n] = *p;
    cut.edge[n] = kEdgeAfter[k];
    ++n;
  }
  if (n != 2) return std::nullopt;
  return cut;
}

// One crossing of two patches: along a segment, exactly (two planar patches), or along a curve
// put on both surfaces (intersections_curved.hpp).
struct Crossing {
  Index a = kNone, b = kNone;
  std::array<QP, 2> end;                  // planar: the segment's ends
  std::array<int, 2> edge_a{}, edge_b{};  // PatchEdge of a and of b on which each end lies
  const IntersectionRule* rule = nullptr;
  std::optional<detail::SurfaceCrossing> curved;

  Vec3 end_point(int k) const {
    if (curved) return k == 0 ? curved->points.front() : curved->points.back();
    return rounded(end[k]);
  }
  double length() const {
    if (!curved) return distance(end_point(0), end_point(1));
    double l = 0;
    for (size_t i = 1; i < curved->points.size(); ++i)
      l += distance(curved->points[i - 1], curved->points[i]);
    return l;
  }
};

class Resolver {
 public:
  explicit Resolver(const Model& m) : in_(m) {}

  Model run() {
    find_crossings();
    match_rules();
    throw_if_problems();
    Model out = cut_patches();
    out.intersections_resolved = true;
    return out;
  }

 private:
  const Model& in_;
  std::vector<Crossing> crossings_;
  std::vector<Diagnostic> problems_;

  const std::string& name(Index p) const { return in_.patches[p].name; }
  void problem(const SourceLocation& where, const std::string& object, const std::string& message) {
    problems_.push_back({where, object, message});
  }

  void find_crossings() {
    const Index n = static_cast<Index>(in_.patches.size());
    std::vector<std::optional<Quad>> quads(n);
    std::vector<BBox3> boxes(n);
    for (Index p = 0; p < n; ++p) {
      quads[p] = planar_quad(in_, p);
      boxes[p] = quads[p] ? quads[p]->box : detail::sampled_box(in_, p, in_.mesh.tolerance);
    }
    for (Index i = 0; i < n; ++i)
      for (Index j = i + 1; j < n; ++j) {
        if (!boxes_overlap(boxes[i], boxes[j])) continue;
        if (quads[i] && quads[j])
          pair(*quads[i], *quads[j]);
        else
          curved_pair(i, j);
      }
  }

  // A crossing of curved patches that cannot be cut (it closes, branches, cuts a corner off or ends
  // inside a patch) is refused here only when a rule names the pair; otherwise it is left to the
  // exact PLC check, which reports it on the facets that are meshed, as without this stage.
  void curved_pair(Index a, Index b) {
    std::vector<Diagnostic> found;
    auto crossings = detail::curved_crossings(in_, a, b, found);
    const bool ruled =
        std::any_of(in_.intersection_rules.begin(), in_.intersection_rules.end(), [&](const auto& r) {
          return (r.surface == name(a) && r.other == name(b)) || (r.surface == name(b) && r.other == name(a));
        });
    if (!found.empty()) {
      if (ruled) problems_.insert(problems_.end(), found.begin(), found.end());
      return;
    }
    for (auto& sc : crossings) {
      Crossing c;
      c.a = a;
      c.b = b;
      c.edge_a = sc.edge_a;
      c.edge_b = sc.edge_b;
      c.curved = std::move(sc);
      bool ok = true;
      for (const auto& [edges, p] : {std::pair{c.edge_a, a}, std::pair{c.edge_b, b}})
        if (kOpposite[edges[0]] != edges[1]) {
          ok = false;
          if (!ruled) break;
          problem(
              in_.patches[b].where, fmt::format("patches '{}' and '{}'", name(a), name(b)),
              fmt::format("'{}' and '{}' cross along a curve from {} to {}, which cuts a corner off '{}' "
                          "(its ends lie on two adjacent edges); sbrm cuts patches so far only from one "
                          "edge to the opposite one: draw the intersection curve by hand",
                          name(a), name(b), fmt_point(c.end_point(0)), fmt_point(c.end_point(1)), name(p)));
          break;
        }
      if (ok) crossings_.push_back(std::move(c));
    }
  }

  void pair(const Quad& a, const Quad& b) {
    const auto ca = cut_by_plane(a, b.plane);
    const auto cb = cut_by_plane(b, a.plane);
    if (!ca || !cb) return;
    const PatchDef& pb = in_.patches[b.patch];
    const std::string obj = fmt::format("patches '{}' and '{}'", name(a.patch), name(b.patch));
    if (ca->through_corner || cb->through_corner) {
      problem(pb.where, obj,
              fmt::format(
                  "'{}' and '{}' cross through a corner of '{}'; sbrm computes crossings so far only where "
                  "they cut two opposite edges of both patches: draw the intersection curve and split "
                  "the patches along it (data/examples/crossing_pair.yaml)",
                  name(a.patch), name(b.patch), name(ca->through_corner ? a.patch : b.patch)));
      return;
    }
    // Both segments lie on the line where the planes meet; the crossing is their overlap.
    const QK::Vector_3 d = ca->point[1] - ca->point[0];
    auto t = [&](const QP& p) { return (p - ca->point[0]) * d; };
    const auto ta0 = t(ca->point[0]), ta1 = t(ca->point[1]), tb0 = t(cb->point[0]), tb1 = t(cb->point[1]);
    const auto lo = std::max(std::min(ta0, ta1), std::min(tb0, tb1));
    const auto hi = std::min(std::max(ta0, ta1), std::max(tb0, tb1));
    if (!(lo < hi)) return;  // disjoint segments, or a single touching point
    Crossing c;
    c.a = a.patch;
    c.b = b.patch;
    c.end = ca->point;
    c.edge_a = ca->edge;
    for (int k = 0; k < 2; ++k) {
      int match = -1;
      for (int l = 0; l < 2; ++l)
        if (cb->point[l] == ca->point[k]) match = l;
      if (match < 0) {
        problem(pb.where, obj,
                fmt::format(
                    "'{}' and '{}' cross along a segment from {} to {} that ends inside a patch, not "
                    "on an edge of both; sbrm computes crossings so far only where both are cut from "
                    "edge to edge: draw the intersection curve by hand (data/examples/crossing_pair.yaml)",
                    name(a.patch), name(b.patch), fmt_point(rounded(ca->point[0])),
                    fmt_point(rounded(ca->point[1]))));
        return;
      }
      c.edge_b[k] = cb->edge[match];
    }
    for (const auto& [edges, p] : {std::pair{c.edge_a, a.patch}, std::pair{c.edge_b, b.patch}})
      if (kOpposite[edges[0]] != edges[1]) {
        problem(
            pb.where, obj,
            fmt::format("'{}' and '{}' cross along {} to {}, which cuts a corner off '{}' (its ends lie on "
                        "two adjacent edges); sbrm computes crossings so far only from one edge to the "
                        "opposite one: draw the intersection curve by hand",
                        name(a.patch), name(b.patch), fmt_point(rounded(c.end[0])),
                        fmt_point(rounded(c.end[1])), name(p)));
        return;
      }
    crossings_.push_back(c);
  }

  void match_rules() {
    std::vector<char> used(in_.intersection_rules.size(), 0);
    std::map<Index, Index> crossed;  // patch -> the patch it crosses
    for (Crossing& c : crossings_) {
      const std::string &a = name(c.a), &b = name(c.b);
      for (size_t r = 0; r < in_.intersection_rules.size(); ++r) {
        const IntersectionRule& rule = in_.intersection_rules[r];
        if ((rule.surface == a && rule.other == b) || (rule.surface == b && rule.other == a)) {
          c.rule = &rule;
          used[r] = 1;
        }
      }
      const Vec3 p0 = c.end_point(0), p1 = c.end_point(1);
      if (!c.rule) {
        problem(
            in_.patches[c.b].where, fmt::format("patches '{}' and '{}'", a, b),
            fmt::format("'{}' and '{}' cross along a {} from {} to {} ({:.6g} m; it ends on curves "
                        "'{}'/'{}' and '{}'/'{}'), and no rule in 'intersections' covers the pair; expected "
                        "`- {{cross: [{}, {}]}}` (both continue) or `- {{surface: {}, ends_at: {}, keep: "
                        "[x, y, z]}}` (it stops there), or the crossing curve drawn by hand as in "
                        "data/examples/crossing_pair.yaml",
                        a, b, c.curved ? "curve" : "straight curve", fmt_point(p0), fmt_point(p1), c.length(),
                        curve_of(c.a, c.edge_a[0]), curve_of(c.b, c.edge_b[0]), curve_of(c.a, c.edge_a[1]),
                        curve_of(c.b, c.edge_b[1]), a, b, a, b));
        continue;
      }
      for (Index p : {c.a, c.b}) {
        const Index other = p == c.a ? c.b : c.a;
        if (auto it = crossed.find(p); it != crossed.end() && it->second == other)
          problem(c.rule->where, fmt::format("patch '{}'", name(p)),
                  fmt::format("'{}' crosses '{}' along more than one curve; sbrm cuts a patch along one "
                              "crossing so far: split '{}' by hand between the crossings",
                              name(p), name(other), name(p)));
        else if (it != crossed.end())
          problem(c.rule->where, fmt::format("patch '{}'", name(p)),
                  fmt::format(
                      "'{}' crosses both '{}' and '{}'; sbrm cuts a patch along one crossing so far: split "
                      "'{}' by hand where it crosses one of them",
                      name(p), name(it->second), name(other), name(p)));
        else
          crossed[p] = other;
      }
      if (c.rule->kind == IntersectionRuleKind::EndsAt) {
        const Index ends = c.rule->surface == a ? c.a : c.b, at = ends == c.a ? c.b : c.a;
        if (c.rule->keep_side != KeepSide::Point) {
          // Below or above `at` at the crossing: the two points there must be on its two sides.
          if (side_of(at, keep_point(c, KeepSide::Below)) == side_of(at, keep_point(c, KeepSide::Above)))
            problem(c.rule->where, fmt::format("intersection rule for '{}'", name(ends)),
                    fmt::format("'{}' is vertical where '{}' crosses it, near {}, so it has no side below or "
                                "above there; expected a rule with a keep point: `- {{surface: {}, ends_at: "
                                "{}, keep: [x, y, z]}}`",
                                name(at), name(ends), fmt_point(mid_point(c)), name(ends), name(at)));
          continue;
        }
        const bool on = side_of(at, c.rule->keep) == 0;
        if (on)
          problem(c.rule->where, fmt::format("intersection rule for '{}'", name(ends)),
                  fmt::format(
                      "keep {} lies on '{}' itself; expected a point on the side of '{}' where '{}' stays",
                      fmt_point(c.rule->keep), name(at), name(at), name(ends)));
      }
    }
    for (size_t r = 0; r < in_.intersection_rules.size(); ++r)
      if (!used[r] && !in_.intersection_rules[r].implied) {
        const IntersectionRule& rule = in_.intersection_rules[r];
        problem(
            rule.where, fmt::format("intersection rule for '{}' and '{}'", rule.surface, rule.other),
            fmt::format(
                "'{}' and '{}' never cross ({}; patches that meet along a curve they share do not cross); "
                "expected a rule only for two patches that cross",
                rule.surface, rule.other, closest_approach(rule.surface, rule.other)));
      }
  }

  // The middle of a crossing, and the point a little below or above it that stands for the kept
  // side of an erosion rule (a tenth of the edge length away, far beyond mesh.tolerance).
  static Vec3 mid_point(const Crossing& c) {
    if (c.curved) return c.curved->points[c.curved->points.size() / 2];
    return 0.5 * (c.end_point(0) + c.end_point(1));
  }
  Vec3 keep_point(const Crossing& c, KeepSide side) const {
    if (side == KeepSide::Point) return c.rule->keep;
    const double dz = (side == KeepSide::Below ? -0.1 : 0.1) * in_.edge_length();
    return mid_point(c) + Vec3{0, 0, dz};
  }
  // The side of patch p a point lies on (-1, 0, 1): exact for a planar patch.
  int side_of(Index p, const Vec3& x) const {
    if (auto qd = planar_quad(in_, p)) return static_cast<int>(qd->plane.oriented_side(q(x)));
    return detail::side_of_surface(in_.patches[p].patch, x, in_.mesh.tolerance);
  }

  // "they come within D m of each other near P": the closest two points of the patches' 33 x 33
  // parameter grids (a tangent pair that only touches shows as about 0 m).
  std::string closest_approach(const std::string& a, const std::string& b) const {
    const auto find = [&](const std::string& n) {
      for (const PatchDef& p : in_.patches)
        if (p.name == n) return &p;
      return static_cast<const PatchDef*>(nullptr);
    };
    const PatchDef *pa = find(a), *pb = find(b);
    if (!pa || !pb) return "one of them is not in the model";
    const StructuredGrid ga = pa->patch.grid(33, 33), gb = pb->patch.grid(33, 33);
    double best = 1e300;
    Vec3 at{};
    for (const Vec3& p : ga.points)
      for (const Vec3& q : gb.points)
        if (const double d = distance(p, q); d < best) {
          best = d;
          at = 0.5 * (p + q);
        }
    return fmt::format(
        "they come within {:.3g} m of each other near {}{}", best, fmt_point(at),
        best <= 0.05 * in_.edge_length() ? ": they touch or are tangent there without crossing" : "");
  }

  std::string curve_of(Index patch, int edge) const {
    return in_.curves[in_.patches[patch].curves[edge]].name;
  }

  void throw_if_problems() {
    if (!problems_.empty()) throw InvalidInput(problems_);
  }

  // ---- the cut model ----------------------------------------------------------------------------

  struct Split {
    Index first = kNone, second = kNone;  // the halves in the new curve list (first: from control point 0)
    Vec3 at{};
  };

  Model cut_patches() const {
    Model out = in_;
    if (crossings_.empty()) return out;
    out.patches.clear();
    std::vector<char> split_curve(in_.curves.size(), 0);
    std::map<Index, Split> splits;               // model curve -> its halves
    std::map<Index, std::vector<PatchDef>> cut;  // model patch -> what replaces it
    for (const Crossing& c : crossings_) {
      const Vec3 p0 = c.end_point(0), p1 = c.end_point(1);
      CurveDef d;
      d.name = name(c.a) + "|" + name(c.b);
      d.curve = c.curved ? c.curved->curve : NurbsCurve(1, {p0, p1});
      d.source = "derived:intersection";
      d.where = c.rule->where;
      const Index dc = static_cast<Index>(out.curves.size());
      out.curves.push_back(d);
      for (int k = 0; k < 2; ++k) {
        const double na = c.curved ? c.curved->param_a[k] : std::nan(""),
                     nb = c.curved ? c.curved->param_b[k] : na;
        split(out, splits, in_.patches[c.a].curves[c.edge_a[k]], k == 0 ? p0 : p1, na);
        split(out, splits, in_.patches[c.b].curves[c.edge_b[k]], k == 0 ? p0 : p1, nb);
      }
      const bool a_ends = c.rule->kind == IntersectionRuleKind::EndsAt && c.rule->surface == name(c.a);
      const bool b_ends = c.rule->kind == IntersectionRuleKind::EndsAt && c.rule->surface == name(c.b);
      cut[c.a] = halves(out, c, c.a, dc, splits, a_ends ? c.b : kNone);
      cut[c.b] = halves(out, c, c.b, dc, splits, b_ends ? c.a : kNone);
      DerivedIntersection r;
      r.surface_a = name(c.a);
      r.surface_b = name(c.b);
      r.rule = c.rule->kind;
      if (c.rule->kind == IntersectionRuleKind::EndsAt) r.ends = c.rule->surface;
      r.curve = d.name;
      r.from = p0;
      r.to = p1;
      r.from_on = {curve_of(c.a, c.edge_a[0]), curve_of(c.b, c.edge_b[0])};
      r.to_on = {curve_of(c.a, c.edge_a[1]), curve_of(c.b, c.edge_b[1])};
      r.length_m = c.length();
      // Planar patches: the straight curve lies on both.
      r.max_distance_m = c.curved ? std::max(c.curved->max_gap, c.curved->fit_error) : 0;
      r.exact = !c.curved && exactly(c.end[0]) && exactly(c.end[1]);
      r.where = c.rule->where;
      out.intersections.push_back(r);
    }
    for (Index p = 0; p < static_cast<Index>(in_.patches.size()); ++p) {
      if (auto it = cut.find(p); it != cut.end())
        for (auto& h : it->second) out.patches.push_back(std::move(h));
      else
        out.patches.push_back(in_.patches[p]);
    }
    for (const auto& [c, s] : splits) split_curve[c] = 1;
    drop_curves(out, split_curve);
    return out;
  }

  // Cuts model curve c at `at` (curve parameter `param` on a curved curve; a straight one is cut at
  // the point itself). The halves share `at` bit for bit.
  void split(Model& out, std::map<Index, Split>& splits, Index c, const Vec3& at, double param) const {
    if (auto it = splits.find(c); it != splits.end()) {
      if (!(it->second.at == at))
        throw InvalidInput(
            {{in_.curves[c].where, fmt::format("curve '{}'", in_.curves[c].name),
              "two intersection curves end on it; sbrm cuts a curve at one point so far: split it "
              "by hand"}});
      return;
    }
    const CurveDef& cd = in_.curves[c];
    const auto& cp = cd.curve.control_points();
    Split s;
    s.at = at;
    const bool straight = cd.curve.degree() == 1 && cp.size() == 2;
    std::pair<NurbsCurve, NurbsCurve> pieces;
    if (!straight) {
      pieces = cd.curve.split(param);
      auto with_end = [&](const NurbsCurve& k, bool first) {
        std::vector<Vec3> ctrl = k.control_points();
        (first ? ctrl.front() : ctrl.back()) = at;
        return NurbsCurve(k.degree(), ctrl, k.is_rational() ? k.weights() : std::vector<double>{}, k.knots());
      };
      pieces = {with_end(pieces.first, false), with_end(pieces.second, true)};
    }
    for (int h = 0; h < 2; ++h) {
      CurveDef half;
      half.name = cd.name + (h == 0 ? ":1" : ":2");
      if (straight)
        half.curve = NurbsCurve(1, h == 0 ? std::vector<Vec3>{cp[0], at} : std::vector<Vec3>{at, cp[1]});
      else
        half.curve = h == 0 ? pieces.first : pieces.second;
      half.source = "derived:split";
      half.where = cd.where;
      (h == 0 ? s.first : s.second) = static_cast<Index>(out.curves.size());
      out.curves.push_back(half);
    }
    splits[c] = s;
  }

  // The half of the split curve on `edge` of the patch that touches corner `corner`.
  Index half_at(const Model& out, const std::map<Index, Split>& splits, Index patch, int edge,
                int corner) const {
    const Index c = in_.patches[patch].curves[edge];
    const Split& s = splits.at(c);
    const Vec3 k = in_.patches[patch].patch.corner(corner);
    const auto& cp0 = out.curves[s.first].curve.control_points()[0];
    const auto& cp1 = out.curves[s.second].curve.control_points()[1];
    return distance(k, cp0) <= distance(k, cp1) ? s.first : s.second;
  }

  // The two patches `patch` (c.a or c.b) becomes when cut along the derived curve dc from one edge
  // to the opposite one; only the part on the rule's keep side of `ends_at` when that is set.
  std::vector<PatchDef> halves(const Model& out, const Crossing& c, Index patch, Index dc,
                               const std::map<Index, Split>& splits, Index ends_at) const {
    const PatchDef& pd = in_.patches[patch];
    const std::array<int, 2>& e = patch == c.a ? c.edge_a : c.edge_b;
    std::array<std::array<Index, 4>, 2> curves;
    std::array<std::array<int, 4>, 2> parent_edge;  // the model patch's edge each curve lies on (-1: dc)
    // Corners (u,v): 0 (0,0), 1 (1,0), 2 (0,1), 3 (1,1). Edges: 0 v=0 (0-1), 1 v=1 (2-3), 2 u=0 (0-2), 3 u=1
    // (1-3).
    std::array<int, 2> corner_of_half;  // a corner of each half, off the cut
    if (e[0] <= 1) {                    // cut across u: from the v=0 edge to the v=1 edge
      curves[0] = {half_at(out, splits, patch, 0, 0), half_at(out, splits, patch, 1, 2), pd.curves[2], dc};
      curves[1] = {half_at(out, splits, patch, 0, 1), half_at(out, splits, patch, 1, 3), dc, pd.curves[3]};
      parent_edge[0] = {0, 1, 2, -1};
      parent_edge[1] = {0, 1, -1, 3};
      corner_of_half = {0, 1};
    } else {  // cut across v: from the u=0 edge to the u=1 edge
      curves[0] = {pd.curves[0], dc, half_at(out, splits, patch, 2, 0), half_at(out, splits, patch, 3, 1)};
      curves[1] = {dc, pd.curves[1], half_at(out, splits, patch, 2, 2), half_at(out, splits, patch, 3, 3)};
      parent_edge[0] = {0, -1, 2, 3};
      parent_edge[1] = {-1, 1, 2, 3};
      corner_of_half = {0, 2};
    }
    std::vector<PatchDef> result;
    auto side = [&](const Vec3& p) { return side_of(ends_at, p); };
    const bool curved_patch = c.curved && !planar_quad(in_, patch);
    for (int h = 0; h < 2; ++h) {
      if (ends_at != kNone &&
          side(probe(c, patch, corner_of_half[h], side)) != side(keep_point(c, c.rule->keep_side)))
        continue;
      PatchDef sub;
      sub.name = pd.name + (h == 0 ? ":1" : ":2");
      sub.curves = curves[h];
      sub.role = pd.role;
      sub.where = pd.where;
      sub.origin = pd.name;
      std::array<std::string, 4> names;
      for (int k = 0; k < 4; ++k) names[k] = out.curves[sub.curves[k]].name;
      sub.patch = CoonsPatch({out.curves[sub.curves[0]].curve, out.curves[sub.curves[1]].curve,
                              out.curves[sub.curves[2]].curve, out.curves[sub.curves[3]].curve},
                             in_.mesh.tolerance, names);
      if (curved_patch) sub.within = within(out, c, patch, sub, parent_edge[h]);
      result.push_back(std::move(sub));
    }
    return result;
  }

  // A point of the half of `patch` that holds `corner`, to tell which side of the other patch the
  // half lies on. Planar crossings: the corner itself (the plane's side is exact everywhere).
  // Curved ones: a point just across the middle of the derived curve, straight across the cut in
  // the patch's parameters (a tenth of the half's width, more while it is within mesh.tolerance of
  // the other patch), where the other surface's closest point and normal are those of the crossing,
  // not of a far edge.
  template <class Side>
  Vec3 probe(const Crossing& c, Index patch, int corner, const Side& side) const {
    const CoonsPatch& s = in_.patches[patch].patch;
    if (!c.curved) return s.corner(corner);
    const auto& track = patch == c.a ? c.curved->uv_a : c.curved->uv_b;
    const std::array<int, 2>& e = patch == c.a ? c.edge_a : c.edge_b;
    const std::array<double, 2> mid = track[track.size() / 2];
    const int k = e[0] <= kEdgeV1 ? 0 : 1;  // a cut from a v-edge to the other runs along v: cross in u
    const double to = (corner >> k) & 1 ? 1.0 : 0.0;
    Vec3 p = s.corner(corner);
    for (double f = 0.1; f <= 1; f *= 2) {
      std::array<double, 2> at = mid;
      at[k] = mid[k] + f * (to - mid[k]);
      p = s.point(at[0], at[1]);
      if (side(p) != 0) break;
    }
    return p;
  }

  // Where the part `sub` of curved model patch `patch` lies on its surface (core/model.hpp
  // PatchWithin): each edge's curve parameters mapped to the model patch's (u, v).
  std::shared_ptr<const PatchWithin> within(const Model& out, const Crossing& c, Index patch,
                                            const PatchDef& sub,
                                            const std::array<int, 4>& parent_edge) const {
    const PatchDef& pd = in_.patches[patch];
    auto w = std::make_shared<PatchWithin>();
    w->surface = pd.patch;
    for (int k = 0; k < 4; ++k) {
      const NurbsCurve& curve = out.curves[sub.curves[k]].curve;
      const int pe = parent_edge[k];
      if (pe < 0) {  // the derived curve: its points' parameters on this patch, then projected
        w->curve_u[k] = c.curved->t;
        w->uv[k] = patch == c.a ? c.curved->uv_a : c.curved->uv_b;
        w->project[k] = true;
        continue;
      }
      // A model edge or a piece of one: its ends located on the model edge's curve; the pieces keep
      // the curve's parametrisation (knot insertion), a straight piece is linear in it.
      const NurbsCurve& whole = pd.patch.curve(pe);
      w->curve_u[k] = {curve.u_min(), curve.u_max()};
      for (const Vec3& end : {curve.start(), curve.end()}) {
        const double t = pd.patch.patch_param(pe, whole.closest_point(end).u);
        w->uv[k].push_back(edge_uv(pe, t));
      }
    }
    return w;
  }

  // Removes the curves that were split (their halves replace them) and those that only a part
  // dropped by an ends_at rule used; the model's own unused curves stay, as before.
  void drop_curves(Model& out, const std::vector<char>& split_curve) const {
    std::vector<char> used(out.curves.size(), 0), unused_before(in_.curves.size(), 1);
    for (const auto& p : in_.patches)
      for (Index c : p.curves) unused_before[c] = 0;
    for (const auto& p : out.patches)
      for (Index c : p.curves) used[c] = 1;
    std::vector<Index> index(out.curves.size(), kNone);
    std::vector<CurveDef> kept;
    for (size_t c = 0; c < out.curves.size(); ++c) {
      const bool original = c < in_.curves.size();
      const bool keep = used[c] || (original && unused_before[c] && !split_curve[c]);
      if (!keep) continue;
      index[c] = static_cast<Index>(kept.size());
      kept.push_back(std::move(out.curves[c]));
    }
    out.curves = std::move(kept);
    for (auto& p : out.patches)
      for (Index& c : p.curves) c = index[c];
  }
};

}  // namespace

Model resolve_intersections(const Model& m) {
  if (m.intersections_resolved) return m;
  return Resolver(m).run();
}

}  // namespace sbrm
