add_library(sbrm_solver
  relperm.cpp
  buckley_leverett.cpp
)
add_library(sbrm::solver ALIAS sbrm_solver)
target_link_libraries(sbrm_solver PUBLIC sbrm::core PRIVATE sbrm_warnings)
