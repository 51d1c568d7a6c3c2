// TetGen 1.5 behind one translation unit. TETLIBRARY: errors arrive as a thrown int.
// The call runs in a forked child: TetGen 1.5.0 can abort() (an assertion in sscoutsegment) or
// crash on some inputs, and a guard must survive that; the child sends the mesh back through a
// pipe, the parent enforces the time limit.

#define TETLIBRARY
#include "meshing/tetgen_backend.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <tetgen.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>

#include "core/error.hpp"
#include "meshing/child_process.hpp"
#include "meshing/plc_check.hpp"

namespace sbrm {

std::string tetgen_error_meaning(int code) {
  switch (code) {
    case 1:
      return "out of memory";
    case 2:
      return "an internal error of TetGen (a bug in TetGen: please report the model)";
    case 3:
      return "a self-intersection of the input surfaces";
    case 4:
      return "a very small input feature (an edge or a facet far smaller than the model; TetGen's -T "
             "tolerance)";
    case 5:
      return "two very close input facets (try keeping the surface mesh exactly, mesh.tetgen.keep_surface, "
             "TetGen's -Y)";
    case 10:
      return "an input error";
    default:
      return fmt::format("TetGen error code {}", code);
  }
}

std::string tetgen_switches(const TetgenOptions& o, bool sizing, bool regional_volume) {
  std::string s = "p";  // p: tetrahedralise a piecewise linear complex
  if (o.quality)        // q<r>/<d>: radius-edge bound / minimum dihedral angle
    s += fmt::format("q{:g}/{:g}", o.radius_edge, o.min_dihedral);
  if (o.max_volume > 0) s += fmt::format("a{:g}", o.max_volume);  // a<V>: global volume bound
  if (regional_volume) s += "a";  // a: the regions' own volume bounds (regionlist)
  s += "A";                       // A: region attributes from the seeds
  if (sizing) s += "m";           // m: sizing from the point metrics (well refinement)
  if (o.keep_surface) s += "Y";   // Y: no Steiner points on the boundary
  s += "Q";                       // Q: quiet
  return s;
}

namespace {

// Child -> parent message: int32 status; status 0: counts and arrays; else code + text.
using Writer = PipeWriter;
using Reader = PipeReader;

// Facet markers. TetGen merges adjacent coplanar facets when their markers are equal and
// retriangulates the union. On the planar box sides that is exact and lets TetGen treat a side as
// one polygon: marker = surface id + 1. On the curved patches, "nearly coplanar" merging flattens
// the surface by centimetres (the region volumes then miss by ~6e-7): every patch triangle gets
// a marker of its own, kNumSurfaceMarkers + triangle index + 1. surface_of_marker() maps back.
int facet_marker(const Plc& plc, int t) {
  const int s = plc.triangle_surface[t];
  if (plc.surfaces[s].kind == SurfaceKind::Side) return s + 1;
  return static_cast<int>(plc.surfaces.size()) + t + 1;
}
int surface_of_marker(const Plc& plc, int marker) {
  const int ns = static_cast<int>(plc.surfaces.size());
  if (marker >= 1 && marker <= ns) return marker - 1;
  const int t = marker - ns - 1;
  if (t >= 0 && t < static_cast<int>(plc.triangles.size())) return plc.triangle_surface[t];
  return -1;
}

void fill_input(tetgenio& in, const Plc& plc, const TetgenExtras& x) {
  in.firstnumber = 0;
  const int np = static_cast<int>(plc.points.size() + x.points.size());
  in.numberofpoints = np;
  in.pointlist = new REAL[3 * np];
  in.pointmarkerlist = new int[np];
  for (size_t i = 0; i < plc.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = plc.points[i][k];
    in.pointmarkerlist[i] = 0;
  }
  for (size_t i = 0; i < x.points.size(); ++i) {
    const size_t j = plc.points.size() + i;
    for (int k = 0; k < 3; ++k) in.pointlist[3 * j + k] = x.points[i][k];
    in.pointmarkerlist[j] = x.point_well[i] + 1;
  }
  if (!x.point_size.empty()) {
    in.numberofpointmtrs = 1;
    in.pointmtrlist = new REAL[np];
    for (int i = 0; i < np; ++i) in.pointmtrlist[i] = x.point_size[i];
  }
  const int nf = static_cast<int>(plc.triangles.size());
  in.numberoffacets = nf;
  in.facetlist = new tetgenio::facet[nf];
  in.facetmarkerlist = new int[nf];
  for (int f = 0; f < nf; ++f) {
    tetgenio::facet& fc = in.facetlist[f];
    tetgenio::init(&fc);
    fc.numberofpolygons = 1;
    fc.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&fc.polygonlist[0]);
    fc.polygonlist[0].numberofvertices = 3;
    fc.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) fc.polygonlist[0].vertexlist[k] = plc.triangles[f][k];
    in.facetmarkerlist[f] = facet_marker(plc, f);
  }
  const int nr = static_cast<int>(plc.seeds.size());
  in.numberofregions = nr;
  in.regionlist = new REAL[5 * nr];
  for (int r = 0; r < nr; ++r) {
    in.regionlist[5 * r + 0] = plc.seeds[r].x;
    in.regionlist[5 * r + 1] = plc.seeds[r].y;
    in.regionlist[5 * r + 2] = plc.seeds[r].z;
    in.regionlist[5 * r + 3] = r + 1;  // attribute = region index + 1 (0 = no region)
    in.regionlist[5 * r + 4] =
        (r < static_cast<int>(x.region_max_volume.size()) && x.region_max_volume[r] > 0)
            ? x.region_max_volume[r]
            : -1.0;
  }
}

