#pragma once
/// \file face_labels.hpp
/// Labels of a mesh's boundary faces spread from the faces that have one to those that do not,
/// across shared edges, between faces with the same subdomains on their two sides. CGAL Mesh_3's
/// restricted facets carry the surface ids, but near sharp features they need not coincide with the
/// boundary between the cells' subdomains: each boundary face without a restricted facet takes the
/// label of a neighbour of the same interface.

#include <array>
#include <cstdint>
#include <vector>

namespace sbrm {

inline constexpr int kUnlabelled = -2;  ///< a face no label has reached (yet)

struct FaceLabelSpread {
  std::int64_t labelled_by_neighbours = 0;  ///< faces that were kUnlabelled and got a label
  std::int64_t unlabelled = 0;              ///< faces still kUnlabelled: no labelled face of their interface
};

/// `faces`: three vertex ids per face; `sides`: the two subdomains of each face, ordered (lower,
/// higher); `labels`: per face, a label >= 0 or kUnlabelled, spread in place (a flood fill over the
/// faces' shared edges, each face visited once). The result does not depend on the faces' order
/// when every interface's labelled faces agree.
FaceLabelSpread spread_face_labels(const std::vector<std::array<std::int64_t, 3>>& faces,
                                   const std::vector<std::array<int, 2>>& sides, std::vector<int>& labels);

}  // namespace sbrm
