// Model file reader: YAML (yaml-cpp) or JSON, validated with messages a geologist understands.
// Every problem is collected (not just the first) with file:line:column, the object and what was
// expected; unknown keys get the nearest valid key as a suggestion.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/io/yaml_reader.hpp"
#include "core/model.hpp"
#include "core/nurbs_fit.hpp"

namespace sbrm {
namespace {

using Keys = std::vector<std::string_view>;

std::string kind_of(const YAML::Node& n) { return yaml_kind(n); }

std::string fmt_point(const Vec3& p) { return fmt::format("({:g}, {:g}, {:g})", p.x, p.y, p.z); }

std::string fmt_box(const BBox3& b) {
  return fmt::format("x [{:g}, {:g}], y [{:g}, {:g}], z [{:g}, {:g}]", b.min.x, b.max.x, b.min.y, b.max.y,
                     b.min.z, b.max.z);
}

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  std::vector<Diagnostic> diags;

  SourceLocation loc(const YAML::Node& n) const {
    if (!n.IsDefined()) return {file_, 0, 0};
    const YAML::Mark m = n.Mark();
    if (m.is_null()) return {file_, 0, 0};
    return {file_, m.line + 1, m.column + 1};
  }
  void error(const SourceLocation& where, const std::string& obj, const std::string& msg) {
    diags.push_back({where, obj, msg});
  }
  void error(const YAML::Node& n, const std::string& obj, const std::string& msg) { error(loc(n), obj, msg); }

  // Checks that n is a mapping with only known keys (and no key twice); reports the rest.
  bool check_map(const YAML::Node& n, const std::string& obj, const std::string& what, const Keys& keys) {
    if (!n.IsMap()) {
      error(n, obj,
            fmt::format("expected {} (a mapping with keys {}), found {}", what,
                        join(std::vector<std::string>(keys.begin(), keys.end())), kind_of(n)));
      return false;
    }
    std::vector<std::string> valid(keys.begin(), keys.end());
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
      if (!seen.insert(k).second) {
        error(it->first, obj, fmt::format("key '{}' appears twice; each key may appear once", k));
        continue;
      }
      if (std::find(keys.begin(), keys.end(), k) != keys.end()) continue;
      const std::string near = nearest_name(k, valid);
      if (!near.empty())
        error(it->first, obj,
              fmt::format("unknown key '{}'; did you mean '{}'? (valid keys: {})", k, near, join(valid)));
      else
        error(it->first, obj, fmt::format("unknown key '{}' (valid keys: {})", k, join(valid)));
    }
    return true;
  }

  // A required child; reports its absence at the parent.
  YAML::Node need(const YAML::Node& parent, const char* key, const std::string& obj,
                  const std::string& expected) {
    const YAML::Node c = parent[key];
    if (!c.IsDefined() || c.IsNull())
      error(parent, obj, fmt::format("missing required key '{}' ({})", key, expected));
    return c;
  }

  std::optional<double> number(const YAML::Node& n, const std::string& obj, const std::string& what) {
    if (!n.IsScalar()) {
      error(n, obj, fmt::format("{}: expected a number, found {}", what, kind_of(n)));
      return std::nullopt;
    }
    std::string s = n.Scalar();
    std::string low;
    for (char c : s) low += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (low == ".nan" || low == "nan") {
      error(n, obj, fmt::format("{} is NaN (not a number); expected a finite number", what));
      return std::nullopt;
    }
    if (low == ".inf" || low == "+.inf" || low == "-.inf" || low == "inf" || low == "-inf" ||
        low == "infinity" || low == "-infinity") {
      error(n, obj, fmt::format("{} is infinite ({}); expected a finite number", what, s));
      return std::nullopt;
    }
    auto parse = [](const std::string& t, double& out) {
      if (t.empty()) return false;
      char* end = nullptr;
      out = std::strtod(t.c_str(), &end);
      return end == t.c_str() + t.size();
    };
    double v = 0;
    const size_t slash = s.find('/');
    if (slash != std::string::npos) {  // a fraction such as 1/3, as in the NURBS Toolbox scripts
      double a = 0, b = 0;
      if (!parse(s.substr(0, slash), a) || !parse(s.substr(slash + 1), b) || b == 0) {
        error(n, obj, fmt::format("{}: '{}' is not a number or a fraction a/b", what, s));
        return std::nullopt;
      }
      v = a / b;
    } else if (!parse(s, v)) {
      error(n, obj, fmt::format("{}: '{}' is not a number", what, s));
      return std::nullopt;
    }
    if (!std::isfinite(v)) {
      error(n, obj, fmt::format("{} ({}) is not finite; expected a finite number", what, s));
      return std::nullopt;
    }
    return v;
  }

