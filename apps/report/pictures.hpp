#pragma once
/// \file pictures.hpp
/// The pictures sbrm writes itself as SVG (no plotting library, nothing to install): the model's
/// surfaces in a 3D view coloured by surface (the paper's figure 6), a vertical section through the
/// tet mesh coloured by region with the worst tets marked (figures 7 and 10), and the water
/// saturation on that section (figure 11).

#include <string>
#include <string_view>
#include <vector>

#include "core/model.hpp"
#include "core/quality.hpp"
#include "core/tet_mesh.hpp"
#include "meshing/plc.hpp"

namespace sbrm::app {

/// A vertical section plane: the plane through the horizontal line from (x0, y0) to (x1, y1),
/// clipped to the box. `why` says where it comes from (the option, or the wells it goes through).
struct SectionPlane {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 0;
  std::string why;
};

/// The default section: the vertical plane through the tops of the first injector and the first
/// producer (else the first two wells; one well: along x through it; no well: along x through the
/// box centre), extended to the box sides.
/// Text for XML and HTML: <, >, & and " as entities (the pictures and the pages).
std::string escape(std::string_view text);

SectionPlane default_section(const Model& m);
/// `text` is "X0,Y0,X1,Y1" (two points in plan, metres), "x=X" or "y=Y" (a plane of constant x or
/// y); "" gives default_section. Throws InvalidInput on anything else, or on a line that misses the box.
SectionPlane parse_section(std::string_view text, const Model& m);
/// The plane extended or clipped to the box's plan rectangle (its two ends on the box sides).
SectionPlane clip_to_box(SectionPlane p, const BBox3& box);

/// One tet cut by the section: its index and the cut polygon, as points along the section (s, from
/// the plane's first end [m]) and z [m], with for each polygon point the two tet nodes and the
/// weight of the second (the point is (1-w) a + w b), so a node field can be interpolated onto it.
struct SectionPiece {
  Index tet = kNone;
  std::vector<std::array<double, 2>> points;  ///< (s, z), counter-clockwise
  std::vector<std::array<Index, 2>> edge_nodes;
  std::vector<double> weight;
};
struct MeshSection {
  SectionPlane plane;
  double length = 0;  ///< of the section line [m]
  double zmin = 0, zmax = 0;
  std::vector<SectionPiece> pieces;
};
MeshSection cut_mesh(const TetMesh& mesh, const SectionPlane& plane, const BBox3& box);

/// surfaces.svg: the PLC's model surfaces (box sides left out, the box drawn as edges), flat-shaded
/// in an oblique view, one colour per surface, the wells as lines and the section line on top.
std::string surfaces_svg(const Model& m, const Plc& plc, const SectionPlane& section);
/// section.svg: the cut tets coloured by region, mesh edges drawn, tets above aspect ratio 6 darkened
/// and the `worst` worst (by aspect ratio) among the cut ones marked with a magenta circle.
std::string section_svg(const TetMesh& mesh, const MeshSection& s, const MeshQuality& q,
                        const std::string& title, size_t worst = 10);
/// saturation.svg: the water saturation (a node field) interpolated onto the section, on a colour scale.
std::string saturation_svg(const TetMesh& mesh, const MeshSection& s, const std::vector<double>& sw,
                           double time_s, const std::string& title);

}  // namespace sbrm::app
