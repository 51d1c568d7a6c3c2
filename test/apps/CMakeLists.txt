# End-to-end tests of the sbrm program.
find_program(SBRM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SBRM_PYTHON3)
  find_program(SBRM_PYTHON3 python3 REQUIRED)
endif()
execute_process(COMMAND ${SBRM_PYTHON3} -c "import meshio, numpy, yaml" RESULT_VARIABLE py_ok OUTPUT_QUIET ERROR_QUIET)
if(NOT py_ok EQUAL 0)
  message(FATAL_ERROR "${SBRM_PYTHON3} cannot import meshio, numpy and yaml: install python3-meshio python3-numpy python3-yaml")
endif()

find_program(SBRM_TETGEN tetgen REQUIRED)

# One test per broken model: `sbrm check` must fail with the message the model's header expects.
file(GLOB broken_models CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/broken/*)
foreach(model IN LISTS broken_models)
  get_filename_component(stem ${model} NAME_WE)
  set(extra "")
  if(stem STREQUAL "not_json")
    set(extra "-DEXPECT=not valid YAML or JSON")
  elseif(stem STREQUAL "zero_bytes")
    set(extra "-DEXPECT=the file is empty")
  # Files whose encoding cannot hold readable "# expect:" lines.
  elseif(stem STREQUAL "utf16_no_bom")
    set(extra "-DEXPECT=looks like UTF-16 without a byte-order mark;iconv")
  elseif(stem STREQUAL "utf32_bom")
    set(extra "-DEXPECT=the file is UTF-32;iconv")
  elseif(stem STREQUAL "utf16_bom_unknown_key")
    set(extra "-DEXPECT=unknown key 'contorl_points'; did you mean 'control_points'")
  endif()
  add_test(NAME broken.${stem}
           COMMAND ${CMAKE_COMMAND} -DSBRM=$<TARGET_FILE:sbrm> -DMODEL=${model} ${extra}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
endforeach()

# The valid models of the hostile-input corpus (issue #12: unusual encodings, warnings, extreme but
# valid numbers) mesh, with the region volumes their headers state (valid_model_test.py).
file(GLOB hostile_models CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/hostile/*.yaml)
foreach(model IN LISTS hostile_models)
  get_filename_component(stem ${model} NAME_WE)
  add_test(NAME hostile.${stem}
           COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/valid_model_test.py $<TARGET_FILE:sbrm> ${model}
                   ${CMAKE_CURRENT_BINARY_DIR}/hostile_${stem})
endforeach()
# A folder given as the model file is named as a folder (not "the file is empty").
add_test(NAME hostile.directory_as_model
         COMMAND ${CMAKE_COMMAND} -DEXIT=1 "-DMATCH=is a directory, not a model file" -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/expect_output.cmake -- $<TARGET_FILE:sbrm> check ${PROJECT_SOURCE_DIR}/data)

# Every example model passes the check.
file(GLOB_RECURSE example_models CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/paper/*.yaml
     ${PROJECT_SOURCE_DIR}/data/examples/*.yaml)
foreach(model IN LISTS example_models)
  get_filename_component(stem ${model} NAME_WE)
  get_filename_component(dir ${model} DIRECTORY)
  get_filename_component(dir ${dir} NAME)
  add_test(NAME check.${dir}.${stem}
           COMMAND ${CMAKE_COMMAND} -DEXIT=0 "-DMATCH=: ok" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_output.cmake --
                   $<TARGET_FILE:sbrm> check ${model})
  add_test(NAME tetgen_reads_poly.${dir}.${stem}
           COMMAND ${CMAKE_COMMAND} -DSBRM=$<TARGET_FILE:sbrm> -DMODEL=${model} -DTETGEN=${SBRM_TETGEN}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/tetgen_${dir}_${stem} -P ${CMAKE_CURRENT_SOURCE_DIR}/tetgen_reads_poly.cmake)
endforeach()

add_test(NAME build.paper.meshio_readback
         COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/build_readback_test.py $<TARGET_FILE:sbrm>
                 ${PROJECT_SOURCE_DIR}/data/paper/model.yaml ${CMAKE_CURRENT_BINARY_DIR}/readback_paper)
foreach(case json failed_build_leaves_nothing failed_rerun_moves_results_aside rebuild_replaces_outputs check_report
             quality_roundtrip mesher_failure_is_reported write_model paper_auto memory)
  add_test(NAME cli.${case}
           COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py $<TARGET_FILE:sbrm>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${case} ${case})
endforeach()

# The geometric bound before meshing (issue #13): the smallest junction wedge of planar wedges of
# known angle, and a near contact of two surfaces 20 micrometres apart (test/data/geometry/).
foreach(case wedge_5 wedge_2 wedge_0_5 parallel mesh_below_bound)
  add_test(NAME geometry.${case}
           COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/geometry_test.py $<TARGET_FILE:sbrm>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/geometry_${case} ${case})
endforeach()
# The bound on the paper's model and on the sweep variant of data/sweeps/regressions/, against an
# independent computation from surface.vtu (meshio + numpy).
# The regression variant fails the check (its c12 wedge, 0.032 degrees, is below mesh.min_wedge_angle);
# with the limit off (generated here: mesh.min_wedge_angle: 0) it shows what TetGen makes of it.
file(READ ${PROJECT_SOURCE_DIR}/data/sweeps/regressions/paper_a20_v8_wrong_regions.yaml wrong_regions_yaml)
string(REPLACE "\nmesh:\n" "\nmesh:\n  min_wedge_angle: 0\n" wrong_regions_yaml "${wrong_regions_yaml}")
set(WRONG_REGIONS_NO_LIMIT ${CMAKE_CURRENT_BINARY_DIR}/paper_a20_v8_wrong_regions_no_wedge_limit.yaml)
file(WRITE ${WRONG_REGIONS_NO_LIMIT} "${wrong_regions_yaml}")
add_test(NAME check.thin_wedge_regression
         COMMAND ${CMAKE_COMMAND} -DSBRM=$<TARGET_FILE:sbrm>
                 -DMODEL=${PROJECT_SOURCE_DIR}/data/sweeps/regressions/paper_a20_v8_wrong_regions.yaml
                 "-DEXPECT=PLC check (thin_wedge);meet along curve 'c12';below mesh.min_wedge_angle 0.1 degrees"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
foreach(model paper/model sweeps/regressions/paper_a20_v8_wrong_regions)
  string(REPLACE "/" "." name ${model})
  set(bound_model ${PROJECT_SOURCE_DIR}/data/${model}.yaml)
  if(model MATCHES "wrong_regions")
    set(bound_model ${WRONG_REGIONS_NO_LIMIT})
  endif()
  add_test(NAME geometry.bound.${name}
           COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/geometry_test.py $<TARGET_FILE:sbrm>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/geometry_bound_${name} bound:${bound_model})
endforeach()

# Appendix A: distance coordinates against parametric coordinates on a stretched patch.
add_test(NAME surface.curved_surface.aspect_ratio
         COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/curved_surface_test.py $<TARGET_FILE:sbrm>
                 ${PROJECT_SOURCE_DIR}/data/curved_surface/model.yaml stretched ${CMAKE_CURRENT_BINARY_DIR}/curved_surface)

# sbrm mesh on the example models of the TetGen issue, read back by meshio, gmsh and tetgen.
find_program(SBRM_GMSH gmsh REQUIRED)
foreach(model paper/model buckley_leverett/model buckley_leverett/model_fine examples/layered_box examples/crossing_pair
              examples/crossing_pair_auto)
  string(REPLACE "/" "." name ${model})
  add_test(NAME mesh.${name}.readback
           COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/mesh_readback_test.py $<TARGET_FILE:sbrm>
                   ${PROJECT_SOURCE_DIR}/data/${model}.yaml ${CMAKE_CURRENT_BINARY_DIR}/mesh_${name})
endforeach()
set_tests_properties(mesh.buckley_leverett.model_fine.readback PROPERTIES LABELS slow)
# The files on request (sbrm mesh --formats): ASCII VTU and MSH, TetGen's; and the binary ones with
# TetGen's beside them on the paper's model.
add_test(NAME mesh.examples.layered_box.readback_ascii_tetgen
         COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/mesh_readback_test.py $<TARGET_FILE:sbrm>
                 ${PROJECT_SOURCE_DIR}/data/examples/layered_box.yaml ${CMAKE_CURRENT_BINARY_DIR}/mesh_layered_ascii
                 vtu-ascii,msh-ascii,tetgen)
add_test(NAME mesh.paper.model.readback_tetgen
         COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/mesh_readback_test.py $<TARGET_FILE:sbrm>
                 ${PROJECT_SOURCE_DIR}/data/paper/model.yaml ${CMAKE_CURRENT_BINARY_DIR}/mesh_paper_tetgen
                 vtu,msh,tetgen)

# CGAL Mesh_3 (the cross-validation mesher) and sbrm compare: exact volumes on the box, within 0.5%
# on the paper's model (its curved patches are approximated within the facet distance).
if(SBRM_WITH_CGAL_MESH3)
  foreach(case IN ITEMS "buckley_leverett/model:mesh:1e-9" "buckley_leverett/model:compare:1e-9"
                        "paper/model:mesh:0.005" "paper/model:compare:0.005")
    string(REPLACE ":" ";" parts ${case})
    list(GET parts 0 model)
    list(GET parts 1 mode)
    list(GET parts 2 tol)
    string(REPLACE "/" "." name ${model})
    # Sanitizer builds run Mesh_3 some 10x slower: their meshes are 3x coarser (27x fewer tets).
    set(scale 1)
    if(SBRM_SANITIZE)
      set(scale 3)
    endif()
    add_test(NAME cgal.${mode}.${name}
             COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cgal_test.py $<TARGET_FILE:sbrm>
                     ${PROJECT_SOURCE_DIR}/data/${model}.yaml ${CMAKE_CURRENT_BINARY_DIR}/cgal_${mode}_${name} ${mode} ${tol}
                     ${scale})
  endforeach()
endif()

# Buckley-Leverett validation (paper figure 13): L1 error at most 1.0 m on the ~1 m mesh and at most
# 0.6 m on the ~0.5 m mesh, and smaller on the finer one.
add_test(NAME simulate.buckley_leverett.coarse
         COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/simulate_bl_test.py $<TARGET_FILE:sbrm>
                 ${PROJECT_SOURCE_DIR}/data/buckley_leverett/model.yaml ${CMAKE_CURRENT_BINARY_DIR}/bl_coarse 1.0)
add_test(NAME simulate.buckley_leverett.fine
         COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/simulate_bl_test.py $<TARGET_FILE:sbrm>
                 ${PROJECT_SOURCE_DIR}/data/buckley_leverett/model_fine.yaml ${CMAKE_CURRENT_BINARY_DIR}/bl_fine 0.6
                 ${CMAKE_CURRENT_BINARY_DIR}/bl_coarse/out/report.json)
set_tests_properties(simulate.buckley_leverett.fine PROPERTIES DEPENDS simulate.buckley_leverett.coarse)
set_tests_properties(simulate.buckley_leverett.coarse simulate.buckley_leverett.fine PROPERTIES LABELS slow TIMEOUT 3000)

# sbrm batch (issue #7): a mixed manifest whose statuses are known by construction, and a second
# invocation that runs nothing; kill -9 of the driver and a resume equal to an uninterrupted run;
# manifest errors with file:line:column and key; memory limits end as out_of_memory, never a crash
# (RLIMIT_AS is not applied under AddressSanitizer, so not in the asan preset).
set(batch_cases mixed resume manifest_errors wrong_regions sweep_expansion corpus_verdicts)
if(SBRM_WITH_CGAL_MESH3)
  list(APPEND batch_cases cgal_stages)
endif()
if(NOT SBRM_SANITIZE)
  list(APPEND batch_cases memory_limit)
endif()
foreach(case IN LISTS batch_cases)
  add_test(NAME batch.${case}
           COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/batch_test.py $<TARGET_FILE:sbrm>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/batch_${case} ${case})
  set_tests_properties(batch.${case} PROPERTIES TIMEOUT 300 LABELS batch)
endforeach()
# Its nine workers under 70-110 MB each take 15-18 s to run out of memory (6 s to mesh unlimited):
# 162 s inside a loaded full-suite run, over 300 s once on the reduced preset at load 4-6. The timeout
# guards against a hang, not a speed target.
if(NOT SBRM_SANITIZE)
  set_tests_properties(batch.memory_limit PROPERTIES TIMEOUT 600)
endif()

# The batch's worker processes and their classification, on real processes.
add_executable(sbrm_batch_tests batch_worker_test.cpp)
target_link_libraries(sbrm_batch_tests PRIVATE sbrm_batch GTest::gmock GTest::gtest_main sbrm_warnings)
gtest_discover_tests(sbrm_batch_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS batch)

# sbrm batch as a Slurm job array on a one-node cluster started by scripts/slurm-local.sh (it
# installs slurm-wlm and munge, as root): only with -DSBRM_TEST_SLURM=ON, then `ctest -L slurm`.
option(SBRM_TEST_SLURM "Register the Slurm test (starts a local cluster; needs root)" OFF)
if(SBRM_TEST_SLURM)
  add_test(NAME batch.slurm
           COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.py $<TARGET_FILE:sbrm> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/batch_slurm)
  set_tests_properties(batch.slurm PROPERTIES TIMEOUT 1200 LABELS slurm)
endif()

# A TetGen mesh that misses the exact region volumes is announced (the sweep variant where TetGen
# puts tets in the wrong region, measured against vertical rays by batch.wrong_regions); the
# paper's own model is the control.
add_test(NAME mesh.warns_when_tetgen_misses_the_volumes
         COMMAND ${CMAKE_COMMAND} -DEXIT=0 "-DMATCH=the TetGen mesh does not reproduce the model exactly"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_output.cmake -- $<TARGET_FILE:sbrm> mesh
                 ${WRONG_REGIONS_NO_LIMIT} -o ${CMAKE_CURRENT_BINARY_DIR}/warn_wrong_regions)
add_test(NAME mesh.no_warning_on_the_paper_model
         COMMAND ${CMAKE_COMMAND} -DEXIT=0 "-DMATCH=conformity ok" "-DNOMATCH=does not reproduce"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_output.cmake -- $<TARGET_FILE:sbrm> mesh
                 ${PROJECT_SOURCE_DIR}/data/paper/model.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/warn_paper)

# The pages (OUT/index.html) and pictures, opened as a person would: headless Chromium (Debian's
# chromium) renders each to a PNG that must not be blank and show the pictures, with no error logged
# (page_test.py; `selfcheck` proves the error capture and the blank check can fail).
find_program(SBRM_CHROMIUM NAMES chromium chromium-browser)
if(SBRM_CHROMIUM)
  set(page_test ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/page_test.py $<TARGET_FILE:sbrm> ${SBRM_CHROMIUM})
  add_test(NAME pages.selfcheck COMMAND ${page_test} ${CMAKE_CURRENT_BINARY_DIR}/pages_selfcheck selfcheck)
  add_test(NAME pages.build_paper COMMAND ${page_test} ${CMAKE_CURRENT_BINARY_DIR}/pages_build build
                                          ${PROJECT_SOURCE_DIR}/data/paper/model.yaml)
  add_test(NAME pages.mesh_paper COMMAND ${page_test} ${CMAKE_CURRENT_BINARY_DIR}/pages_mesh mesh
                                         ${PROJECT_SOURCE_DIR}/data/paper/model.yaml)
  add_test(NAME pages.run_layered_box COMMAND ${page_test} ${CMAKE_CURRENT_BINARY_DIR}/pages_run run
                                              ${PROJECT_SOURCE_DIR}/data/examples/layered_box.yaml)
  add_test(NAME pages.batch COMMAND ${page_test} ${CMAKE_CURRENT_BINARY_DIR}/pages_batch batch)
  if(SBRM_WITH_CGAL_MESH3)
    add_test(NAME pages.compare_layered_box COMMAND ${page_test} ${CMAKE_CURRENT_BINARY_DIR}/pages_compare compare
                                                    ${PROJECT_SOURCE_DIR}/data/examples/layered_box.yaml)
    set_tests_properties(pages.compare_layered_box PROPERTIES LABELS pages TIMEOUT 600)
  endif()
  set_tests_properties(pages.selfcheck pages.build_paper pages.mesh_paper pages.run_layered_box pages.batch
                       PROPERTIES LABELS pages TIMEOUT 600)
else()
  # Not skipped in silence: scripts/install-deps.sh installs chromium.
  add_test(NAME pages.chromium_missing COMMAND ${CMAKE_COMMAND} -E false)
  message(WARNING "chromium not found (Debian: chromium): the page tests fail until it is installed")
endif()

# A well that ends exactly on a surface that rounding puts just above it: its end is a crossing,
# and no flat tet appears there (issue 15: found with the five-spot of the OPM comparison).
add_test(NAME mesh.well_ends_on_surface
         COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/well_end_test.py $<TARGET_FILE:sbrm>
                 ${PROJECT_SOURCE_DIR}/test/data/wells/well_ends_on_top.yaml ${CMAKE_CURRENT_BINARY_DIR}/well_end)

# Hostile input, second round (issue 23): the output folder shared with its user (item 2) and
# signals with children (item 3). The full-disk case mounts a real small tmpfs (root only; it says
# SKIP with the reason elsewhere); the signal cases look for orphans by process id.
foreach(case users_previous_folder_survives users_file_is_never_replaced rerun_removes_its_own_stale_files
             file_size_limit full_disk stale_staging_is_removed)
  add_test(NAME hostile.output_folder.${case}
           COMMAND ${SBRM_PYTHON3} ${PROJECT_SOURCE_DIR}/test/hostile/output_folder_test.py $<TARGET_FILE:sbrm>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/hostile_out_${case} ${case})
  set_tests_properties(hostile.output_folder.${case} PROPERTIES LABELS hostile TIMEOUT 600)
endforeach()
add_test(NAME hostile.simulation_bounds
         COMMAND ${SBRM_PYTHON3} ${PROJECT_SOURCE_DIR}/test/hostile/simulation_bounds_test.py $<TARGET_FILE:sbrm>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/hostile_simulation_bounds)
set_tests_properties(hostile.simulation_bounds PROPERTIES LABELS hostile TIMEOUT 600)
add_test(NAME hostile.not_files
         COMMAND ${SBRM_PYTHON3} ${PROJECT_SOURCE_DIR}/test/hostile/not_files_test.py $<TARGET_FILE:sbrm>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/hostile_not_files)
set_tests_properties(hostile.not_files PROPERTIES LABELS hostile TIMEOUT 300)
if(SBRM_PYTHON)
  set_tests_properties(hostile.not_files PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
foreach(case mesh_TERM mesh_INT mesh_KILL batch_TERM batch_KILL)
  add_test(NAME hostile.signals.${case}
           COMMAND ${SBRM_PYTHON3} ${PROJECT_SOURCE_DIR}/test/hostile/signals_test.py $<TARGET_FILE:sbrm>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/hostile_sig_${case} ${case})
  set_tests_properties(hostile.signals.${case} PROPERTIES LABELS hostile TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()