  std::optional<int> integer(const YAML::Node& n, const std::string& obj, const std::string& what) {
    auto v = number(n, obj, what);
    if (!v) return std::nullopt;
    if (*v != std::floor(*v) || std::abs(*v) > 1e9) {
      error(n, obj, fmt::format("{} must be a whole number, got {}", what, n.Scalar()));
      return std::nullopt;
    }
    return static_cast<int>(*v);
  }

  std::optional<std::string> text(const YAML::Node& n, const std::string& obj, const std::string& what) {
    if (!n.IsScalar() || n.Scalar().empty()) {
      error(n, obj, fmt::format("{}: expected a non-empty text, found {}", what, kind_of(n)));
      return std::nullopt;
    }
    return n.Scalar();
  }

  std::optional<std::string> choice(const YAML::Node& n, const std::string& obj, const std::string& what,
                                    const std::vector<std::string>& options) {
    auto s = text(n, obj, what);
    if (!s) return std::nullopt;
    if (std::find(options.begin(), options.end(), *s) != options.end()) return s;
    const std::string near = nearest_name(*s, options);
    error(n, obj,
          fmt::format("{} '{}' is not one of {}{}", what, *s, join(options, " | "),
                      near.empty() ? "" : fmt::format("; did you mean '{}'?", near)));
    return std::nullopt;
  }

  std::optional<Vec3> point(const YAML::Node& n, const std::string& obj, const std::string& what) {
    if (!n.IsSequence() || n.size() != 3) {
      error(n, obj, fmt::format("{}: expected a point [x, y, z], found {}", what, kind_of(n)));
      return std::nullopt;
    }
    Vec3 p;
    bool ok = true;
    static const char* axis[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      auto v = number(n[k], obj, fmt::format("{} {} coordinate", what, axis[k]));
      if (v)
        p[k] = *v;
      else
        ok = false;
    }
    return ok ? std::optional<Vec3>(p) : std::nullopt;
  }

  std::optional<std::vector<Vec3>> points(const YAML::Node& n, const std::string& obj,
                                          const std::string& what, size_t min_count) {
    if (!n.IsSequence()) {
      error(n, obj,
            fmt::format("{}: expected a list of points [[x, y, z], ...], found {}", what, kind_of(n)));
      return std::nullopt;
    }
    if (n.size() < min_count) {
      error(n, obj, fmt::format("{}: expected at least {} points, found {}", what, min_count, n.size()));
      return std::nullopt;
    }
    std::vector<Vec3> out;
    bool ok = true;
    for (size_t i = 0; i < n.size(); ++i) {
      auto p =
          point(n[i], obj, fmt::format("{} {}", what.substr(0, what.size() - (what.back() == 's')), i + 1));
      if (p)
        out.push_back(*p);
      else
        ok = false;
    }
    return ok ? std::optional(out) : std::nullopt;
  }

  std::optional<std::vector<double>> numbers(const YAML::Node& n, const std::string& obj,
                                             const std::string& what) {
    if (!n.IsSequence()) {
      error(n, obj, fmt::format("{}: expected a list of numbers, found {}", what, kind_of(n)));
      return std::nullopt;
    }
    std::vector<double> out;
    bool ok = true;
    for (size_t i = 0; i < n.size(); ++i) {
      auto v = number(n[i], obj, fmt::format("{} value {}", what, i + 1));
      if (v)
        out.push_back(*v);
      else
        ok = false;
    }
    return ok ? std::optional(out) : std::nullopt;
  }

  std::optional<std::array<double, 2>> range(const YAML::Node& n, const std::string& obj,
                                             const std::string& what) {
    auto v = numbers(n, obj, what);
    if (!v) return std::nullopt;
    if (v->size() != 2 || !((*v)[0] < (*v)[1])) {
      error(n, obj, fmt::format("{}: expected [min, max] with min < max", what));
      return std::nullopt;
    }
    return std::array<double, 2>{(*v)[0], (*v)[1]};
  }

