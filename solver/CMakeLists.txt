add_library(sbrm_solver
  relperm.cpp
  buckley_leverett.cpp
  dual_mesh.cpp
  cvfem.cpp
  fractional_flow.cpp
  pressure_solver.cpp
  transport.cpp
  wells.cpp
  phase_transport.cpp
  impes.cpp
)
add_library(sbrm::solver ALIAS sbrm_solver)
target_link_libraries(sbrm_solver PUBLIC sbrm::core PRIVATE Eigen3::Eigen sbrm_warnings)

# Algebraic multigrid for the pressure (hypre's BoomerAMG; hypre needs MPI, run as a singleton).
if(SBRM_WITH_HYPRE)
  target_sources(sbrm_solver PRIVATE amg.cpp)
  target_include_directories(sbrm_solver SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
  target_link_libraries(sbrm_solver PRIVATE ${HYPRE_LIBRARY} MPI::MPI_CXX fmt::fmt)
  target_compile_definitions(sbrm_solver PUBLIC SBRM_WITH_HYPRE=1)
endif()
