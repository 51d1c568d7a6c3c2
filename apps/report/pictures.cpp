// The pictures of a run as SVG, written by sbrm itself (apps/report/pictures.hpp).

#include "apps/report/pictures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <numeric>

#include "core/error.hpp"

namespace sbrm::app {

namespace {

constexpr double kPi = 3.14159265358979323846;

// tab10, then its lighter half (tab20's odd entries): one colour per surface or region.
const char* const kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                                "#7f7f7f", "#bcbd22", "#17becf", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896",
                                "#c5b0d5", "#c49c94", "#f7b6d2", "#c7c7c7", "#dbdb8d", "#9edae5"};
constexpr size_t kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

struct Rgb {
  double r, g, b;
};
Rgb parse_hex(const char* hex) {
  auto h = [&](int i) { return static_cast<double>(std::stoi(std::string(hex + i, 2), nullptr, 16)); };
  return {h(1), h(3), h(5)};
}
std::string hex(Rgb c) {
  auto q = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 255.0))); };
  return fmt::format("#{:02x}{:02x}{:02x}", q(c.r), q(c.g), q(c.b));
}

// Viridis at 9 anchors, interpolated linearly: the saturation scale.
Rgb viridis(double t) {
  static const Rgb a[] = {{68, 1, 84},    {71, 44, 122}, {59, 81, 139},  {44, 113, 142}, {33, 144, 141},
                          {39, 173, 129}, {92, 200, 99}, {170, 220, 50}, {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 8;
  const int i = std::min(7, static_cast<int>(t));
  const double f = t - i;
  return {a[i].r + f * (a[i + 1].r - a[i].r), a[i].g + f * (a[i + 1].g - a[i].g),
          a[i].b + f * (a[i + 1].b - a[i].b)};
}

std::string svg_open(double w, double h) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.0f} "
      "{:.0f}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      w, h, w, h);
}

// Nice tick spacing for a range.
double tick_step(double range, int target = 6) {
  if (!(range > 0)) return 1;
  const double raw = range / target, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

// The well's trajectory as points: the polyline, or the NURBS curve sampled.
std::vector<Vec3> well_points(const WellDef& w) {
  if (!w.curve) return w.polyline;
  std::vector<Vec3> p;
  const int n = 48;
  for (int k = 0; k <= n; ++k)
    p.push_back(w.curve->point(w.curve->u_min() + (w.curve->u_max() - w.curve->u_min()) * k / n));
  return p;
}

Vec3 well_top(const WellDef& w) {
  const auto p = well_points(w);
  return *std::max_element(p.begin(), p.end(), [](const Vec3& a, const Vec3& b) { return a.z < b.z; });
}

// The section's frame: s along the line, signed distance across it.
struct Frame {
  double x0, y0, dx, dy;  // origin, unit direction
  explicit Frame(const SectionPlane& p) : x0(p.x0), y0(p.y0) {
    const double l = std::hypot(p.x1 - p.x0, p.y1 - p.y0);
    dx = (p.x1 - p.x0) / l;
    dy = (p.y1 - p.y0) / l;
  }
  double s(const Vec3& q) const { return (q.x - x0) * dx + (q.y - y0) * dy; }
  double across(const Vec3& q) const { return -(q.x - x0) * dy + (q.y - y0) * dx; }
};

// A 2D plot frame: data (s, z) -> pixels, with the vertical exaggeration chosen so that the plot is
// neither a sliver nor a tower.
struct Plot2d {
  double left = 70, top = 50, width = 820, height = 0, smax = 1, zmin = 0, zmax = 1, exaggeration = 1;
  Plot2d(double length, double z0, double z1) : smax(length), zmin(z0), zmax(z1) {
    const double natural = width * (zmax - zmin) / smax;
    height = std::clamp(natural, 220.0, 520.0);
    exaggeration = natural > 0 ? height / natural : 1;
  }
  double X(double s) const { return left + s / smax * width; }
  double Y(double z) const { return top + (zmax - z) / (zmax - zmin) * height; }
  std::string axes(const std::string& xlabel) const {
    std::string o = fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" "
        "stroke=\"black\"/>\n",
        left, top, width, height);
    const double ds = tick_step(smax), dz = tick_step(zmax - zmin, 5);
    for (double s = 0; s <= smax * (1 + 1e-9); s += ds)
      o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:g}</text>\n", X(s),
                       top + height + 16, s);
    for (double z = std::ceil(zmin / dz) * dz; z <= zmax * (1 + 1e-12) + 1e-12; z += dz)
      o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{:g}</text>\n", left - 6,
                       Y(z) + 4, z);
    o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n", left + width / 2,
                     top + height + 34, escape(xlabel));
    o += fmt::format(
        "<text x=\"16\" y=\"{:.1f}\" text-anchor=\"middle\" transform=\"rotate(-90 16 {:.1f})\">z "
        "[m]</text>\n",
        top + height / 2, top + height / 2);
    return o;
  }
  std::string path(const SectionPiece& p) const {
    std::string d;
    for (size_t k = 0; k < p.points.size(); ++k)
      d += fmt::format("{}{:.2f} {:.2f}", k ? "L" : "M", X(p.points[k][0]), Y(p.points[k][1]));
    return d + "Z";
  }
};

