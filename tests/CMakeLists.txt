# One GoogleTest executable per test file, named after what it tests: a unit of the library
# (tests/model1d_test.cpp tests include/swelldem/model1d.hpp; GoogleTest suites named after the
# unit; a unit's file may also run the command that fronts it, e.g. calibrate_test), or a command
# run as a user would through the built binary (tests/cli_<command>_test.cpp, suites Cli<Command>;
# cli_output_test.cpp and cli_exit_codes_test.cpp cover every command).
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB SWELLDEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# Tests named *_mpi_test run the program under mpirun: MPI build only, label `mpi`. They compare
# with the build without MPI when SWELLDEM_SERIAL_CLI names its swelldem binary.
if(NOT SWELLDEM_MPI)
  list(FILTER SWELLDEM_TEST_SOURCES EXCLUDE REGEX "_mpi_test\\.cpp$")
endif()
set(SWELLDEM_SERIAL_CLI "" CACHE FILEPATH "swelldem built without MPI, for the MPI tests to compare with")
foreach(src ${SWELLDEM_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE swelldem GTest::gtest GTest::gtest_main swelldem_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SWELLDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SWELLDEM_BUILD_DIR="${PROJECT_BINARY_DIR}"
    SWELLDEM_CLI="$<TARGET_FILE:swelldem_cli>"
    SWELLDEM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  add_dependencies(${name} swelldem_cli)
  # Tests whose name contains "stress_full" carry the label `stress_full` (run by hand, not in CI),
  # other tests whose name contains "stress" the label `stress`, the rest `unit`.
  if(name MATCHES "_mpi_test$")
    target_compile_definitions(${name} PRIVATE
      SWELLDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}" SWELLDEM_SERIAL_CLI="${SWELLDEM_SERIAL_CLI}")
    gtest_discover_tests(${name} PROPERTIES LABELS mpi RUN_SERIAL ON DISCOVERY_TIMEOUT 60)
  elseif(name MATCHES "stress_full")
    gtest_discover_tests(${name} PROPERTIES LABELS stress_full DISCOVERY_TIMEOUT 60 TIMEOUT 1800)
  elseif(name MATCHES "stress")
    gtest_discover_tests(${name} PROPERTIES LABELS stress DISCOVERY_TIMEOUT 60)
  else()
    # cmake --install of this build tree writes its install_manifest.txt: one such test at a time
    # (python_module's install test holds the same lock).
    set(lock)
    if(name STREQUAL "cli_install_test")
      set(lock RESOURCE_LOCK build_tree_install)
    endif()
    gtest_discover_tests(${name} PROPERTIES LABELS unit ${lock} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The tests of VTK output read the files back with an XML parser of their own (tests/support/vtk_xml.hpp).
find_package(LibXml2 REQUIRED)
foreach(name vtk_scene_test cli_simulate_test)
  target_link_libraries(${name} PRIVATE LibXml2::LibXml2)
endforeach()
