#pragma once
/// \file curve_sampling.hpp
/// Every curve of the model sampled once; every surface touching a curve reuses these points bit
/// for bit. Sample counts are made consistent by a union-find over "opposite edges of a patch"
/// (a curve shared by several patches carries its count to all of them).

#include <array>
#include <vector>

#include "core/coons_patch.hpp"
#include "core/model.hpp"

namespace sbrm {

struct CurveSamples {
  std::vector<double> u;     ///< curve parameters, increasing, first u_min and last u_max
  std::vector<Vec3> points;  ///< the curve's points there [m]
};

struct CurveSampling {
  std::vector<CurveSamples> curves;  ///< one per model curve
  std::vector<Index> count_class;    ///< per curve: representative of its equal-count class
  size_t num_points() const;
};

/// Samples every curve: counts from the patches' fixed grids where given, otherwise from the
/// target edge length (the longest curve of a class decides); placement along arc length or
/// uniform in the parameter (mesh.curve_sampling). Throws InvalidInput when two patches fix
/// different counts on curves that must carry the same count.
CurveSampling sample_curves(const Model& model);

/// The four edges of a patch as EdgeSamples in the patch's direction (copies of the samples).
std::array<EdgeSamples, 4> patch_edge_samples(const Model& model, const CurveSampling& s, Index patch);

/// Structured grid of a patch on the shared curve samples.
StructuredGrid patch_grid(const Model& model, const CurveSampling& s, Index patch);

}  // namespace sbrm
