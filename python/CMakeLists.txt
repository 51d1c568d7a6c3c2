# The Python module `import sbrm` (pybind11 over the stage functions of apps/stages, not the command line; one bind_<area>.cpp per area).
# The package is assembled in the build tree, build/python/sbrm/ (_sbrm*.so, __init__.py, the stubs),
# so that `PYTHONPATH=build/python python3 -c "import sbrm"` works without installing; `cmake --install`
# puts it into SBRM_PYTHON_INSTALL_DIR (default: Debian's site folder for /usr/local).
# NO_EXTRAS: no link-time optimisation (minutes of linking on two cores, for nothing measurable here).
pybind11_add_module(sbrm_python MODULE NO_EXTRAS module.cpp bind_model.cpp bind_surfaces.cpp bind_mesh.cpp bind_simulation.cpp)
set_target_properties(sbrm_python PROPERTIES OUTPUT_NAME _sbrm LIBRARY_OUTPUT_DIRECTORY
                                                              ${CMAKE_CURRENT_BINARY_DIR}/sbrm)
target_link_libraries(sbrm_python PRIVATE sbrm::report yaml-cpp sbrm_warnings)
target_compile_definitions(sbrm_python PRIVATE SBRM_VERSION="${PROJECT_VERSION}")

set(sbrm_python_files sbrm/__init__.py sbrm/__init__.pyi sbrm/py.typed)
foreach(f IN LISTS sbrm_python_files)
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/${f} COPYONLY)
endforeach()

set(SBRM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the sbrm package (relative to CMAKE_INSTALL_PREFIX, or absolute)")
install(TARGETS sbrm_python LIBRARY DESTINATION ${SBRM_PYTHON_INSTALL_DIR}/sbrm)
install(FILES ${sbrm_python_files} DESTINATION ${SBRM_PYTHON_INSTALL_DIR}/sbrm)
