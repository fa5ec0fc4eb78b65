# The Python module `swelldem` (pybind11): build/python/swelldem is the package (PYTHONPATH=build/python),
# installed under ${SWELLDEM_PYTHON_INSTALL_DIR}. Its C++ is bindings only; see docs/python.md.
pybind11_add_module(swelldem_python MODULE
  src/core.cpp src/bind_fit.cpp src/bind_dem.cpp src/bind_workflows.cpp src/bind_infer.cpp)
set_target_properties(swelldem_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/swelldem)
target_link_libraries(swelldem_python PRIVATE swelldem swelldem_warnings)
target_compile_definitions(swelldem_python PRIVATE SWELLDEM_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  SWELLDEM_VERSION="${PROJECT_VERSION}")

# The package's Python files beside the extension (copied again whenever one changes).
file(GLOB SWELLDEM_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/swelldem/*.py)
foreach(f ${SWELLDEM_PY_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/swelldem/${name} COPYONLY)
endforeach()

install(TARGETS swelldem_python LIBRARY DESTINATION ${SWELLDEM_PYTHON_INSTALL_DIR}/swelldem)
install(FILES ${SWELLDEM_PY_FILES} DESTINATION ${SWELLDEM_PYTHON_INSTALL_DIR}/swelldem)

if(SWELLDEM_BUILD_TESTS)
  # pytest's own exit codes fail the test too: 5 (no tests collected) included.
  add_test(NAME python_module
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  # Its install test runs cmake --install of this build tree, as cli_install_test does: one at a time.
  set_tests_properties(python_module PROPERTIES LABELS unit RESOURCE_LOCK build_tree_install
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SWELLDEM_CLI=$<TARGET_FILE:swelldem_cli>;SWELLDEM_BUILD_DIR=${PROJECT_BINARY_DIR};SWELLDEM_CMAKE=${CMAKE_COMMAND}")
endif()
