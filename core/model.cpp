#include "core/model.hpp"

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
