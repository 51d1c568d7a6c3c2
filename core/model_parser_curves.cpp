// The model reader's curves: NURBS curves given by their control points (and weights, knots) or
// fitted to measured points; model curves and well trajectories share the body.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/model_parser.hpp"
#include "core/nurbs_fit.hpp"

namespace sbrm::detail {

void ModelReader::read_curves(const YAML::Node& n, Model& m) {
  read_named_list(
      n, "curves", "curve", [&](const YAML::Node& e, const std::string& name, const std::string& obj) {
        curve_names_.push_back(name);
        if (!check_map(e, obj, "a curve",
                       {"name", "description", "degree", "control_points", "weights", "knots", "fit"}))
          return;
        std::string source;
        auto c = read_curve_body(e, obj, source);
        if (!c) {
          curve_index_[name] = kNone;  // defined, but broken: do not report it as missing later
          return;
        }
        if (box_ok()) check_curve_in_box(*c, m.box, m.mesh.tolerance, e, obj, "the curve");
        curve_index_[name] = static_cast<Index>(m.curves.size());
        m.curves.push_back({name, *c, source, loc(e)});
      });
}

std::optional<NurbsCurve> ModelReader::read_curve_body(const YAML::Node& n, const std::string& obj,
                                                       std::string& source) {
  const bool has_fit = n["fit"].IsDefined();
  const bool has_cp = n["control_points"].IsDefined();
  if (has_fit && (has_cp || n["degree"].IsDefined() || n["knots"].IsDefined() || n["weights"].IsDefined())) {
    error(n["fit"], obj, "give either 'fit' or 'degree'/'control_points'/'knots'/'weights', not both");
    return std::nullopt;
  }
  if (has_fit) return read_fit(n["fit"], obj, source);
  source = "control_points";
  const YAML::Node dn = need(n, "degree", obj, "the polynomial degree, e.g. 2 for quadratic");
  const YAML::Node cn = need(n, "control_points", obj, "a list of control points [[x, y, z], ...], or 'fit'");
  if (!dn.IsDefined() || dn.IsNull() || !cn.IsDefined() || cn.IsNull()) return std::nullopt;
  auto degree = integer(dn, obj, "degree");
  auto ctrl = points(cn, obj, "control points", 2);
  if (!degree || !ctrl) return std::nullopt;
  const int p = *degree;
  const int np = static_cast<int>(ctrl->size());
  bool ok = true;
  if (p < 1 || p > NurbsCurve::kMaxDegree) {
    error(dn, obj, fmt::format("degree {} is not supported; expected 1..{}", p, NurbsCurve::kMaxDegree));
    return std::nullopt;
  }
  if (np < p + 1) {
    error(dn, obj,
          fmt::format("degree {} is too high for {} control points: degree {} needs at least {} "
                      "control points (lower the degree to at most {} or add control points)",
                      p, np, p, p + 1, np - 1));
    return std::nullopt;
  }
  std::vector<double> weights;
  if (const YAML::Node wn = n["weights"]; wn.IsDefined()) {
    auto w = read_weights(wn, obj, np, ok);
    if (!w) return std::nullopt;
    weights = *w;
  }
  std::vector<double> knots;
  if (const YAML::Node kn = n["knots"]; kn.IsDefined()) {
    auto k = read_knots(kn, obj, np, p);
    if (!k) return std::nullopt;
    knots = *k;
  }
  if (!ok) return std::nullopt;
  if (!weights.empty() && !standard_weights(n["weights"], obj, p, np, weights)) return std::nullopt;
  return NurbsCurve(p, *ctrl, weights, knots);
}

std::optional<std::vector<double>> ModelReader::read_weights(const YAML::Node& wn, const std::string& obj,
                                                             int np, bool& ok) {
  auto w = numbers(wn, obj, "weights");
  if (!w) return std::nullopt;
  if (static_cast<int>(w->size()) != np) {
    error(wn, obj,
          fmt::format("{} weights given for {} control points; expected one weight per control point",
                      w->size(), np));
    ok = false;
  }
  for (size_t i = 0; i < w->size(); ++i)
    if (!((*w)[i] > 0)) {
      error(wn[i], obj, fmt::format("weight {} is {:g}; weights must be positive (> 0)", i + 1, (*w)[i]));
      ok = false;
    }
  return w;
}

bool ModelReader::standard_weights(const YAML::Node& wn, const std::string& obj, int p, int np,
                                   std::vector<double>& w) {
  // One span (a rational Bezier curve): the Moebius reparametrisation w_i -> w_i c^i, then a
  // common factor, gives the same curve with end weights 1, its standard form. Computed in
  // logarithms, so [1e-300, 2, 1e300] becomes [1, 2, 1] exactly where [1, 2, 1] is meant.
  if (np == p + 1 && w.front() != w.back()) {
    const double log_c = (std::log(w.front()) - std::log(w.back())) / p;
    const double log_w0 = std::log(w.front());
    for (int i = 0; i < np; ++i) w[i] = std::exp(std::log(w[i]) + i * log_c - log_w0);
    w.front() = w.back() = 1.0;
  }
  const auto [lo, hi] = std::minmax_element(w.begin(), w.end());
  if (*hi / *lo > kMaxWeightRatio || !std::isfinite(*hi / *lo)) {
    error(wn, obj,
          fmt::format("weights range from {:g} (weight {}) to {:g} (weight {}), a ratio above {:g}{}; such a "
                      "curve crowds its parameter at one end, and its samples, arc length and region "
                      "volumes would lose accuracy: rewrite the curve with weights of similar size (a "
                      "single-span curve is brought to end weights 1 automatically) or split it",
                      *lo, lo - w.begin() + 1, *hi, hi - w.begin() + 1, kMaxWeightRatio,
                      np == p + 1 ? " even in standard form (end weights 1)" : ""));
    return false;
  }
  return true;
}

std::optional<std::vector<double>> ModelReader::read_knots(const YAML::Node& kn, const std::string& obj,
                                                           int np, int p) {
  auto k = numbers(kn, obj, "knots");
  if (!k) return std::nullopt;
  const int expected = np + p + 1;
  if (static_cast<int>(k->size()) != expected) {
    error(kn, obj,
          fmt::format("knot vector has {} values, expected {} (number of control points {} + "
                      "degree {} + 1)",
                      k->size(), expected, np, p));
    return std::nullopt;
  }
  for (size_t i = 1; i < k->size(); ++i)
    if ((*k)[i] < (*k)[i - 1]) {
      error(kn[i], obj,
            fmt::format("knot vector decreases at knot {}: {:g} after {:g}; knots must be "
                        "non-decreasing",
                        i + 1, (*k)[i], (*k)[i - 1]));
      return std::nullopt;
    }
  for (int i = 1; i <= p; ++i)
    if ((*k)[i] != (*k)[0] || (*k)[k->size() - 1 - i] != k->back()) {
      error(kn, obj,
            fmt::format("knot vector is not clamped: the first {0} and the last {0} knots must be "
                        "equal (degree + 1), so that the curve starts and ends at its end "
                        "control points",
                        p + 1));
      return std::nullopt;
    }
  if (!(k->back() > k->front())) {
    error(kn, obj, "knot vector spans an empty parameter range; expected first knot < last knot");
    return std::nullopt;
  }
  for (size_t i = p + 1; i + p + 1 < k->size();) {
    size_t j = i;
    while (j + 1 < k->size() && (*k)[j + 1] == (*k)[i]) ++j;
    const int mult = static_cast<int>(j - i + 1);
    if (mult > p) {
      error(kn[i], obj,
            fmt::format("interior knot {:g} is repeated {} times; at most the degree ({}) times, "
                        "or the curve breaks apart there",
                        (*k)[i], mult, p));
      return std::nullopt;
    }
    i = j + 1;
  }
  return k;
}

std::optional<NurbsCurve> ModelReader::read_fit(const YAML::Node& n, const std::string& obj,
                                                std::string& source) {
  if (!check_map(n, obj, "a fit", {"points", "method", "degree", "num_control_points", "parametrisation"}))
    return std::nullopt;
  auto method = std::optional<std::string>("interpolate");
  if (n["method"].IsDefined())
    method = choice(n["method"], obj, "fit method", {"interpolate", "least_squares"});
  int degree = 2;
  if (n["degree"].IsDefined()) {
    auto d = integer(n["degree"], obj, "fit degree");
    if (!d) return std::nullopt;
    if (*d < 1 || *d > NurbsCurve::kMaxDegree) {
      error(n["degree"], obj,
            fmt::format("fit degree {} is not supported; expected 1..{}", *d, NurbsCurve::kMaxDegree));
      return std::nullopt;
    }
    degree = *d;
  }
  Parametrisation kind = Parametrisation::Centripetal;
  if (n["parametrisation"].IsDefined()) {
    auto s = choice(n["parametrisation"], obj, "parametrisation", {"centripetal", "chord_length", "uniform"});
    if (!s) return std::nullopt;
    parse_parametrisation(*s, kind);
  }
  const YAML::Node pn = need(n, "points", obj, "the measured points [[x, y, z], ...] to fit");
  if (!pn.IsDefined() || pn.IsNull() || !method) return std::nullopt;
  auto pts = points(pn, obj, "fit points", 2);
  if (!pts) return std::nullopt;
  for (size_t i = 1; i < pts->size(); ++i)
    if (distance((*pts)[i], (*pts)[i - 1]) == 0) {
      error(pn[i], obj,
            fmt::format("fit points {} and {} coincide at {}; consecutive points must differ", i, i + 1,
                        fmt_point((*pts)[i])));
      return std::nullopt;
    }
  if (*method == "interpolate") {
    source = "fit:interpolate";
    return interpolate(n, obj, *pts, degree, kind);
  }
  source = "fit:least_squares";
  return least_squares(n, obj, *pts, degree, kind);
}

std::optional<NurbsCurve> ModelReader::interpolate(const YAML::Node& n, const std::string& obj,
                                                   const std::vector<Vec3>& pts, int degree,
                                                   Parametrisation kind) {
  if (n["num_control_points"].IsDefined()) {
    error(n["num_control_points"], obj,
          "num_control_points applies to method least_squares only; "
          "interpolation uses one control point per point");
    return std::nullopt;
  }
  const int np = static_cast<int>(pts.size());
  if (np < degree + 1) {
    error(
        n["points"], obj,
        fmt::format("interpolation of degree {} needs at least {} points, found {}", degree, degree + 1, np));
    return std::nullopt;
  }
  return interpolate_curve(pts, degree, kind);
}

std::optional<NurbsCurve> ModelReader::least_squares(const YAML::Node& n, const std::string& obj,
                                                     const std::vector<Vec3>& pts, int degree,
                                                     Parametrisation kind) {
  const YAML::Node cn =
      need(n, "num_control_points", obj, "how many control points the least-squares curve has");
  if (!cn.IsDefined() || cn.IsNull()) return std::nullopt;
  auto nc = integer(cn, obj, "num_control_points");
  if (!nc) return std::nullopt;
  const int np = static_cast<int>(pts.size());
  if (*nc < degree + 1 || *nc > np) {
    error(cn, obj,
          fmt::format("num_control_points is {}; expected between degree + 1 = {} and the number of "
                      "points {}",
                      *nc, degree + 1, np));
    return std::nullopt;
  }
  return approximate_curve(pts, degree, *nc, kind);
}

void ModelReader::check_curve_in_box(const NurbsCurve& c, const BBox3& box, double tol, const YAML::Node& n,
                                     const std::string& obj, const char* what) {
  const int samples = 32 * c.num_spans() + 1;
  for (int i = 0; i < samples; ++i) {
    const double u = c.u_min() + (c.u_max() - c.u_min()) * i / (samples - 1);
    const Vec3 p = c.point(u);
    if (!box.contains(p, tol)) {
      error(n, obj,
            fmt::format("{} leaves the box at {} (parameter {:g}); expected it inside the box {}", what,
                        fmt_point(p), u, fmt_box(box)));
      return;
    }
  }
}

}  // namespace sbrm::detail