std::string section_caption(const MeshSection& s, const Plot2d& plot) {
  std::string c = fmt::format("section from ({:g}, {:g}) to ({:g}, {:g}): {}", s.plane.x0, s.plane.y0,
                              s.plane.x1, s.plane.y1, s.plane.why);
  if (std::abs(plot.exaggeration - 1) > 0.05)
    c += fmt::format("; vertical exaggeration {:.3g}", plot.exaggeration);
  return c;
}

}  // namespace

std::string escape(std::string_view s) {
  std::string out;
  for (char c : s) switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  return out;
}

SectionPlane clip_to_box(SectionPlane p, const BBox3& box) {
  const double dx = p.x1 - p.x0, dy = p.y1 - p.y0;
  if (!(std::hypot(dx, dy) > 0)) throw InvalidInput("--section: the two points of the section line coincide");
  // The line's parameter range inside the plan rectangle (Liang-Barsky without the segment limits).
  double t0 = -1e300, t1 = 1e300;
  auto clip = [&](double d, double lo, double hi, double o) {
    if (d == 0) {
      if (o < lo || o > hi) t0 = 1, t1 = 0;
      return;
    }
    double a = (lo - o) / d, b = (hi - o) / d;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  };
  clip(dx, box.min.x, box.max.x, p.x0);
  clip(dy, box.min.y, box.max.y, p.y0);
  if (!(t1 > t0))
    throw InvalidInput(fmt::format("--section: the line through ({:g}, {:g}) and ({:g}, {:g}) misses the box",
                                   p.x0, p.y0, p.x1, p.y1));
  SectionPlane q = p;
  q.x0 = p.x0 + t0 * dx;
  q.y0 = p.y0 + t0 * dy;
  q.x1 = p.x0 + t1 * dx;
  q.y1 = p.y0 + t1 * dy;
  return q;
}

SectionPlane default_section(const Model& m) {
  const BBox3& b = m.box;
  SectionPlane p;
  const WellDef *a = nullptr, *c = nullptr;
  for (const auto& w : m.wells)
    if (!a && w.kind == WellKind::Injector) a = &w;
  for (const auto& w : m.wells)
    if (!c && w.kind == WellKind::Producer) c = &w;
  if (!a || !c) {
    a = m.wells.size() > 0 ? &m.wells[0] : nullptr;
    c = m.wells.size() > 1 ? &m.wells[1] : nullptr;
  }
  if (a && c) {
    const Vec3 pa = well_top(*a), pc = well_top(*c);
    if (std::hypot(pc.x - pa.x, pc.y - pa.y) > 1e-6 * (b.max.x - b.min.x)) {
      p = {pa.x, pa.y, pc.x, pc.y,
           fmt::format("through the wells {} and {} (the default)", a->name, c->name)};
      return clip_to_box(p, b);
    }
  }
  if (a) {
    const Vec3 pa = well_top(*a);
    p = {b.min.x, pa.y, b.max.x, pa.y, fmt::format("along x through the well {} (the default)", a->name)};
    return p;
  }
  const double y = 0.5 * (b.min.y + b.max.y);
  return {b.min.x, y, b.max.x, y, "along x through the box centre (the default)"};
}