// In the child: mesh and send the result.
Writer* g_child_writer = nullptr;

// In the child, an allocation that fails ends the process with TetGen's own "out of memory" code:
// TetGen's error path after a failed allocation crashes (see tetgen_mesh), so the failure is
// reported before TetGen sees it.
void out_of_memory() {
  if (g_child_writer) {
    const std::string m = tetgen_error_meaning(1);
    g_child_writer->value<std::int32_t>(1);
    g_child_writer->value<std::int64_t>(static_cast<std::int64_t>(m.size()));
    g_child_writer->bytes(m.data(), m.size());
  }
  ::_exit(0);
}

// TetGen also allocates with malloc, whose failure the new handler does not see; its error path
// then crashes. A crash with errno = ENOMEM (a failed allocation sets it; glibc's free keeps it)
// is reported as TetGen's "out of memory" code; any other crash keeps its signal.
char g_oom_message[64];
size_t g_oom_size = 0;
int g_oom_fd = -1;

extern "C" void crash_handler(int sig) {
  if (errno == ENOMEM && g_oom_fd >= 0) {
    [[maybe_unused]] const ssize_t n = ::write(g_oom_fd, g_oom_message, g_oom_size);
    ::_exit(0);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void child_main(Writer& w, const Plc& plc, const TetgenExtras& x, const std::string& switches) {
  g_child_writer = &w;
  std::set_new_handler(out_of_memory);
  {
    const std::string m = tetgen_error_meaning(1);
    const std::int32_t code = 1;
    const auto len = static_cast<std::int64_t>(m.size());
    std::memcpy(g_oom_message, &code, sizeof code);
    std::memcpy(g_oom_message + sizeof code, &len, sizeof len);
    std::memcpy(g_oom_message + sizeof code + sizeof len, m.data(), m.size());
    g_oom_size = sizeof code + sizeof len + m.size();
    g_oom_fd = w.fd;
    for (int sig : {SIGSEGV, SIGABRT, SIGBUS}) ::signal(sig, crash_handler);
  }
  try {
    // Never destroyed: after TetGen throws, ~tetgenio may free what TetGen already freed (seen:
    // SIGSEGV during unwinding). This child process ends with _exit() either way.
    tetgenio& in = *new tetgenio;
    tetgenio& out = *new tetgenio;
    fill_input(in, plc, x);
    std::vector<char> sw(switches.begin(), switches.end());
    sw.push_back('\0');
    tetrahedralize(sw.data(), &in, &out);
    w.value<std::int32_t>(0);
    w.value<std::int64_t>(out.numberofpoints);
    w.bytes(out.pointlist, sizeof(REAL) * 3 * out.numberofpoints);
    w.value<std::int64_t>(out.numberoftetrahedra);
    w.value<std::int32_t>(out.numberofcorners);
    w.value<std::int32_t>(out.numberoftetrahedronattributes);
    w.bytes(out.tetrahedronlist, sizeof(int) * out.numberofcorners * out.numberoftetrahedra);
    if (out.numberoftetrahedronattributes > 0)
      w.bytes(out.tetrahedronattributelist,
              sizeof(REAL) * out.numberoftetrahedronattributes * out.numberoftetrahedra);
    w.value<std::int64_t>(out.numberoftrifaces);
    w.bytes(out.trifacelist, sizeof(int) * 3 * out.numberoftrifaces);
    w.value<std::int32_t>(out.trifacemarkerlist != nullptr ? 1 : 0);
    if (out.trifacemarkerlist) w.bytes(out.trifacemarkerlist, sizeof(int) * out.numberoftrifaces);
  } catch (int code) {
    w.value<std::int32_t>(code == 0 ? -1 : code);
    const std::string m = tetgen_error_meaning(code);
    w.value<std::int64_t>(static_cast<std::int64_t>(m.size()));
    w.bytes(m.data(), m.size());
  } catch (const std::exception& e) {
    w.value<std::int32_t>(-2);
    const std::string m = e.what();
    w.value<std::int64_t>(static_cast<std::int64_t>(m.size()));
    w.bytes(m.data(), m.size());
  } catch (...) {
    w.value<std::int32_t>(-2);
    w.value<std::int64_t>(0);
  }
}

}  // namespace

TetgenRun tetgen_mesh(const Plc& plc, const TetgenExtras& x, const TetgenOptions& o) {
  SBRM_REQUIRE(!o.quality || o.radius_edge > 1.0,
               "TetGen's radius-edge bound must exceed 1.0, got " << o.radius_edge);
  SBRM_REQUIRE(o.min_dihedral >= 0 && o.min_dihedral < 70,
               "minimum dihedral angle " << o.min_dihedral << " is not in [0, 70) degrees");
  SBRM_REQUIRE(x.points.size() == x.point_well.size(), "extra points and their wells differ in number");
  SBRM_REQUIRE(x.point_size.empty() || x.point_size.size() == plc.points.size() + x.points.size(),
               "point sizes must be given for every PLC point and extra point");
  const bool regional =
      std::any_of(x.region_max_volume.begin(), x.region_max_volume.end(), [](double v) { return v > 0; });
  TetgenRun run;
  run.switches = tetgen_switches(o, !x.point_size.empty(), regional);

  const ChildRun child =
      run_in_child([&](Writer& w) { child_main(w, plc, x, run.switches); }, o.time_limit_s, "TetGen");
  run.seconds = child.seconds;
  run.peak_rss_mb = child.peak_rss_mb;
  const std::string& msg = child.message;
  const bool timed_out = child.timed_out;
  const std::string tail =
      child.printed.empty() ? "" : fmt::format(" (TetGen printed: \"{}\")", child.printed);

  if (timed_out)
    throw MeshingFailed(
        fmt::format("TetGen did not finish within the time limit of {:g} s (switches -{}); "
                    "raise mesh.tetgen.time_limit or coarsen the mesh",
                    o.time_limit_s, run.switches));
  if (child.signal != 0) {
    const int sig = child.signal;
    // Debian's TetGen 1.5 crashes in its own error path (terminatetetgen() frees the mesh, then
    // tetrahedralize() frees it again: SIGSEGV in memorypool::~memorypool), so a thrown error code
    // usually arrives as a signal. Say what our exact check finds in the PLC instead.
    std::string found;
    if (sig != SIGKILL) {
      const PlcCheckResult c = check_plc(plc, 0.0, 3);
      for (const auto& p : c.problems) found += " " + p.message + ";";
    }
    throw MeshingFailed(fmt::format(
        "TetGen stopped with signal {} ({}) while meshing with -{}: {}{}{}", sig, strsignal(sig),
        run.switches,
        sig == SIGKILL ? "killed (out of memory?)"
        : sig == SIGABRT
            ? "an internal assertion; TetGen 1.5 aborts on some nearly degenerate inputs (facets whose "
              "collinearity depends on rounding)"
            : "a crash, usually on its error path after it found a problem in the input (the error code "
              "is lost)",
        found.empty() ? (sig == SIGKILL ? "" : "; our exact PLC check finds no problem in the input")
                      : "; our exact PLC check finds:" + found,
        tail));
  }
  if (msg.size() < sizeof(std::int32_t))
    throw MeshingFailed(
        fmt::format("the TetGen process ended without a result (exit status {}){}", child.exit_status, tail));
  Reader r{msg};
  const auto code = r.value<std::int32_t>();
  if (code != 0) {
    const auto len = r.value<std::int64_t>();
    std::string text(static_cast<size_t>(len), '\0');
    if (len > 0) r.bytes(text.data(), text.size());
    std::string where;
    if (code == 3) {
      // Say which surfaces, and where, in the model's words.
      const PlcCheckResult c = check_plc(plc, 0.0, 3);
      for (const auto& p : c.problems) where += " " + p.message + ";";
      if (where.empty())
        where = " (our exact check finds no intersecting facets: the well nodes may lie on a surface)";
    }
    throw MeshingFailed(fmt::format("TetGen failed with -{}: {}{}{}", run.switches,
                                    code > 0 ? fmt::format("{} (code {})", text, code) : text, where, tail));
  }
  TetMesh& m = run.mesh;
  const auto np = r.value<std::int64_t>();
  std::vector<double> pts(static_cast<size_t>(3 * np));
  r.bytes(pts.data(), pts.size() * sizeof(double));
  const auto nt = r.value<std::int64_t>();
  const auto corners = r.value<std::int32_t>();
  const auto nattr = r.value<std::int32_t>();
  SBRM_CHECK(corners == 4, "TetGen returned " << corners << "-node tets");
  std::vector<int> tets(static_cast<size_t>(4 * nt));
  r.bytes(tets.data(), tets.size() * sizeof(int));
  std::vector<double> attr(static_cast<size_t>(nattr * nt));
  if (nattr > 0) r.bytes(attr.data(), attr.size() * sizeof(double));
  const auto nf = r.value<std::int64_t>();
  std::vector<int> faces(static_cast<size_t>(3 * nf));
  r.bytes(faces.data(), faces.size() * sizeof(int));
  const auto has_markers = r.value<std::int32_t>();
  std::vector<int> markers(static_cast<size_t>(nf), 0);
  if (has_markers) r.bytes(markers.data(), markers.size() * sizeof(int));

  if (nt == 0)
    throw MeshingFailed(fmt::format("TetGen returned no tetrahedra (switches -{}){}", run.switches, tail));
  SBRM_CHECK(nattr >= 1, "TetGen returned no region attributes (switch A)");
  m.points.resize(static_cast<size_t>(np));
  for (std::int64_t i = 0; i < np; ++i) m.points[i] = {pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]};
  // Input points keep their indices: check it (the well nodes' indices depend on it).
  const size_t nin = plc.points.size() + x.points.size();
  SBRM_CHECK(static_cast<size_t>(np) >= nin, "TetGen returned fewer points than it was given");
  for (size_t i = 0; i < plc.points.size(); ++i)
    SBRM_CHECK(m.points[i] == plc.points[i], "TetGen moved input point " << i);
  for (size_t i = 0; i < x.points.size(); ++i)
    SBRM_CHECK(m.points[plc.points.size() + i] == x.points[i], "TetGen moved well node " << i);
  m.tets.resize(static_cast<size_t>(nt));
  m.tet_region.resize(static_cast<size_t>(nt));
  for (std::int64_t t = 0; t < nt; ++t) {
    m.tets[t] = {tets[4 * t], tets[4 * t + 1], tets[4 * t + 2], tets[4 * t + 3]};
    const int a = static_cast<int>(std::lround(attr[nattr * t]));
    if (a < 1 || a > static_cast<int>(plc.seeds.size()))
      throw MeshingFailed(
          fmt::format("TetGen left tet {} in no region (attribute {}); every cell needs a seed", t, a));
    m.tet_region[t] = a - 1;
    // TetGen's tets are positively oriented in its own convention det[b-a, c-a, d-a] < 0: make ours > 0.
    const auto& v = m.tets[t];
    if (tet_volume(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]) < 0)
      std::swap(m.tets[t][2], m.tets[t][3]);
  }
  for (std::int64_t f = 0; f < nf; ++f) {
    const int s = surface_of_marker(plc, markers[f]);
    if (s < 0) continue;  // on no input facet
    m.faces.push_back({faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]});
    m.face_surface.push_back(s);
  }
  m.point_well.assign(m.points.size(), kNone);
  for (size_t i = 0; i < x.points.size(); ++i) m.point_well[plc.points.size() + i] = x.point_well[i];
  m.region_names = plc.region_names;
  for (const auto& s : plc.surfaces) m.surface_names.push_back(s.name);
  return run;
}

}  // namespace sbrm
