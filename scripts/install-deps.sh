#!/usr/bin/env bash
# Installs the Debian 12 packages sbrm needs, only those that are missing (idempotent).
# Each package and why it is here is listed in the README ("Dependencies").
set -euo pipefail
pkgs=(
  cmake make g++ ccache pkg-config      # build
  clang-format                           # the source format check of .ci/run (make format)
  libeigen3-dev                          # linear algebra (NURBS fitting, later the solver)
  libyaml-cpp-dev                        # model file parser (YAML 1.2, reads JSON too), with line/column marks
  libfmt-dev                             # message formatting
  nlohmann-json3-dev                     # report.json
  libcli11-dev                           # command line
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev  # CGAL 5.5: constrained Delaunay (sides), exact PLC checks
  libhypre-dev libopenmpi-dev             # hypre BoomerAMG (algebraic multigrid for the pressure; hypre needs MPI)
  libtbb-dev                             # TBB: CGAL Mesh_3 parallel meshing
  libtet1.5-dev                          # TetGen 1.5 library (volume meshing)
  tetgen                                 # the tetgen program: reads our .poly back, `tetgen -d` in tests and benchmarks
  libgtest-dev libgmock-dev              # unit tests
  libbenchmark-dev                       # test/bench (Google Benchmark)
  python3 python3-meshio python3-numpy python3-yaml  # independent readers in tests
  gmsh                                   # opens our .msh files in the tests
  chromium                               # renders OUT/index.html headless in the page tests
  pybind11-dev python3-dev python3-pytest  # the Python module (import sbrm) and its tests
  python3-matplotlib                     # the example study's plots (examples/mesh_size_study.py)
  libopm-simulators-bin python3-opm-common  # OPM Flow (program flow) and its result readers: the independent judge in test/opm
)
missing=()
for p in "${pkgs[@]}"; do
  [[ "$p" == \#* ]] && continue
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; else SUDO=; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
