#pragma once
/// \file intersections.hpp
/// Patches that cross with no curve drawn where they meet: the crossing computed exactly and the
/// patches cut along it, so that the rest of the pipeline sees the model a user would have drawn
/// by hand (the paper's shared curves, data/examples/crossing_pair.yaml).
///
/// For every pair of patches whose control-point boxes overlap, the crossing is found in exact
/// rational arithmetic (CGAL's Exact_rational; CGAL stays in intersections.cpp) and rounded once
/// to doubles. A crossing is resolved by the model's rule for the pair (`intersections:`,
/// data/README.md):
///   - cross [A, B]: both continue. Each is cut in two along the derived curve `A|B`, so four
///     patches share it (an X-junction).
///   - A ends_at B, keep P: A keeps the part on P's side of B, B is cut in two (a T-junction).
/// The curves of the two patches on which the derived curve ends are cut there (`c:1`, `c:2`), so
/// its end points are shared curve end points: on a box side they are vertices of that side's
/// constrained Delaunay triangulation, never Steiner points on a curve. Cut patches are named
/// `A:1` (the part with A's corner (u=0, v=0)) and `A:2`; each keeps A's name in `origin`.
///
/// Two planar patches bounded by straight curves (degree 1, two control points, the four corners
/// in one plane, exactly) are crossed exactly, as above. Any other pair whose sampled boxes
/// overlap is crossed on its smooth surfaces (intersections_curved.hpp: an exact intersection of
/// the two sampled triangle soups for the topology, Newton's method for the points); the derived
/// curve is the cubic B-spline through points on both surfaces a sixteenth of the edge length apart
/// (closer where it needs them to stay within a hundredth of mesh.tolerance of both), and
/// the parts of a curved patch keep its surface (core/model.hpp PatchWithin). So far a crossing
/// runs from one edge of both patches to the opposite edge, its ends where the two patches' edge
/// curves meet, each patch crossing at most one other; other crossings are refused with their
/// place and the reason.
/// A pair that meets only along a curve both share (c12, c15 of the paper's model) is no crossing.

#include "core/model.hpp"

namespace sbrm {

/// The model with every crossing of two patches resolved by its rule (m.intersections lists them;
/// m.intersections_resolved is set). Throws InvalidInput, located, for a crossing no rule covers
/// (naming the pair, where the computed curve runs and the rule that would resolve it), a rule
/// whose patches never cross, a keep point on the other patch, and the crossings not supported yet.
/// A model without crossings of planar patches comes back unchanged.
Model resolve_intersections(const Model& m);

}  // namespace sbrm