SectionPlane parse_section(std::string_view text, const Model& m) {
  if (text.empty()) return default_section(m);
  auto number = [&](std::string_view t) {
    while (!t.empty() && t.front() == ' ') t.remove_prefix(1);
    while (!t.empty() && t.back() == ' ') t.remove_suffix(1);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || ptr != t.data() + t.size() || !std::isfinite(v))
      throw InvalidInput(fmt::format(
          "--section '{}': '{}' is not a number; expected X0,Y0,X1,Y1 (metres), x=X or y=Y", text, t));
    return v;
  };
  const BBox3& b = m.box;
  if (text.size() > 2 && (text[0] == 'x' || text[0] == 'y') && text[1] == '=') {
    const double v = number(text.substr(2));
    SectionPlane p =
        text[0] == 'x' ? SectionPlane{v, b.min.y, v, b.max.y, ""} : SectionPlane{b.min.x, v, b.max.x, v, ""};
    p.why = fmt::format("--section {}", text);
    return clip_to_box(p, b);
  }
  std::vector<double> v;
  size_t start = 0;
  for (size_t i = 0; i <= text.size(); ++i)
    if (i == text.size() || text[i] == ',') {
      v.push_back(number(text.substr(start, i - start)));
      start = i + 1;
    }
  if (v.size() != 4)
    throw InvalidInput(
        fmt::format("--section '{}': expected X0,Y0,X1,Y1 (two points in plan, metres), x=X or y=Y", text));
  return clip_to_box({v[0], v[1], v[2], v[3], fmt::format("--section {}", text)}, b);
}

MeshSection cut_mesh(const TetMesh& mesh, const SectionPlane& plane, const BBox3& box) {
  MeshSection out;
  out.plane = plane;
  const Frame f(plane);
  out.length = std::hypot(plane.x1 - plane.x0, plane.y1 - plane.y0);
  out.zmin = box.min.z;
  out.zmax = box.max.z;
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    const auto& tet = mesh.tets[t];
    double d[4];
    bool pos = false, neg = false;
    for (int k = 0; k < 4; ++k) {
      d[k] = f.across(mesh.points[tet[k]]);
      // A node on the plane counts as on its positive side (a symbolic perturbation): a tet with a
      // face in the plane is cut exactly once, by the tet on the negative side.
      (d[k] >= 0 ? pos : neg) = true;
    }
    if (!pos || !neg) continue;
    SectionPiece piece;
    piece.tet = static_cast<Index>(t);
    for (const auto& e : kEdges) {
      const double da = d[e[0]], db = d[e[1]];
      if ((da >= 0) == (db >= 0)) continue;
      const double w = da / (da - db);
      const Vec3& a = mesh.points[tet[e[0]]];
      const Vec3& b = mesh.points[tet[e[1]]];
      const Vec3 q = (1 - w) * a + w * b;
      piece.points.push_back({f.s(q), q.z});
      piece.edge_nodes.push_back({tet[e[0]], tet[e[1]]});
      piece.weight.push_back(w);
    }
    // Counter-clockwise about the centroid (the cut of a tet is convex).
    double cs = 0, cz = 0;
    for (const auto& p : piece.points) cs += p[0], cz += p[1];
    cs /= static_cast<double>(piece.points.size());
    cz /= static_cast<double>(piece.points.size());
    std::vector<size_t> order(piece.points.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::vector<double> angle;
    for (const auto& p : piece.points)
      angle.push_back(std::atan2((p[1] - cz) / out.length, (p[0] - cs) / out.length));
    std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return angle[i] < angle[j]; });
    SectionPiece sorted;
    sorted.tet = piece.tet;
    for (size_t i : order) {
      sorted.points.push_back(piece.points[i]);
      sorted.edge_nodes.push_back(piece.edge_nodes[i]);
      sorted.weight.push_back(piece.weight[i]);
    }
    out.pieces.push_back(std::move(sorted));
  }
  return out;
}

namespace {

constexpr const char* kDerivedStyle = "stroke=\"#ff7f0e\" stroke-width=\"3\"";

// The computed intersection curves as paths in the picture (`at` projects a point of the model);
// false when the model has none.
bool derived_curves_svg(const Model& m, const std::function<std::array<double, 2>(const Vec3&)>& at,
                        std::string& o) {
  bool any = false;
  for (const auto& c : m.curves) {
    if (c.source != "derived:intersection") continue;
    any = true;
    std::string d;
    for (int k = 0; k <= 64; ++k) {
      const auto q = at(c.curve.point(c.curve.u_min() + (c.curve.u_max() - c.curve.u_min()) * k / 64.0));
      d += fmt::format("{}{:.1f} {:.1f}", k ? "L" : "M", q[0], q[1]);
    }
    o += fmt::format("<path d=\"{}\" fill=\"none\" {}><title>{}</title></path>\n", d, kDerivedStyle,
                     escape(c.name));
  }
  return any;
}

}  // namespace

