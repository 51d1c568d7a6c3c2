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
  plc_check.cpp       # CGAL: box_intersection_d + exact predicates
  plc_writers.cpp
  curved_surface.cpp
  wells.cpp
  conformity.cpp
  tetgen_backend.cpp  # TetGen: the only file that includes tetgen.h
  child_process.cpp   # forked guard for the mesher calls
  surface_fidelity.cpp  # CGAL AABB trees: Hausdorff distances mesh faces <-> surfaces
)
add_library(sbrm::meshing ALIAS sbrm_meshing)
find_package(Threads REQUIRED)
target_link_libraries(sbrm_meshing PUBLIC sbrm::core PRIVATE CGAL::CGAL Threads::Threads ${TETGEN_LIBRARY} sbrm_warnings)
target_include_directories(sbrm_meshing PRIVATE ${TETGEN_INCLUDE_DIR})

# CGAL Mesh_3: the cross-validation mesher (sbrm mesh --mesher cgal, sbrm compare), one TU.
if(SBRM_WITH_CGAL_MESH3)
  target_sources(sbrm_meshing PRIVATE cgal_mesh3_backend.cpp)
  target_compile_definitions(sbrm_meshing PUBLIC SBRM_WITH_CGAL_MESH3=1)
  set_source_files_properties(cgal_mesh3_backend.cpp PROPERTIES COMPILE_OPTIONS "-Wno-shadow;-Wno-pedantic")
  if(SBRM_CGAL_TBB)
    find_package(TBB)
    if(TBB_FOUND)
      include(CGAL_TBB_support)
      target_link_libraries(sbrm_meshing PRIVATE CGAL::TBB_support)
    endif()
  endif()
endif()
# CGAL's own headers trip -Wshadow/-Wpedantic; keep our warnings on our code only.
set_source_files_properties(cdt2.cpp exact_predicates.cpp plc_check.cpp tetgen_backend.cpp surface_fidelity.cpp PROPERTIES COMPILE_OPTIONS "-Wno-shadow;-Wno-pedantic")
