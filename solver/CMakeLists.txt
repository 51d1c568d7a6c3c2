add_library(sbrm_solver
  relperm.cpp
  buckley_leverett.cpp
  dual_mesh.cpp
  cvfem.cpp
  impes.cpp
)
add_library(sbrm::solver ALIAS sbrm_solver)
target_link_libraries(sbrm_solver PUBLIC sbrm::core PRIVATE Eigen3::Eigen sbrm_warnings)
# Eigen's headers trip -Wshadow.
set_source_files_properties(impes.cpp PROPERTIES COMPILE_OPTIONS "-Wno-shadow")
