find_package(CGAL REQUIRED)

add_library(sbrm_meshing
  curve_sampling.cpp
  cdt2.cpp            # CGAL: constrained Delaunay + Mesh_2
  surface_assembly.cpp
  plc.cpp
  plc_check.cpp       # CGAL: box_intersection_d + exact predicates
  plc_writers.cpp
  curved_surface.cpp
)
add_library(sbrm::meshing ALIAS sbrm_meshing)
find_package(Threads REQUIRED)
target_link_libraries(sbrm_meshing PUBLIC sbrm::core PRIVATE CGAL::CGAL Threads::Threads sbrm_warnings)
# CGAL's own headers trip -Wshadow/-Wpedantic; keep our warnings on our code only.
set_source_files_properties(cdt2.cpp plc_check.cpp PROPERTIES COMPILE_OPTIONS "-Wno-shadow;-Wno-pedantic")