  // ---- the model's parts -------------------------------------------------------------------

  void read_box(const YAML::Node& n, Model& m) {
    const std::string obj = "box";
    if (!check_map(n, obj, "the box", {"x", "y", "z"})) return;
    static const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      const YAML::Node c = need(n, axes[k], obj, fmt::format("the {} range [min, max] in metres", axes[k]));
      if (!c.IsDefined() || c.IsNull()) continue;
      if (auto r = range(c, obj, fmt::format("{} range", axes[k]))) {
        m.box.min[k] = (*r)[0];
        m.box.max[k] = (*r)[1];
        box_axes_ok_[k] = true;
      }
    }
  }
  bool box_ok() const { return box_axes_ok_[0] && box_axes_ok_[1] && box_axes_ok_[2]; }

  // The body of a NURBS curve definition (a model curve or a well trajectory).
  std::optional<NurbsCurve> read_curve_body(const YAML::Node& n, const std::string& obj,
                                            std::string& source) {
    const bool has_fit = n["fit"].IsDefined();
    const bool has_cp = n["control_points"].IsDefined();
    if (has_fit &&
        (has_cp || n["degree"].IsDefined() || n["knots"].IsDefined() || n["weights"].IsDefined())) {
      error(n["fit"], obj, "give either 'fit' or 'degree'/'control_points'/'knots'/'weights', not both");
      return std::nullopt;
    }
    if (has_fit) return read_fit(n["fit"], obj, source);
    source = "control_points";
    const YAML::Node dn = need(n, "degree", obj, "the polynomial degree, e.g. 2 for quadratic");
    const YAML::Node cn =
        need(n, "control_points", obj, "a list of control points [[x, y, z], ...], or 'fit'");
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
      weights = *w;
    }
    std::vector<double> knots;
    if (const YAML::Node kn = n["knots"]; kn.IsDefined()) {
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
      knots = *k;
    }
    if (!ok) return std::nullopt;
    return NurbsCurve(p, *ctrl, weights, knots);
  }

  std::optional<NurbsCurve> read_fit(const YAML::Node& n, const std::string& obj, std::string& source) {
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
      auto s =
          choice(n["parametrisation"], obj, "parametrisation", {"centripetal", "chord_length", "uniform"});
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
    const int np = static_cast<int>(pts->size());
    if (*method == "interpolate") {
      source = "fit:interpolate";
      if (n["num_control_points"].IsDefined()) {
        error(n["num_control_points"], obj,
              "num_control_points applies to method least_squares only; "
              "interpolation uses one control point per point");
        return std::nullopt;
      }
      if (np < degree + 1) {
        error(pn, obj,
              fmt::format("interpolation of degree {} needs at least {} points, found {}", degree, degree + 1,
                          np));
        return std::nullopt;
      }
      return interpolate_curve(*pts, degree, kind);
    }
    source = "fit:least_squares";
    const YAML::Node cn =
        need(n, "num_control_points", obj, "how many control points the least-squares curve has");
    if (!cn.IsDefined() || cn.IsNull()) return std::nullopt;
    auto nc = integer(cn, obj, "num_control_points");
    if (!nc) return std::nullopt;
    if (*nc < degree + 1 || *nc > np) {
      error(cn, obj,
            fmt::format("num_control_points is {}; expected between degree + 1 = {} and the number of "
                        "points {}",
                        *nc, degree + 1, np));
      return std::nullopt;
    }
    return approximate_curve(*pts, degree, *nc, kind);
  }

  // Reports the first point of the curve outside the box (sampled densely).
  void check_curve_in_box(const NurbsCurve& c, const BBox3& box, double tol, const YAML::Node& n,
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

  // A list of named objects; calls f(node, name, obj) for each with a fresh, unique name.
  template <class F>
  void read_named_list(const YAML::Node& n, const char* section, const char* kind, F f) {
    if (!n.IsDefined() || n.IsNull()) return;
    if (!n.IsSequence()) {
      error(n, section,
            fmt::format("expected a list of {}s ('- name: ...' entries), found {}", kind, kind_of(n)));
      return;
    }
    std::map<std::string, int> seen_line;
    for (size_t i = 0; i < n.size(); ++i) {
      const YAML::Node e = n[i];
      const std::string anon = fmt::format("{} {} of '{}'", kind, i + 1, section);
      if (!e.IsMap()) {
        error(e, anon, fmt::format("expected a mapping with a 'name', found {}", kind_of(e)));
        continue;
      }
      const YAML::Node nn = need(e, "name", anon, fmt::format("a unique name for the {}", kind));
      if (!nn.IsDefined() || nn.IsNull()) continue;
      auto name = text(nn, anon, "name");
      if (!name) continue;
      const std::string obj = fmt::format("{} '{}'", kind, *name);
      auto [it, fresh] = seen_line.emplace(*name, loc(nn).line);
      if (!fresh) {
        error(
            nn, obj,
            fmt::format("duplicate name: a {} named '{}' is already defined at line {}; names must be unique",
                        kind, *name, it->second));
        continue;
      }
      f(e, *name, obj);
    }
  }

  Model parse(const YAML::Node& root) {
    Model m;
    m.file = file_;
    if (!root.IsDefined() || root.IsNull()) {
      error(SourceLocation{file_, 0, 0}, "",
            "the file is empty; expected a model with at least the keys box, curves and patches "
            "(see data/README.md)");
      return m;
    }
    if (!check_map(
            root, "model", "a model",
            {"name", "description", "box", "curves", "patches", "regions", "wells", "mesh", "simulation"}))
      return m;
    if (root["name"].IsDefined())
      if (auto s = text(root["name"], "model", "name")) m.name = *s;
    if (root["description"].IsDefined() && root["description"].IsScalar())
      m.description = root["description"].Scalar();

    const YAML::Node box =
        need(root, "box", "model", "the box {x: [min, max], y: [min, max], z: [min, max]} in metres");
    if (box.IsDefined() && !box.IsNull()) read_box(box, m);

    if (root["mesh"].IsDefined()) read_mesh(root["mesh"], m.mesh);
    if (root["simulation"].IsDefined()) read_simulation(root["simulation"], m.simulation);
    const double tol = m.mesh.tolerance;

    const YAML::Node curves = need(root, "curves", "model", "a list of named NURBS curves");
    std::map<std::string, Index> curve_index;
    std::vector<std::string> all_curve_names;
    read_named_list(
        curves, "curves", "curve", [&](const YAML::Node& e, const std::string& name, const std::string& obj) {
          all_curve_names.push_back(name);
          if (!check_map(e, obj, "a curve",
                         {"name", "description", "degree", "control_points", "weights", "knots", "fit"}))
            return;
          std::string source;
          auto c = read_curve_body(e, obj, source);
          if (!c) {
            curve_index[name] = kNone;  // defined, but broken: do not report it as missing later
            return;
          }
          if (box_ok()) check_curve_in_box(*c, m.box, tol, e, obj, "the curve");
          curve_index[name] = static_cast<Index>(m.curves.size());
          m.curves.push_back({name, *c, source, loc(e)});
        });

    const YAML::Node patches = need(root, "patches", "model", "a list of Coons patches, each on four curves");
    read_named_list(
        patches, "patches", "patch",
        [&](const YAML::Node& e, const std::string& name, const std::string& obj) {
          if (!check_map(e, obj, "a patch", {"name", "description", "curves", "role", "grid"})) return;
          PatchDef pd;
          pd.name = name;
          pd.where = loc(e);
          bool ok = true;
          if (e["role"].IsDefined()) {
            auto r = choice(e["role"], obj, "role", {"top", "bottom", "horizon", "fault", "other"});
            if (r)
              pd.role = *parse_patch_role(*r);
            else
              ok = false;
          }
          if (e["grid"].IsDefined()) {
            const YAML::Node g = e["grid"];
            if (!g.IsSequence() || g.size() != 2) {
              error(g, obj,
                    fmt::format("grid: expected [nu, nv], the numbers of grid points along u and v, found {}",
                                kind_of(g)));
              ok = false;
            } else {
              auto a = integer(g[0], obj, "grid nu"), b = integer(g[1], obj, "grid nv");
              if (a && b && *a >= 2 && *b >= 2)
                pd.grid = std::array<int, 2>{*a, *b};
              else {
                if (a && b)
                  error(g, obj,
                        fmt::format("grid [{}, {}]: expected at least 2 points along u and along v", *a, *b));
                ok = false;
              }
            }
          }
          const YAML::Node cn = need(e, "curves", obj, "its four curves [v=0, v=1, u=0, u=1]");
          if (!cn.IsDefined() || cn.IsNull()) return;
          if (!cn.IsSequence() || cn.size() != 4) {
            error(
                cn, obj,
                fmt::format("expected exactly four curve names [v=0, v=1, u=0, u=1], found {}", kind_of(cn)));
            return;
          }
          std::array<std::string, 4> names;
          for (int k = 0; k < 4; ++k) {
            auto s = text(cn[k], obj, "curve name");
            if (!s) {
              ok = false;
              continue;
            }
            names[k] = *s;
            for (int j = 0; j < k; ++j)
              if (names[j] == *s) {
                error(cn[k], obj,
                      fmt::format("curve '{}' is used twice; a patch needs four different curves", *s));
                ok = false;
              }
            auto it = curve_index.find(*s);
            if (it == curve_index.end()) {
              const std::string near = nearest_name(*s, all_curve_names);
              error(cn[k], obj,
                    fmt::format("curve '{}' does not exist{}; expected the name of a curve in 'curves'", *s,
                                near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
              ok = false;
            } else if (it->second == kNone) {
              ok = false;  // its own error is reported already
            } else {
              pd.curves[k] = it->second;
            }
          }
          if (!ok) return;
          try {
            pd.patch = CoonsPatch({m.curves[pd.curves[0]].curve, m.curves[pd.curves[1]].curve,
                                   m.curves[pd.curves[2]].curve, m.curves[pd.curves[3]].curve},
                                  tol, {names[0], names[1], names[2], names[3]});
          } catch (const InvalidInput& ex) {
            error(cn, obj, ex.what());
            return;
          }
          m.patches.push_back(std::move(pd));
        });

    read_named_list(
        root["regions"], "regions", "region",
        [&](const YAML::Node& e, const std::string& name, const std::string& obj) {
          if (!check_map(e, obj, "a region",
                         {"name", "description", "seed", "porosity", "kh", "kv_kh", "max_volume"}))
            return;
          RegionDef r;
          r.name = name;
          r.where = loc(e);
          const YAML::Node sn = need(e, "seed", obj, "a point [x, y, z] inside the region");
          if (!sn.IsDefined() || sn.IsNull()) return;
          auto s = point(sn, obj, "seed");
          if (!s) return;
          r.seed = *s;
          if (box_ok() && !m.box.contains(r.seed, 0))
            error(sn, obj,
                  fmt::format("seed {} is outside the box {}; expected a point inside the region",
                              fmt_point(r.seed), fmt_box(m.box)));
          if (auto v = optional_number(e, "porosity", obj, r.porosity); v && !(*v > 0 && *v <= 1))
            error(e["porosity"], obj, fmt::format("porosity {:g} is outside (0, 1]", *v));
          if (auto v = optional_number(e, "kh", obj, r.kh_md); v && !(*v > 0))
            error(e["kh"], obj, fmt::format("kh {:g} mD must be positive", *v));
          if (auto v = optional_number(e, "kv_kh", obj, r.kv_kh); v && !(*v > 0))
            error(e["kv_kh"], obj, fmt::format("kv_kh {:g} must be positive", *v));
          if (auto v = optional_number(e, "max_volume", obj, r.max_volume); v && !(*v >= 0))
            error(e["max_volume"], obj, fmt::format("max_volume {:g} m^3 must be at least 0 (0: none)", *v));
          m.regions.push_back(r);
        });

    read_named_list(
        root["wells"], "wells", "well",
        [&](const YAML::Node& e, const std::string& name, const std::string& obj) {
          if (!check_map(e, obj, "a well", {"name", "description", "type", "trajectory", "pressure"})) return;
          WellDef w;
          w.name = name;
          w.where = loc(e);
          const YAML::Node tn = need(e, "type", obj, "injector or producer");
          if (tn.IsDefined() && !tn.IsNull())
            if (auto t = choice(tn, obj, "type", {"injector", "producer"}))
              w.kind = *t == "injector" ? WellKind::Injector : WellKind::Producer;
          const YAML::Node pn = need(e, "pressure", obj, "the bottom-hole pressure in bar");
          if (pn.IsDefined() && !pn.IsNull())
            if (auto p = number(pn, obj, "pressure")) w.pressure_bar = *p;
          const YAML::Node traj =
              need(e, "trajectory", obj, "{polyline: [[x, y, z], ...]} or {nurbs: {degree, control_points}}");
          if (!traj.IsDefined() || traj.IsNull()) return;
          if (!check_map(traj, obj, "a trajectory", {"polyline", "nurbs"})) return;
          if (traj["polyline"].IsDefined() == traj["nurbs"].IsDefined()) {
            error(traj, obj, "the trajectory needs exactly one of 'polyline' or 'nurbs'");
            return;
          }
          if (traj["polyline"].IsDefined()) {
            auto pts = points(traj["polyline"], obj, "trajectory points", 2);
            if (!pts) return;
            w.polyline = *pts;
            if (box_ok())
              for (size_t i = 0; i < pts->size(); ++i)
                if (!m.box.contains((*pts)[i], tol)) {
                  error(traj["polyline"][i], obj,
                        fmt::format("trajectory point {} {} is outside the box {}; "
                                    "expected every point inside",
                                    i + 1, fmt_point((*pts)[i]), fmt_box(m.box)));
                  break;
                }
          } else {
            const YAML::Node cn = traj["nurbs"];
            if (!check_map(cn, obj, "a NURBS trajectory",
                           {"degree", "control_points", "weights", "knots", "fit"}))
              return;
            std::string source;
            auto c = read_curve_body(cn, obj, source);
            if (!c) return;
            if (box_ok()) check_curve_in_box(*c, m.box, tol, cn, obj, "the trajectory");
            w.curve = *c;
          }
          m.wells.push_back(std::move(w));
        });

    // Boundary surfaces named by the simulation options must exist.
    std::vector<std::string> surfaces = {"side_xmin", "side_xmax", "side_ymin", "side_ymax"};
    for (const auto& p : m.patches) surfaces.push_back(p.name);
    for (const char* key : {"inflow", "outlet"}) {
      const YAML::Node b = root["simulation"].IsDefined() ? root["simulation"][key] : YAML::Node();
      const std::string& name =
          std::string(key) == "inflow" ? m.simulation.inflow_surface : m.simulation.outlet_surface;
      if (name.empty() || std::find(surfaces.begin(), surfaces.end(), name) != surfaces.end()) continue;
      const std::string near = nearest_name(name, surfaces);
      error(b["surface"], "simulation options",
            fmt::format(
                "{} surface '{}' does not exist{}; expected a patch name or one of side_xmin, side_xmax, "
                "side_ymin, side_ymax",
                key, name, near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
    }
    return m;
  }

  std::optional<double> optional_number(const YAML::Node& parent, const char* key, const std::string& obj,
                                        double& target) {
    const YAML::Node n = parent[key];
    if (!n.IsDefined()) return std::nullopt;
    auto v = number(n, obj, key);
    if (v) target = *v;
    return v;
  }

  // An optional key whose value must be a positive number (unit for the message).
  void positive_number(const YAML::Node& n, const char* key, const std::string& obj, double& target,
                       const char* unit) {
    if (auto v = optional_number(n, key, obj, target); v && !(*v > 0))
      error(n[key], obj, fmt::format("{} {:g} {} must be positive", key, *v, unit));
  }

  void read_mesh(const YAML::Node& n, MeshOptions& o) {
    const std::string obj = "mesh options";
    if (!check_map(n, obj, "mesh options",
                   {"target_edge_length", "tolerance", "curve_sampling", "tetgen", "cgal", "well_spacing",
                    "well_size", "well_growth"}))
      return;
    auto positive = [&](const char* key, double& target, const char* unit) {
      positive_number(n, key, obj, target, unit);
    };
    positive("target_edge_length", o.target_edge_length, "m");
    positive("tolerance", o.tolerance, "m");
    positive("well_spacing", o.well_spacing, "m");
    positive("well_size", o.well_size, "m");
    if (auto v = optional_number(n, "well_growth", obj, o.well_growth); v && !(*v >= 0))
      error(n["well_growth"], obj, fmt::format("well_growth {:g} must be at least 0", *v));
    if (n["curve_sampling"].IsDefined())
      if (auto s = choice(n["curve_sampling"], obj, "curve_sampling", {"arc_length", "parameter"}))
        o.sampling = *s == "arc_length" ? CurveSamplingRule::ArcLength : CurveSamplingRule::Parameter;
    if (const YAML::Node t = n["tetgen"]; t.IsDefined()) {
      const std::string tobj = "mesh.tetgen options";
      if (!check_map(t, tobj, "TetGen options",
                     {"quality", "radius_edge", "min_dihedral", "max_volume", "keep_surface", "time_limit"}))
        return;
      auto flag = [&](const char* key, bool& target) {
        if (!t[key].IsDefined()) return;
        if (auto s = choice(t[key], tobj, key, {"true", "false"})) target = *s == "true";
      };
      flag("quality", o.tetgen.quality);
      flag("keep_surface", o.tetgen.keep_surface);
      if (auto v = optional_number(t, "radius_edge", tobj, o.tetgen.radius_edge); v && !(*v > 1.0))
        error(t["radius_edge"], tobj,
              fmt::format("radius_edge {:g} must exceed 1.0 (TetGen's -q bound)", *v));
      if (auto v = optional_number(t, "min_dihedral", tobj, o.tetgen.min_dihedral);
          v && !(*v >= 0 && *v < 70))
        error(t["min_dihedral"], tobj, fmt::format("min_dihedral {:g} degrees must be in [0, 70)", *v));
      if (auto v = optional_number(t, "max_volume", tobj, o.tetgen.max_volume); v && !(*v >= 0))
        error(t["max_volume"], tobj, fmt::format("max_volume {:g} m^3 must be at least 0 (0: none)", *v));
      if (auto v = optional_number(t, "time_limit", tobj, o.tetgen.time_limit_s); v && !(*v > 0))
        error(t["time_limit"], tobj, fmt::format("time_limit {:g} s must be positive", *v));
    }
    if (const YAML::Node c = n["cgal"]; c.IsDefined()) read_cgal(c, o.cgal);
  }

  void read_cgal(const YAML::Node& c, CgalMeshOptions& o) {
    const std::string obj = "mesh.cgal options";
    if (!check_map(c, obj, "CGAL Mesh_3 options",
                   {"facet_size", "facet_distance", "facet_angle", "cell_size", "cell_radius_edge",
                    "edge_size", "odt", "lloyd", "perturb", "exude", "time_limit", "seed", "parallel"}))
      return;
    auto flag = [&](const char* key, bool& target) {
      if (!c[key].IsDefined()) return;
      if (auto s = choice(c[key], obj, key, {"true", "false"})) target = *s == "true";
    };
    for (auto [key, target] : {std::pair{"odt", &o.odt},
                               {"lloyd", &o.lloyd},
                               {"perturb", &o.perturb},
                               {"exude", &o.exude},
                               {"parallel", &o.parallel}})
      flag(key, *target);
    auto positive = [&](const char* key, double& target, const char* unit) {
      positive_number(c, key, obj, target, unit);
    };
    positive("facet_size", o.facet_size, "m");
    positive("facet_distance", o.facet_distance, "m");
    positive("cell_size", o.cell_size, "m");
    positive("edge_size", o.edge_size, "m");
    positive("time_limit", o.time_limit_s, "s");
    if (auto v = optional_number(c, "facet_angle", obj, o.facet_angle); v && !(*v > 0 && *v <= 30))
      error(c["facet_angle"], obj,
            fmt::format("facet_angle {:g} degrees must be in (0, 30] (Mesh_3 terminates only "
                        "up to 30 degrees)",
                        *v));
    if (auto v = optional_number(c, "cell_radius_edge", obj, o.cell_radius_edge); v && !(*v >= 2))
      error(c["cell_radius_edge"], obj,
            fmt::format("cell_radius_edge {:g} must be at least 2 (Mesh_3 terminates only "
                        "for bounds of 2 and more)",
                        *v));
    if (c["seed"].IsDefined())
      if (auto v = integer(c["seed"], obj, "seed")) {
        if (*v < 0)
          error(c["seed"], obj, fmt::format("seed {} must be at least 0", *v));
        else
          o.seed = static_cast<unsigned>(*v);
      }
  }

  void read_simulation(const YAML::Node& n, SimulationOptions& s) {
    const std::string obj = "simulation options";
    if (!check_map(n, obj, "simulation options",
                   {"end_time", "viscosity_water", "viscosity_oil", "swi", "brooks_corey_lambda",
                    "initial_sw", "pressure", "inflow", "outlet", "cfl", "outputs", "linear_solver"}))
      return;
    s.where = loc(n);
    if (const YAML::Node in = n["inflow"]; in.IsDefined()) {
      if (check_map(in, obj, "the inflow boundary {surface, velocity}", {"surface", "velocity"})) {
        if (auto t = text(need(in, "surface", obj, "the name of the surface water enters through"), obj,
                          "inflow surface"))
          s.inflow_surface = *t;
        if (auto v = number(need(in, "velocity", obj, "the inflow Darcy velocity in m/s"), obj,
                            "inflow velocity")) {
          s.inflow_velocity = *v;
          if (!(*v > 0))
            error(in["velocity"], obj, fmt::format("inflow velocity {:g} m/s must be positive", *v));
        }
      }
    }
    if (const YAML::Node out = n["outlet"]; out.IsDefined()) {
      if (check_map(out, obj, "the outlet boundary {surface, pressure}", {"surface", "pressure"})) {
        if (auto t = text(need(out, "surface", obj, "the name of the surface held at the outlet pressure"),
                          obj, "outlet surface"))
          s.outlet_surface = *t;
        if (auto v = number(need(out, "pressure", obj, "the outlet pressure in bar"), obj, "outlet pressure"))
          s.outlet_pressure_bar = *v;
      }
    }
    if (auto v = optional_number(n, "cfl", obj, s.cfl); v && !(*v > 0 && *v <= 1))
      error(n["cfl"], obj, fmt::format("cfl {:g} must be in (0, 1]", *v));
    if (n["outputs"].IsDefined())
      if (auto v = integer(n["outputs"], obj, "outputs")) {
        s.outputs = *v;
        if (*v < 1) error(n["outputs"], obj, fmt::format("outputs {} must be at least 1", *v));
      }
    auto positive = [&](const char* key, double& target, const char* unit) {
      positive_number(n, key, obj, target, unit);
    };
    positive("end_time", s.end_time_s, "s");
    positive("viscosity_water", s.viscosity_water_cp, "cP");
    positive("viscosity_oil", s.viscosity_oil_cp, "cP");
    positive("brooks_corey_lambda", s.brooks_corey_lambda, "");
    if (auto v = optional_number(n, "swi", obj, s.swi); v && !(*v >= 0 && *v < 1))
      error(n["swi"], obj, fmt::format("swi {:g} must be in [0, 1)", *v));
    s.initial_sw = s.swi;
    if (auto v = optional_number(n, "initial_sw", obj, s.initial_sw); v && !(*v >= s.swi && *v <= 1))
      error(n["initial_sw"], obj, fmt::format("initial_sw {:g} must lie in [swi, 1] = [{:g}, 1]", *v, s.swi));
    if (n["pressure"].IsDefined())
      if (auto p = choice(n["pressure"], obj, "pressure", {"every_step", "fixed"}))
        s.fixed_pressure = *p == "fixed";
    if (n["linear_solver"].IsDefined())
      if (auto p = choice(n["linear_solver"], obj, "linear_solver", {"auto", "amg", "cg", "ldlt"}))
        s.linear_solver = *p;
  }

 private:
  std::string file_;
  bool box_axes_ok_[3] = {false, false, false};
};

}  // namespace

Model parse_model(const std::string& text, const std::string& file) {
  if (text.find('\0') != std::string::npos)
    throw InvalidInput({{{file, 0, 0}, "", "the file is binary, not a YAML or JSON model file"}});
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InvalidInput({{{file, e.mark.line + 1, e.mark.column + 1},
                         "",
                         fmt::format("the file is not valid YAML or JSON: {}; expected a YAML mapping with "
                                     "the keys box, curves, patches (see data/README.md)",
                                     e.msg)}});
  }
  Parser p(file);
  Model m;
  try {
    m = p.parse(root);
  } catch (const YAML::Exception& e) {
    p.diags.push_back(
        {{file, e.mark.line + 1, e.mark.column + 1}, "", fmt::format("unreadable entry: {}", e.msg)});
  }
  if (!p.diags.empty()) throw InvalidInput(std::move(p.diags));
  return m;
}

Model read_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InvalidInput(
        {{{path, 0, 0}, "", "cannot open the model file (does it exist and is it readable?)"}});
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_model(ss.str(), path);
}

}  // namespace sbrm
