#pragma once
/// \file coons_patch.hpp
/// Bilinearly blended Coons patch (paper eq. 3; Farin & Hansford 1999) on four NURBS curves:
///   f(u,v) = (1-u) f(0,v) + u f(1,v) + (1-v) f(u,0) + v f(u,1)
///            - [1-u, u] [f(0,0) f(0,1); f(1,0) f(1,1)] [1-v, v]^T.

#include <array>
#include <string>
#include <vector>

#include "core/nurbs_curve.hpp"

namespace sbrm {

/// Patch edges in the NURBS Toolbox order coons(v=0, v=1, u=0, u=1).
enum PatchEdge : int { kEdgeV0 = 0, kEdgeV1 = 1, kEdgeU0 = 2, kEdgeU1 = 3 };
/// Patch corners: (u,v) = (0,0), (1,0), (0,1), (1,1).
enum PatchCorner : int { kCorner00 = 0, kCorner10 = 1, kCorner01 = 2, kCorner11 = 3 };
const char* corner_name(int corner);  ///< "(u=0,v=0)" ...
/// The patch parameters (u, v) of the point at patch parameter t along edge e: (t, 0), (t, 1),
/// (0, t) or (1, t).
inline std::array<double, 2> edge_uv(int e, double t) {
  return e == kEdgeV0   ? std::array<double, 2>{t, 0}
         : e == kEdgeV1 ? std::array<double, 2>{t, 1}
         : e == kEdgeU0 ? std::array<double, 2>{0, t}
                        : std::array<double, 2>{1, t};
}

/// Samples along one patch edge, in the patch's direction: t in [0, 1] (u along the v-edges,
/// v along the u-edges) and the points there, copied bit for bit into the grid.
struct EdgeSamples {
  std::vector<double> t;
  std::vector<Vec3> points;
};

/// Structured grid of nu x nv points; point (i, j) sits at points[i + nu * j].
struct StructuredGrid {
  int nu = 0, nv = 0;
  std::vector<Vec3> points;
  const Vec3& at(int i, int j) const { return points[i + static_cast<size_t>(nu) * j]; }
  size_t num_quads() const { return static_cast<size_t>(nu - 1) * (nv - 1); }
};

/// How the four curves of a patch meet: the orientation that matches the corners best.
struct PatchOrientation {
  std::array<bool, 4> reversed{};  ///< per edge: curve runs against the patch direction
  std::array<double, 4> gap{};     ///< per corner: distance between the two curve ends [m]
  double max_gap() const;
};

/// Best orientation of four curves given as (v=0, v=1, u=0, u=1): the v=0 curve fixes the u
/// direction; the other three are reversed where that makes the corners meet.
PatchOrientation orient_patch(const std::array<const NurbsCurve*, 4>& curves);

class CoonsPatch {
 public:
  CoonsPatch() = default;
  /// curves[e] is the curve of edge e (PatchEdge order); each may run either way. Throws
  /// InvalidInput naming the corners whose curve ends are more than `tolerance` metres apart.
  CoonsPatch(std::array<NurbsCurve, 4> curves, double tolerance,
             std::array<std::string, 4> names = {"v=0 curve", "v=1 curve", "u=0 curve", "u=1 curve"});

  const NurbsCurve& curve(int edge) const { return curves_[edge]; }
  bool reversed(int edge) const { return orient_.reversed[edge]; }
  const PatchOrientation& orientation() const { return orient_; }
  /// Corner point, taken from the v=0 / v=1 curves.
  const Vec3& corner(int c) const { return corners_[c]; }

  /// Curve parameter of edge `edge` at patch parameter t in [0, 1] (ends are exact).
  double curve_param(int edge, double t) const;
  /// Patch parameter t in [0, 1] of curve parameter u on edge `edge`.
  double patch_param(int edge, double u) const;
  /// Point of edge `edge` at patch parameter t: exactly the curve's point.
  Vec3 edge_point(int edge, double t) const;
  /// f(u, v); on the boundary it returns exactly the boundary curve's point.
  Vec3 point(double u, double v) const;

  /// f(u, v) and its partial derivatives f_u, f_v (from the curves' first derivatives).
  std::array<Vec3, 3> derivatives(double u, double v) const;
  /// The point of the patch closest to p near (u0, v0): Gauss-Newton on |f(u,v) - p|^2 with the
  /// parameters kept in [0, 1]^2 (a local minimum; the start decides which one).
  struct Projection {
    double u = 0, v = 0;
    Vec3 point;
    double distance = 0;
  };
  Projection closest_point(const Vec3& p, double u0, double v0) const;

  /// Uniform parameter grid (linspace(0,1,nu) x linspace(0,1,nv)), as the paper's script.
  StructuredGrid grid(int nu, int nv) const;
  /// Grid whose boundary rows are the given edge samples, bit for bit (v-edges: nu samples each,
  /// u-edges: nv samples each, corners shared). Interior points are the discrete Coons patch
  /// (transfinite interpolation) of the samples; with the same parameters on opposite edges it
  /// is eq. (3) at (u_i, v_j).
  StructuredGrid grid(const std::array<EdgeSamples, 4>& edges) const;
  /// Uniform-parameter samples of one edge.
  EdgeSamples uniform_samples(int edge, int n) const;

 private:
  std::array<NurbsCurve, 4> curves_;
  PatchOrientation orient_;
  std::array<Vec3, 4> corners_;
};

}  // namespace sbrm