std::string surfaces_svg(const Model& m, const Plc& plc, const SectionPlane& section) {
  const BBox3& b = m.box;
  const double xr = b.max.x - b.min.x, yr = b.max.y - b.min.y, zr = b.max.z - b.min.z;
  // Vertical exaggeration so that a thin model still shows its layers.
  const double zscale = zr > 0 ? std::max(1.0, 0.3 * std::max(xr, yr) / zr) : 1.0;
  const Vec3 centre{0.5 * (b.min.x + b.max.x), 0.5 * (b.min.y + b.max.y), 0.5 * (b.min.z + b.max.z)};
  const double az = -60 * kPi / 180, el = 28 * kPi / 180;
  const Vec3 eye{std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  const Vec3 right{-std::sin(az), std::cos(az), 0};
  const Vec3 up = cross(eye, right);
  auto world = [&](const Vec3& p) { return Vec3{p.x - centre.x, p.y - centre.y, (p.z - centre.z) * zscale}; };
  // Fit the box's eight corners into the picture.
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (int k = 0; k < 8; ++k) {
    const Vec3 c = world({k & 1 ? b.max.x : b.min.x, k & 2 ? b.max.y : b.min.y, k & 4 ? b.max.z : b.min.z});
    umin = std::min(umin, dot(c, right));
    umax = std::max(umax, dot(c, right));
    vmin = std::min(vmin, dot(c, up));
    vmax = std::max(vmax, dot(c, up));
  }
  const double W = 900, legend_w = 170, pad = 30, top = 44;
  const double scale = std::min((W - legend_w - 2 * pad) / (umax - umin), 560 / (vmax - vmin));
  const double H = top + (vmax - vmin) * scale + 2 * pad;
  auto X = [&](const Vec3& w) { return pad + (dot(w, right) - umin) * scale; };
  auto Y = [&](const Vec3& w) { return top + pad + (vmax - dot(w, up)) * scale; };

  std::string o = svg_open(W, H);
  o += fmt::format(
      "<text x=\"{:.0f}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">{}: the model's surfaces ({} "
      "triangles){}</text>\n",
      (W - legend_w) / 2, escape(m.name.empty() ? "model" : m.name), plc.triangles.size(),
      zscale > 1.0001 ? fmt::format(", vertical exaggeration {:.3g}", zscale) : "");
  auto line = [&](const Vec3& p, const Vec3& q, const char* style) {
    const Vec3 a = world(p), c = world(q);
    return fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" {}/>\n", X(a), Y(a),
                       X(c), Y(c), style);
  };
  auto corner = [&](int k) {
    return Vec3{k & 1 ? b.max.x : b.min.x, k & 2 ? b.max.y : b.min.y, k & 4 ? b.max.z : b.min.z};
  };
  static constexpr int kBoxEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                           {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const auto& e : kBoxEdges) o += line(corner(e[0]), corner(e[1]), "stroke=\"#999\" stroke-width=\"1\"");

  // The model surfaces' triangles, far to near (the painter's algorithm), flat-shaded.
  const Vec3 light_raw = eye + Vec3{0.3, 0.2, 0.6};
  const Vec3 light = light_raw / norm(light_raw);
  struct Tri {
    double depth;
    size_t t;
  };
  std::vector<Tri> tris;
  for (size_t t = 0; t < plc.triangles.size(); ++t) {
    if (plc.surfaces[plc.triangle_surface[t]].kind != SurfaceKind::Patch) continue;
    const auto& tr = plc.triangles[t];
    const Vec3 c = world((plc.points[tr[0]] + plc.points[tr[1]] + plc.points[tr[2]]) / 3.0);
    tris.push_back({dot(c, eye), t});
  }
  std::sort(tris.begin(), tris.end(), [](const Tri& a, const Tri& c) { return a.depth < c.depth; });
  auto surface_colour = [&](int s) { return parse_hex(kPalette[static_cast<size_t>(s) % kPaletteSize]); };
  auto is_top = [&](int s) {
    const SurfaceInfo& si = plc.surfaces[s];
    return si.kind == SurfaceKind::Patch && si.source >= 0 &&
           static_cast<size_t>(si.source) < m.patches.size() && m.patches[si.source].role == PatchRole::Top;
  };
  for (const Tri& tr : tris) {
    const auto& t = plc.triangles[tr.t];
    const int s = plc.triangle_surface[tr.t];
    const Vec3 a = world(plc.points[t[0]]), c = world(plc.points[t[1]]), d = world(plc.points[t[2]]);
    const Vec3 n = cross(c - a, d - a);
    const double nl = norm(n) > 0 ? std::abs(dot(n, light)) / norm(n) : 1;
    const double shade = 0.45 + 0.55 * nl;
    const Rgb base = surface_colour(s);
    const std::string fill = hex({base.r * shade, base.g * shade, base.b * shade});
    // The top is drawn translucent: the horizons under it stay visible.
    o += fmt::format(
        "<path d=\"M{:.1f} {:.1f}L{:.1f} {:.1f}L{:.1f} {:.1f}Z\" fill=\"{}\" stroke=\"{}\" "
        "stroke-width=\"0.3\"{}/>\n",
        X(a), Y(a), X(c), Y(c), X(d), Y(d), fill, fill,
        is_top(s) ? " fill-opacity=\"0.25\" stroke-opacity=\"0.25\"" : "");
  }
  // Wells, and the section plane's outline.
  for (const auto& w : m.wells) {
    const auto pts = well_points(w);
    std::string d;
    for (size_t k = 0; k < pts.size(); ++k) {
      const Vec3 p = world(pts[k]);
      d += fmt::format("{}{:.1f} {:.1f}", k ? "L" : "M", X(p), Y(p));
    }
    o += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"black\" stroke-width=\"2.5\"/>\n", d);
    const Vec3 t = world(well_top(w));
    o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"11\">{}</text>\n",
                     X(t), Y(t) - 6, escape(w.name));
  }
  // The intersection curves sbrm computed (meshing/intersections.hpp), drawn on top.
  const bool any_derived = derived_curves_svg(
      m,
      [&](const Vec3& p) {
        const Vec3 w = world(p);
        return std::array<double, 2>{X(w), Y(w)};
      },
      o);
  const Vec3 s0{section.x0, section.y0, b.min.z}, s1{section.x1, section.y1, b.min.z};
  const Vec3 s2{section.x1, section.y1, b.max.z}, s3{section.x0, section.y0, b.max.z};
  const char* dash = "stroke=\"#d62728\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"";
  o += line(s0, s1, dash) + line(s1, s2, dash) + line(s2, s3, dash) + line(s3, s0, dash);
  // Legend: one row per model surface.
  double ly = top + 10;
  for (size_t s = 0; s < plc.surfaces.size(); ++s) {
    if (plc.surfaces[s].kind != SurfaceKind::Patch) continue;
    const int si = static_cast<int>(s);
    o += fmt::format("<rect x=\"{:.0f}\" y=\"{:.0f}\" width=\"14\" height=\"14\" fill=\"{}\"{}/>\n",
                     W - legend_w + 10, ly, hex(surface_colour(si)),
                     is_top(si) ? " fill-opacity=\"0.35\"" : "");
    o += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\">{}</text>\n", W - legend_w + 30, ly + 12,
                     escape(plc.surfaces[s].name));
    ly += 20;
  }
  o += fmt::format(
      "<line x1=\"{:.0f}\" y1=\"{:.0f}\" x2=\"{:.0f}\" y2=\"{:.0f}\" {}/><text x=\"{:.0f}\" "
      "y=\"{:.0f}\">section</text>\n",
      W - legend_w + 10, ly + 7, W - legend_w + 24, ly + 7, dash, W - legend_w + 30, ly + 12);
  if (any_derived)
    o += fmt::format(
        "<line x1=\"{:.0f}\" y1=\"{:.0f}\" x2=\"{:.0f}\" y2=\"{:.0f}\" {}/><text x=\"{:.0f}\" "
        "y=\"{:.0f}\">computed crossing</text>\n",
        W - legend_w + 10, ly + 27, W - legend_w + 24, ly + 27, kDerivedStyle, W - legend_w + 30, ly + 32);
  o += "</svg>\n";
  return o;
}

