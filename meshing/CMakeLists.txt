add_library(sbrm_meshing
  curve_sampling.cpp
)
add_library(sbrm::meshing ALIAS sbrm_meshing)
target_link_libraries(sbrm_meshing PUBLIC sbrm::core PRIVATE sbrm_warnings)
