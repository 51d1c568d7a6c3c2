cmake_minimum_required(VERSION 3.25)
# Release is -O2 without debug info (CI time matters more than the last few percent). Set before
# project() as the cache's initial value, so -DCMAKE_CXX_FLAGS_RELEASE=... still overrides it.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags of the Release build type")
project(sbrm VERSION 0.1.0 LANGUAGES CXX)

# Surface-based reservoir models: NURBS curves -> Coons patches -> PLC -> tets -> CVFEM.
# Layout and dependency direction (enforced by target_link_libraries and scripts/check-layers.py):
#   core <- meshing, solver <- apps/stages <- apps/report <- apps/cli, apps/batch, python.
#   meshing and solver never see each other.

string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" SBRM_TOPLEVEL)
option(SBRM_BUILD_TESTS "Build the unit and end-to-end tests" ${SBRM_TOPLEVEL})
option(SBRM_BUILD_APPS "Build the sbrm command line program" ON)
option(SBRM_BUILD_BENCH "Build the Google Benchmark programs under test/bench" ${SBRM_TOPLEVEL})
option(SBRM_WERROR "Treat warnings as errors" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# CGAL Mesh_3 as the cross-validation mesher (CGAL is required anyway; this is the heavy TU).
option(SBRM_WITH_CGAL_MESH3 "CGAL Mesh_3 backend: sbrm mesh --mesher cgal, sbrm compare" ON)
option(SBRM_CGAL_TBB "CGAL Mesh_3 parallel meshing with TBB (mesh.cgal.parallel)" OFF)

# hypre (BoomerAMG) for the pressure solves on large meshes: on where Debian's libhypre-dev is found.
option(SBRM_WITH_HYPRE "Algebraic multigrid (hypre BoomerAMG) for the pressure solves" ON)
if(SBRM_WITH_HYPRE)
  find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
  find_library(HYPRE_LIBRARY HYPRE)
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX)
  if(NOT HYPRE_INCLUDE_DIR OR NOT HYPRE_LIBRARY OR NOT MPI_CXX_FOUND)
    message(WARNING "hypre or MPI not found (Debian: libhypre-dev): building without algebraic multigrid")
    set(SBRM_WITH_HYPRE OFF)
  endif()
endif()
message(STATUS "sbrm: hypre BoomerAMG ${SBRM_WITH_HYPRE}")

# Our warnings, on our own code only: every third-party header (CGAL, Eigen, TetGen, hypre) is a
# system header and stays silent. CI builds with -DSBRM_WERROR=ON.
add_library(sbrm_warnings INTERFACE)
target_compile_options(sbrm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(SBRM_WERROR)
  target_compile_options(sbrm_warnings INTERFACE -Werror)
endif()

# The Python module (import sbrm, python/): on where pybind11 (Debian's pybind11-dev) and the Python
# headers are found; built for Debian's /usr/bin/python3 unless Python_EXECUTABLE says otherwise.
# The static libraries it links are then position-independent.
option(SBRM_PYTHON "The Python module (import sbrm; pybind11), where pybind11 is found" ON)
if(SBRM_PYTHON)
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(WARNING "pybind11 or the Python headers not found (Debian: pybind11-dev python3-dev): building without the Python module")
    set(SBRM_PYTHON OFF)
  else()
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  endif()
endif()
message(STATUS "sbrm: Python module ${SBRM_PYTHON}")

add_subdirectory(core)
add_subdirectory(meshing)
add_subdirectory(solver)
if(SBRM_BUILD_APPS)
  find_package(CLI11 REQUIRED)
endif()
if(SBRM_BUILD_APPS OR SBRM_PYTHON)
  add_subdirectory(apps)  # the stages and the report always; the command line and the batch with SBRM_BUILD_APPS
endif()
if(SBRM_PYTHON)
  add_subdirectory(python)
endif()
if(SBRM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
option(SBRM_BUILD_FUZZERS "Build the libFuzzer targets (clang; test/fuzz/run.sh)" OFF)
if(SBRM_BUILD_FUZZERS)
  add_subdirectory(test/fuzz fuzz)
endif()
