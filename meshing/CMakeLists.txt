find_package(CGAL REQUIRED)
# Debian ships TetGen 1.5 (libtet1.5-dev) without a CMake config.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)

add_library(sbrm_meshing
  curve_sampling.cpp
  cdt2.cpp            # CGAL: constrained Delaunay + Mesh_2
  surface_assembly.cpp
  plc.cpp
  exact_predicates.cpp  # CGAL: exact predicates (Epick) and rationals for plc.cpp and wells.cpp
  box_pairs.cpp       # the broad phase: pairs of intersecting boxes, a uniform grid on every core
  intersections.cpp   # CGAL: exact rationals; crossing patches cut along their computed curve
  intersections_curved.cpp  # CGAL: Epeck triangle soups; the crossing of curved patches
  plc_check.cpp       # CGAL: exact predicates (box_intersection_d as the fallback broad phase)
  plc_geometry.cpp    # CGAL: box_intersection_d + exact rational distances (junction wedges, near contacts)
  plc_writers.cpp
  curved_surface.cpp
  wells.cpp
  conformity.cpp
  tetgen_backend.cpp  # TetGen: the only file that includes tetgen.h
  child_process.cpp   # forked guard for the mesher calls, and the one codec of their replies
  face_labels.cpp     # boundary-face labels spread across shared edges (the CGAL meshes)
  mesh_improve.cpp    # flips and smoothing after the mesher (exact orientation predicates)
  well_snapping.cpp   # CGAL kd-tree: well nodes to the nearest mesh nodes (the CGAL meshes)
  surface_fidelity.cpp  # CGAL AABB trees: Hausdorff distances mesh faces <-> surfaces
)
add_library(sbrm::meshing ALIAS sbrm_meshing)
find_package(Threads REQUIRED)
target_link_libraries(sbrm_meshing PUBLIC sbrm::core PRIVATE CGAL::CGAL Threads::Threads ${TETGEN_LIBRARY} sbrm_warnings)
target_include_directories(sbrm_meshing PRIVATE ${TETGEN_INCLUDE_DIR})

# CGAL Mesh_3: the cross-validation mesher (sbrm mesh --mesher cgal, sbrm compare), one TU of
# ~100 s in a library of its own: it includes only core/mesh_options.hpp, core/tet_mesh.hpp and
# meshing/plc.hpp of ours, so a change to the model or to the rest of meshing does not rebuild it.
if(SBRM_WITH_CGAL_MESH3)
  add_library(sbrm_cgal_mesh3 STATIC cgal_mesh3_backend.cpp)
  add_library(sbrm::cgal_mesh3 ALIAS sbrm_cgal_mesh3)
  target_link_libraries(sbrm_cgal_mesh3 PUBLIC sbrm::meshing PRIVATE CGAL::CGAL sbrm_warnings)
  target_compile_definitions(sbrm_meshing PUBLIC SBRM_WITH_CGAL_MESH3=1)
  if(SBRM_CGAL_TBB)
    find_package(TBB)
    if(TBB_FOUND)
      include(CGAL_TBB_support)
      target_link_libraries(sbrm_cgal_mesh3 PRIVATE CGAL::TBB_support)
    endif()
  endif()
endif()
