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
  if (regional_volume) s += "a";                        // a: the regions' own volume bounds (regionlist)
  s += "A";                                             // A: region attributes from the seeds
  if (sizing) s += "m";                                 // m: sizing from the point metrics (well refinement)
  if (o.keep_surface) s += "Y";                         // Y: no Steiner points on the boundary
  if (o.optimize_level != 2 || o.optimize_scheme != 7)  // O<l>/<ops>: TetGen's optimisation (default O2/7)
    s += fmt::format("O{}/{}", o.optimize_level, o.optimize_scheme);
  if (o.max_dihedral != 165) s += fmt::format("o/{:g}", o.max_dihedral);  // o/<d>: its target angle
  s += "Q";                                                               // Q: quiet
  return s;
}

namespace {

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

// In the child: TetGen's output as our TetMesh (regions, surfaces, well points, positive tets), or
// the reason it is no mesh of this PLC.
TetMesh to_tet_mesh(const tetgenio& out, const Plc& plc, const TetgenExtras& x) {
  if (out.numberoftetrahedra == 0) throw MeshingFailed("TetGen returned no tetrahedra", FailureKind::BadMesh);
  if (out.numberofcorners != 4)
    throw MeshingFailed(fmt::format("TetGen returned {}-node tets", out.numberofcorners),
                        FailureKind::BadMesh);
  const int nattr = out.numberoftetrahedronattributes;
  if (nattr < 1) throw MeshingFailed("TetGen returned no region attributes (switch A)", FailureKind::BadMesh);
  TetMesh m;
  m.points.resize(static_cast<size_t>(out.numberofpoints));
  for (size_t i = 0; i < m.points.size(); ++i)
    m.points[i] = {out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]};
  // Input points keep their indices (the well nodes' indices depend on it).
  const size_t nin = plc.points.size() + x.points.size();
  if (m.points.size() < nin)
    throw MeshingFailed("TetGen returned fewer points than it was given", FailureKind::BadMesh);
  for (size_t i = 0; i < plc.points.size(); ++i)
    if (!(m.points[i] == plc.points[i]))
      throw MeshingFailed(fmt::format("TetGen moved input point {}", i), FailureKind::BadMesh);
  for (size_t i = 0; i < x.points.size(); ++i)
    if (!(m.points[plc.points.size() + i] == x.points[i]))
      throw MeshingFailed(fmt::format("TetGen moved well node {}", i), FailureKind::BadMesh);
  const size_t nt = static_cast<size_t>(out.numberoftetrahedra);
  m.tets.resize(nt);
  m.tet_region.resize(nt);
  for (size_t t = 0; t < nt; ++t) {
    const int* c = out.tetrahedronlist + 4 * t;
    m.tets[t] = {c[0], c[1], c[2], c[3]};
    const int a = static_cast<int>(std::lround(out.tetrahedronattributelist[nattr * t]));
    if (a < 1 || a > static_cast<int>(plc.seeds.size()))
      throw MeshingFailed(
          fmt::format("TetGen left tet {} in no region (attribute {}); every cell needs a seed", t, a),
          FailureKind::BadMesh);
    m.tet_region[t] = a - 1;
    // TetGen's tets are positively oriented in its own convention det[b-a, c-a, d-a] < 0: make ours > 0.
    const auto& v = m.tets[t];
    if (tet_volume(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]) < 0)
      std::swap(m.tets[t][2], m.tets[t][3]);
  }
  for (int f = 0; f < out.numberoftrifaces; ++f) {
    const int s = out.trifacemarkerlist ? surface_of_marker(plc, out.trifacemarkerlist[f]) : -1;
    if (s < 0) continue;  // on no input facet
    const int* c = out.trifacelist + 3 * f;
    m.faces.push_back({c[0], c[1], c[2]});
    m.face_surface.push_back(s);
  }
  m.point_well.assign(m.points.size(), kNone);
  for (size_t i = 0; i < x.points.size(); ++i) m.point_well[plc.points.size() + i] = x.point_well[i];
  return m;
}

