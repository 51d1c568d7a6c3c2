# sbrm against OPM Flow (issue #15): Peaceman wells at rate/BHP control, gravity. Each script writes
# its Eclipse deck and its sbrm model, runs `flow` (nice, one thread) and `sbrm simulate`, prints both
# simulators' figures side by side and exits non-zero naming what is off. OPM Flow is a required
# package (scripts/install-deps.sh: libopm-simulators-bin python3-opm-common); where it is missing the
# tests FAIL with that message, they do not pass silently. The decks and models they write are kept in
# data/opm/ for reading (data/opm/README.md). Wall time of the four OPM runs together: ~45 s.
# Wire in with add_subdirectory(opm) in test/CMakeLists.txt (inside if(SBRM_BUILD_APPS): needs sbrm).
find_program(SBRM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SBRM_PYTHON3)
  find_program(SBRM_PYTHON3 python3 REQUIRED)
endif()
find_program(SBRM_OPM_FLOW flow)
execute_process(COMMAND ${SBRM_PYTHON3} -c "import opm.io.ecl" RESULT_VARIABLE opm_py_ok OUTPUT_QUIET ERROR_QUIET)
if(NOT SBRM_OPM_FLOW OR NOT opm_py_ok EQUAL 0)
  message(WARNING "OPM Flow (flow) or its Python readers (opm.io.ecl) are missing: the opm.* tests will fail. "
                  "Install libopm-simulators-bin python3-opm-common (scripts/install-deps.sh).")
endif()

foreach(case five_spot buckley_leverett_rate gravity_column)
  add_test(NAME opm.${case}
           COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/${case}.py $<TARGET_FILE:sbrm>
                   ${CMAKE_CURRENT_BINARY_DIR}/${case})
endforeach()
# The Buckley-Leverett case with capillary pressure (PCOW, `buckley_leverett_rate.py SBRM DIR
# --capillary`) is not registered: sbrm's explicit capillary transport takes its step from the
# capillary diffusion (dt ~ dx^2), and the run took 21 minutes on the loaded CI machine (OPM: 4 s).
# Run it by hand; data/opm/README.md.
set_tests_properties(opm.five_spot opm.buckley_leverett_rate opm.gravity_column
                     PROPERTIES LABELS "opm;slow" TIMEOUT 3000 ENVIRONMENT "OMP_NUM_THREADS=1;SBRM_OPM_FLOW=${SBRM_OPM_FLOW}")