std::string section_svg(const TetMesh& mesh, const MeshSection& s, const MeshQuality& q,
                        const std::string& title, size_t worst) {
  const Plot2d plot(s.length, s.zmin, s.zmax);
  const double legend_h = 22.0 * static_cast<double>((mesh.region_names.size() + 3) / 4) + 30;
  const double W = plot.left + plot.width + 30, H = plot.top + plot.height + 50 + legend_h;
  std::string o = svg_open(W, H);
  // The section line to full precision, for a reader of the picture (the caption rounds it).
  o.insert(o.find(" font-family"), fmt::format(" data-section=\"{:.17g} {:.17g} {:.17g} {:.17g}\"",
                                               s.plane.x0, s.plane.y0, s.plane.x1, s.plane.y1));
  size_t bad = 0;
  std::vector<size_t> cut_bad;
  for (size_t k = 0; k < s.pieces.size(); ++k)
    if (q.tets[s.pieces[k].tet].aspect_ratio > 6) {
      ++bad;
      cut_bad.push_back(k);
    }
  o += fmt::format(
      "<text x=\"{:.0f}\" y=\"20\" text-anchor=\"middle\" font-size=\"15\">{}: vertical section, {} tets "
      "cut, {} above aspect ratio 6 (dark)</text>\n",
      W / 2, escape(title), s.pieces.size(), bad);
  o += fmt::format("<text x=\"{:.0f}\" y=\"38\" text-anchor=\"middle\" font-size=\"11\">{}</text>\n", W / 2,
                   escape(section_caption(s, plot)));
  // Cut tets by region, then the bad ones outlined on top.
  std::vector<std::string> by_region(mesh.region_names.size() + 1);
  for (const auto& p : s.pieces) {
    const int r = mesh.tet_region[p.tet];
    by_region[r >= 0 && static_cast<size_t>(r) < mesh.region_names.size() ? r : mesh.region_names.size()] +=
        plot.path(p);
  }
  for (size_t r = 0; r < by_region.size(); ++r)
    if (!by_region[r].empty())
      o += fmt::format("<path d=\"{}\" fill=\"{}\" stroke=\"white\" stroke-width=\"0.4\"/>\n", by_region[r],
                       kPalette[r % kPaletteSize]);
  std::string red;
  for (size_t k : cut_bad) red += plot.path(s.pieces[k]);
  if (!red.empty())
    o += fmt::format(
        "<path d=\"{}\" fill=\"black\" fill-opacity=\"0.6\" stroke=\"black\" stroke-width=\"1.2\"/>\n", red);
  // The worst cut tets by aspect ratio: circled, so that a sliver's thin cut is found.
  std::vector<size_t> order(s.pieces.size());
  std::iota(order.begin(), order.end(), size_t{0});
  const size_t n = std::min(worst, order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), order.end(),
                    [&](size_t a, size_t b) {
                      return q.tets[s.pieces[a].tet].aspect_ratio > q.tets[s.pieces[b].tet].aspect_ratio;
                    });
  for (size_t i = 0; i < n; ++i) {
    const SectionPiece& p = s.pieces[order[i]];
    double cs = 0, cz = 0;
    for (const auto& pt : p.points) cs += pt[0], cz += pt[1];
    cs /= static_cast<double>(p.points.size());
    cz /= static_cast<double>(p.points.size());
    const TetQuality& tq = q.tets[p.tet];
    o += fmt::format(
        "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"7\" fill=\"none\" stroke=\"#e000e0\" "
        "stroke-width=\"2\"><title>tet {}: aspect ratio {:.3g}, smallest dihedral {:.3g} "
        "deg</title></circle>\n",
        plot.X(cs), plot.Y(cz), p.tet, tq.aspect_ratio, tq.min_dihedral_deg());
  }
  o += plot.axes("distance along the section [m]");
  // Legend.
  double lx = plot.left, ly = plot.top + plot.height + 48;
  for (size_t r = 0; r < mesh.region_names.size(); ++r) {
    o += fmt::format(
        "<rect x=\"{:.0f}\" y=\"{:.0f}\" width=\"14\" height=\"14\" fill=\"{}\"/><text x=\"{:.0f}\" "
        "y=\"{:.0f}\">{}</text>\n",
        lx, ly, kPalette[r % kPaletteSize], lx + 20, ly + 12, escape(mesh.region_names[r]));
    lx += 200;
    if (lx > plot.left + plot.width - 150) lx = plot.left, ly += 22;
  }
  o += fmt::format(
      "<rect x=\"{:.0f}\" y=\"{:.0f}\" width=\"14\" height=\"14\" fill=\"black\" fill-opacity=\"0.6\" "
      "stroke=\"black\"/><text x=\"{:.0f}\" y=\"{:.0f}\">aspect ratio above 6</text>\n",
      lx, ly, lx + 20, ly + 12);
  lx += 200;
  if (lx > plot.left + plot.width - 150) lx = plot.left, ly += 22;
  o += fmt::format(
      "<circle cx=\"{:.0f}\" cy=\"{:.0f}\" r=\"7\" fill=\"none\" stroke=\"#e000e0\" "
      "stroke-width=\"2\"/><text x=\"{:.0f}\" y=\"{:.0f}\">the {} worst cut tets</text>\n",
      lx + 7, ly + 7, lx + 20, ly + 12, n);
  o += "</svg>\n";
  return o;
}

