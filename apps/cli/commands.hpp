#pragma once
/// \file commands.hpp
/// The sbrm subcommands. Each returns the process exit code (0 only on success) and writes its
/// human summary to stdout and its problems to stderr.

#include <string>
#include <string_view>
#include <vector>

#include "apps/stages/meshers.hpp"
#include "core/io/tet_mesh_writers.hpp"

namespace sbrm::app {

/// sbrm check MODEL [-o OUT]: read and validate the model and check its PLC; report every
/// problem (with -o also in OUT/report.json: valid_model, model_problems[], plc.check.ok,
/// plc.check.problems[]).
int check(const std::string& model_path, const std::string& out_dir);
/// sbrm build MODEL -o OUT: curves.vtu, patches.vtu, report.json.
/// `section`: the vertical section of the pictures (parse_section in apps/report/pictures.hpp; "" = through
/// the wells).
/// `write_model`: a file for the model with its crossings resolved (core/model_writer.hpp), "" = none.
int build(const std::string& model_path, const std::string& out_dir, const std::string& section = "",
          const std::string& write_model = "");
/// sbrm surface MODEL --patch NAME -o OUT: appendix A, parametric against distance coordinates.
int surface(const std::string& model_path, const std::string& patch, const std::string& out_dir, int grid_u,
            int grid_v);

enum class MeshCommand { Mesh, Simulate, Run };
const char* to_string(MeshCommand c);  ///< "mesh", "simulate", "run"

/// The mesh files `sbrm mesh` writes (`--formats`, a comma-separated list): `vtu` (mesh.vtu, appended
/// raw binary) or `vtu-ascii`, `msh` (mesh.msh, Gmsh 4.1 binary) or `msh-ascii`, `tetgen`
/// (mesh.node/.ele/.face, text). The default: vtu,msh.
struct MeshFormats {
  bool vtu = true, msh = true, tetgen = false;
  VtuEncoding vtu_encoding = VtuEncoding::Appended;
  MshEncoding msh_encoding = MshEncoding::Binary;
  std::vector<std::string> files() const;  ///< the mesh files, in the order report.json lists them
};
constexpr const char* kDefaultMeshFormats = "vtu,msh";
/// Throws InvalidInput naming the choices for an unknown or repeated name, or an empty list.
MeshFormats parse_mesh_formats(std::string_view list);

/// sbrm mesh MODEL -o OUT [--mesher tetgen|cgal] [--formats LIST]: the volume mesh, its quality and
/// its files; sbrm simulate: then the waterflood; sbrm run: the waterflood when the model sets
/// simulation.end_time. Exit 3 when the mesher fails; a failure leaves OUT/report.json with its error.
/// `formats`: the mesh files written; pictures (surfaces.svg, section.svg, saturation.svg after a
/// simulation) and OUT/index.html too, `section` as for build; `quiet`: no progress lines during
/// the simulation (apps/stages/simulation.hpp).
int mesh(const std::string& model_path, const std::string& out_dir, Mesher mesher, MeshCommand command,
         const MeshFormats& formats = {}, const std::string& section = "", bool quiet = false);

/// sbrm compare MODEL -o OUT: TetGen and CGAL Mesh_3 on the same PLC at matched tet counts;
/// OUT/compare.md, compare.json, compare.svg, tetgen.vtu, cgal.vtu.
/// Also OUT/index.html with the two meshers side by side and a section of each mesh.
int compare(const std::string& model_path, const std::string& out_dir, const std::string& section = "");

/// sbrm quality MESH [-o OUT] [--model MODEL]: measure any mesh file sbrm writes (.vtu, .msh, TetGen
/// .node/.ele); with a model, also the bound of the smallest dihedral angle (report.json "geometry").
int quality(const std::string& mesh_path, const std::string& out_dir, const std::string& model_path = "");

}  // namespace sbrm::app
