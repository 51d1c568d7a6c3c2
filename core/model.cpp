#include "core/model.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace sbrm {

std::array<double, 2> PatchWithin::uv_at(int e, double cu) const {
  const auto& us = curve_u[e];
  const auto& w = uv[e];
  if (cu <= us.front()) return w.front();
  if (cu >= us.back()) return w.back();
  const size_t k = static_cast<size_t>(std::upper_bound(us.begin(), us.end(), cu) - us.begin());
  const double a = (cu - us[k - 1]) / (us[k] - us[k - 1]);
  return {(1 - a) * w[k - 1][0] + a * w[k][0], (1 - a) * w[k - 1][1] + a * w[k][1]};
}

std::shared_ptr<const PatchWithin> PatchWithin::by_projection(const CoonsPatch& surface,
                                                              const std::array<const NurbsCurve*, 4>& edges,
                                                              double tolerance) {
  auto w = std::make_shared<PatchWithin>();
  w->surface = surface;
  // A coarse grid of the surface: the start of each projection.
  constexpr int n = 33;
  const StructuredGrid g = surface.grid(n, n);
  auto project = [&](const Vec3& p, const std::array<double, 2>* from) {
    std::array<double, 2> start{};
    if (from) {
      start = *from;
    } else {
      size_t best = 0;
      for (size_t i = 1; i < g.points.size(); ++i)
        if (distance(g.points[i], p) < distance(g.points[best], p)) best = i;
      start = {static_cast<double>(best % n) / (n - 1), static_cast<double>(best / n) / (n - 1)};
    }
    return surface.closest_point(p, start[0], start[1]);
  };
  for (int k = 0; k < 4; ++k) {
    const NurbsCurve& c = *edges[k];
    const double a = c.u_min(), b = c.u_max();
    bool located = false;
    for (int e = 0; e < 4 && !located; ++e) {  // a piece of one of the surface's edges
      const NurbsCurve& se = surface.curve(e);
      const auto p0 = se.closest_point(c.start()), p1 = se.closest_point(c.end());
      const auto pm = se.closest_point(c.point(0.5 * (a + b)));
      if (std::max({p0.distance, p1.distance, pm.distance}) > tolerance) continue;
      w->curve_u[k] = {a, b};
      w->uv[k] = {edge_uv(e, surface.patch_param(e, p0.u)), edge_uv(e, surface.patch_param(e, p1.u))};
      located = true;
    }
    if (located) continue;
    // Any other curve (a derived one): sampled densely, each sample projected from the last.
    const int m = std::max(33, 4 * c.num_control_points() + 1);
    w->project[k] = true;
    for (int i = 0; i < m; ++i) {
      const double u = i == m - 1 ? b : a + (b - a) * i / (m - 1);
      const auto pr = project(c.point(u), w->uv[k].empty() ? nullptr : &w->uv[k].back());
      if (pr.distance > tolerance)
        throw InvalidInput(
            fmt::format("its edge {} leaves the surface it lies on (on_surface): its point at "
                        "parameter {:.6g} is {:.3g} m from it, more than mesh.tolerance {} m",
                        k, u, pr.distance, tolerance));
      w->curve_u[k].push_back(u);
      w->uv[k].push_back({pr.u, pr.v});
    }
  }
  return w;
}

Index Model::find_curve(const std::string& n) const {
  for (size_t i = 0; i < curves.size(); ++i)
    if (curves[i].name == n) return static_cast<Index>(i);
  return kNone;
}

double Model::edge_length() const {
  if (mesh.target_edge_length > 0) return mesh.target_edge_length;
  const Vec3 e = box.extent();
  return std::max(e.x, e.y) / 20.0;
}

double Model::well_spacing() const { return mesh.well_spacing > 0 ? mesh.well_spacing : 0.5 * edge_length(); }

const char* to_string(PatchRole r) {
  switch (r) {
    case PatchRole::Top:
      return "top";
    case PatchRole::Bottom:
      return "bottom";
    case PatchRole::Horizon:
      return "horizon";
    case PatchRole::Fault:
      return "fault";
    case PatchRole::Other:
      return "other";
    case PatchRole::Unspecified:
      break;
  }
  return "";
}

const char* to_string(IntersectionRuleKind k) {
  return k == IntersectionRuleKind::Cross ? "cross" : "ends_at";
}

std::optional<PatchRole> parse_patch_role(std::string_view s) {
  for (PatchRole r :
       {PatchRole::Top, PatchRole::Bottom, PatchRole::Horizon, PatchRole::Fault, PatchRole::Other})
    if (s == to_string(r)) return r;
  return std::nullopt;
}

}  // namespace sbrm