std::string saturation_svg(const TetMesh& mesh, const MeshSection& s, const std::vector<double>& sw,
                           double time_s, const std::string& title) {
  SBRM_CHECK(sw.size() == mesh.points.size(),
             "saturation: " << sw.size() << " values for " << mesh.points.size() << " nodes");
  const Plot2d plot(s.length, s.zmin, s.zmax);
  const double W = plot.left + plot.width + 100, H = plot.top + plot.height + 50;
  double lo = 1, hi = 0;
  for (double v : sw) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi > lo)) hi = lo + 1e-6;
  std::string o = svg_open(W, H);
  o += fmt::format(
      "<text x=\"{:.0f}\" y=\"20\" text-anchor=\"middle\" font-size=\"15\">{}: water saturation on the "
      "section at t = {:g} s ({:.4g} days)</text>\n",
      (plot.left + plot.width) / 2 + 30, escape(title), time_s, time_s / 86400);
  o += fmt::format("<text x=\"{:.0f}\" y=\"38\" text-anchor=\"middle\" font-size=\"11\">{}</text>\n",
                   (plot.left + plot.width) / 2 + 30, escape(section_caption(s, plot)));
  // One flat colour per cut polygon: the mean of Sw interpolated onto its corners. Polygons of one
  // colour (64 levels) share a path.
  constexpr int kLevels = 64;
  std::vector<std::string> level(kLevels);
  for (const auto& p : s.pieces) {
    double v = 0;
    for (size_t k = 0; k < p.points.size(); ++k)
      v += (1 - p.weight[k]) * sw[p.edge_nodes[k][0]] + p.weight[k] * sw[p.edge_nodes[k][1]];
    v /= static_cast<double>(p.points.size());
    const int l = std::clamp(static_cast<int>((v - lo) / (hi - lo) * kLevels), 0, kLevels - 1);
    level[l] += plot.path(p);
  }
  for (int l = 0; l < kLevels; ++l)
    if (!level[l].empty()) {
      const std::string c = hex(viridis((l + 0.5) / kLevels));
      o += fmt::format("<path d=\"{}\" fill=\"{}\" stroke=\"{}\" stroke-width=\"0.3\"/>\n", level[l], c, c);
    }
  o += plot.axes("distance along the section [m]");
  // Colour bar.
  const double bx = plot.left + plot.width + 20, bw = 18;
  for (int k = 0; k < 50; ++k) {
    const double y0 = plot.top + plot.height * (1 - (k + 1) / 50.0);
    o += fmt::format("<rect x=\"{:.1f}\" y=\"{:.2f}\" width=\"{:.0f}\" height=\"{:.2f}\" fill=\"{}\"/>\n", bx,
                     y0, bw, plot.height / 50 + 0.5, hex(viridis((k + 0.5) / 50)));
  }
  for (int k = 0; k <= 4; ++k)
    o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">{:.3g}</text>\n", bx + bw + 4,
                     plot.top + plot.height * (1 - k / 4.0) + 4, lo + (hi - lo) * k / 4);
  o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">Sw</text>\n", bx, plot.top - 6);
  o += "</svg>\n";
  return o;
}

}  // namespace sbrm::app
