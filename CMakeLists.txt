cmake_minimum_required(VERSION 3.25)
project(swelldem VERSION 0.3.0 LANGUAGES CXX)

# swelldem: fit the stiffness law of swelling-softening particles (eq. 2) and
# predict oedometer curves with an embedded 2D DEM. All logic lives in the
# `swelldem` library; `apps/` holds the thin command line, `tests/` GoogleTest.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SWELLDEM_WERROR "Treat compiler warnings as errors" OFF)
option(SWELLDEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SWELLDEM_BUILD_BENCH "Build the benchmarks in bench/" ON)
# Ensembles, sweeps and packings spread over MPI ranks (mpirun -np P swelldem ...); Open MPI.
option(SWELLDEM_MPI "Distribute independent runs over MPI ranks" OFF)
# Fuzzing (not in CI): configure a separate build with clang++, e.g.
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DSWELLDEM_FUZZ=ON
# The whole library is then built with AddressSanitizer and UndefinedBehavior-
# Sanitizer and libFuzzer coverage; scripts/fuzz.sh builds and runs the targets.
option(SWELLDEM_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
# The Python module (python/, pybind11), built when pybind11 is found; -DSWELLDEM_PYTHON=OFF leaves it out.
option(SWELLDEM_PYTHON "Build the Python module when pybind11 is found" ON)
# Batches of units (scripts/build.sh turns this on): the library's and the command line's units are
# compiled several to a batch, so the heavy headers they share (CLI11, which every command's unit
# includes and which emits its validators in each, nlohmann/json, Eigen, Ceres) are read and their
# code generated once a batch instead of once a unit: a build from scratch takes about half the
# CPU time. OFF compiles each unit by itself: quicker to rebuild after editing one file, and a unit
# that misses an include fails to compile instead of borrowing one from its batch.
option(SWELLDEM_UNITY_BUILD "Compile the library and the command line in batches of units" OFF)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Math (Student t quantile)
find_package(date REQUIRED)  # header-only: the calendar of clock stamps (libhowardhinnant-date-dev)
find_path(FCCP_INCLUDE_DIR libfccp/csv.h REQUIRED)
if(SWELLDEM_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
set(SWELLDEM_BUILD_PYTHON OFF)
if(SWELLDEM_PYTHON)
  # Debian's python3 (the one python3-pybind11 and python3-numpy are for), not a python3 earlier on PATH.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    set(SWELLDEM_BUILD_PYTHON ON)
  else()
    message(STATUS "pybind11 not found: the Python module is not built (scripts/setup.sh installs it)")
  endif()
endif()

add_library(swelldem_warnings INTERFACE)
target_compile_options(swelldem_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${SWELLDEM_WERROR}>:-Werror>)

# Library sources: every .cpp under src/ (one unit per header in include/).
# The distribution layer has two implementations; exactly one is built.
file(GLOB_RECURSE SWELLDEM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
if(SWELLDEM_MPI)
  list(FILTER SWELLDEM_SOURCES EXCLUDE REGEX "/distribute_serial\\.cpp$")
else()
  list(FILTER SWELLDEM_SOURCES EXCLUDE REGEX "/distribute_mpi\\.cpp$")
endif()
add_library(swelldem STATIC ${SWELLDEM_SOURCES})
# The Python module is a shared object that links the library in.
set_target_properties(swelldem PROPERTIES POSITION_INDEPENDENT_CODE ${SWELLDEM_BUILD_PYTHON})
# The DEM engine's hot loops vectorise only if sqrt need not set errno and a select may evaluate
# both sides (no FP trap is enabled anyway): neither option changes a computed value. They are
# compiled for several instruction sets (engine.cpp, with the 3D loops of engine_3d.hpp); no contraction into FMA keeps the bits the
# same in each.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/dem/engine.cpp ${PROJECT_SOURCE_DIR}/src/dem/engine_setup.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
if(SWELLDEM_UNITY_BUILD)
  # The DEM engine is compiled unit by unit either way: its hot loops stay the same object code.
  set_target_properties(swelldem PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  file(GLOB_RECURSE SWELLDEM_DEM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/dem/*.cpp)
  set_source_files_properties(${SWELLDEM_DEM_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
target_include_directories(swelldem PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(swelldem SYSTEM PRIVATE ${FCCP_INCLUDE_DIR})
target_link_libraries(swelldem
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
  PRIVATE Ceres::ceres tomlplusplus::tomlplusplus OpenSSL::Crypto Boost::headers date::date swelldem_warnings)
if(SWELLDEM_MPI)
  # The C interface only: the deprecated C++ bindings are left out (they also warn).
  target_link_libraries(swelldem PRIVATE MPI::MPI_CXX)
  target_compile_definitions(swelldem PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
if(SWELLDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SWELLDEM_FUZZ=ON needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(SWELLDEM_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_compile_options(swelldem PRIVATE -fsanitize=fuzzer-no-link ${SWELLDEM_SANITIZE} -g)
  target_link_options(swelldem PUBLIC ${SWELLDEM_SANITIZE})
  # Debian ships toml++ as a shared library, which the sanitizers and the
  # fuzzer's coverage would not see: the scene reader gets it header-only.
  # toml++ 3.3 reaches __builtin_unreachable for some non-ASCII characters (a
  # bug of that version, fixed upstream since); that one check is off here so
  # that fuzzing goes on past it.
  set_source_files_properties(src/dem/scene.cpp PROPERTIES COMPILE_OPTIONS
    "-UTOML_HEADER_ONLY;-DTOML_HEADER_ONLY=1;-UTOML_SHARED_LIB;-DTOML_SHARED_LIB=0;-fno-sanitize=unreachable")
endif()

file(GLOB SWELLDEM_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
add_executable(swelldem_cli ${SWELLDEM_APP_SOURCES})
set_target_properties(swelldem_cli PROPERTIES OUTPUT_NAME swelldem)
if(SWELLDEM_UNITY_BUILD)
  set_target_properties(swelldem_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 10)
endif()
target_link_libraries(swelldem_cli PRIVATE swelldem CLI11::CLI11 swelldem_warnings)
# The data the program ships (the defaults of its commands): the source tree's data/.
target_compile_definitions(swelldem_cli PRIVATE SWELLDEM_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  SWELLDEM_VERSION="${PROJECT_VERSION}")

# cmake --install build --prefix P: P/bin/swelldem, its shipped data and docs under P/share/swelldem
# (the program finds them from its own path); cpack -G DEB makes a Debian package of the same.
include(GNUInstallDirs)
install(TARGETS swelldem_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/swelldem/data)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/swelldem/docs)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/swelldem)
# Where Debian's python3 looks for packages of the prefix /usr (for another prefix P, add
# P/lib/python3/dist-packages to PYTHONPATH).
set(SWELLDEM_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "Python package folder, relative to the prefix")
set(CPACK_PACKAGE_NAME swelldem)
set(CPACK_PACKAGE_CONTACT "swelldem developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Calibration and DEM prediction for granular materials whose particles swell and soften")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # the Debian packages of the libraries it links (dpkg-shlibdeps)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gnuplot-nox")  # the figures
set(CPACK_DEBIAN_PACKAGE_SECTION science)
if(SWELLDEM_BUILD_PYTHON)  # the module is for this python3's ABI and returns numpy arrays
  math(EXPR SWELLDEM_PYTHON_NEXT_MINOR "${Python_VERSION_MINOR} + 1")
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", python3-numpy, python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), "
         "python3 (<< ${Python_VERSION_MAJOR}.${SWELLDEM_PYTHON_NEXT_MINOR})")
endif()
include(CPack)

if(SWELLDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SWELLDEM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(SWELLDEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SWELLDEM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