// In the child, an allocation that fails ends the process with TetGen's own "out of memory" code:
// TetGen's error path after a failed allocation crashes (see tetgen_mesh), so the failure is
// reported before TetGen sees it (a failing new), or when the crash comes with evidence of memory
// exhaustion (TetGen also allocates with malloc, whose failure a new handler does not see):
// install_out_of_memory_guard (meshing/child_process.hpp). Any other crash keeps its signal.
void child_main(PipeWriter& w, const Plc& plc, const TetgenExtras& x, const std::string& switches) {
  install_out_of_memory_guard(w, encode_failure(FailureKind::OutOfMemory, 1, tetgen_error_meaning(1)));
  try {
    // Never destroyed: after TetGen throws, ~tetgenio may free what TetGen already freed (seen:
    // SIGSEGV during unwinding). This child process ends with _exit() either way.
    tetgenio& in = *new tetgenio;
    tetgenio& out = *new tetgenio;
    fill_input(in, plc, x);
    std::vector<char> sw(switches.begin(), switches.end());
    sw.push_back('\0');
    tetrahedralize(sw.data(), &in, &out);
    send_mesh(w, to_tet_mesh(out, plc, x));
  } catch (int code) {
    send_failure(w, code == 1 ? FailureKind::OutOfMemory : FailureKind::Mesher, code,
                 tetgen_error_meaning(code));
  } catch (const MeshingFailed& e) {
    send_failure(w, e.kind(), e.code(), e.what());
  } catch (const std::exception& e) {
    send_failure(w, FailureKind::Internal, 0, e.what());
  } catch (...) {
    send_failure(w, FailureKind::Internal, 0, "an unknown exception in the TetGen process");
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
      run_in_child([&](PipeWriter& w) { child_main(w, plc, x, run.switches); }, o.time_limit_s, "TetGen");
  run.seconds = child.seconds;
  run.peak_rss_mb = child.peak_rss_mb;
  const std::string tail =
      child.printed.empty() ? "" : fmt::format(" (TetGen printed: \"{}\")", child.printed);

  if (child.timed_out)
    throw MeshingFailed(fmt::format("TetGen did not finish within the time limit of {:g} s (switches -{}); "
                                    "raise mesh.tetgen.time_limit or coarsen the mesh",
                                    o.time_limit_s, run.switches),
                        FailureKind::MesherTimeLimit);
  // TetGen's own words for a failed malloc, printed before its error path crashes: evidence of
  // memory exhaustion that the child's guard may not have seen.
  if (child.signal != 0 && child.printed.find("Out of memory") != std::string::npos)
    throw MeshingFailed(fmt::format("TetGen ran out of memory while meshing with -{} (it printed \"Out of "
                                    "memory\", then crashed with signal {}){}",
                                    run.switches, child.signal, tail),
                        FailureKind::OutOfMemory, 1);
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
    throw MeshingFailed(
        fmt::format(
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
            tail),
        FailureKind::Mesher, 0, sig);
  }
  if (child.message.empty())
    throw MeshingFailed(
        fmt::format("the TetGen process ended without a result (exit status {}){}", child.exit_status, tail),
        FailureKind::Internal);
  MesherReply reply = decode_reply(child.message);
  if (!reply.ok) {
    std::string where;
    if (reply.kind == FailureKind::Mesher && reply.code == 3) {
      // Say which surfaces, and where, in the model's words.
      const PlcCheckResult c = check_plc(plc, 0.0, 3);
      for (const auto& p : c.problems) where += " " + p.message + ";";
      if (where.empty())
        where = " (our exact check finds no intersecting facets: the well nodes may lie on a surface)";
    }
    throw MeshingFailed(
        fmt::format("TetGen failed with -{}: {}{}{}", run.switches,
                    reply.code > 0 ? fmt::format("{} (code {})", reply.message, reply.code) : reply.message,
                    where, tail),
        reply.kind, reply.code);
  }
  TetMesh& m = run.mesh;
  m = std::move(reply.mesh);
  m.region_names = plc.region_names;
  for (const auto& s : plc.surfaces) m.surface_names.push_back(s.name);
  return run;
}

}  // namespace sbrm
