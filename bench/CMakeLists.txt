# Benchmarks: plain executables that print tables (run time against error).
# They are built with the project but never run by ctest.
file(GLOB SWELLDEM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${SWELLDEM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE swelldem swelldem_warnings)
endforeach()
# dem_bench reads and writes its stored reference and results under the source tree's bench/.
if(TARGET dem_bench)
  target_compile_definitions(dem_bench PRIVATE SWELLDEM_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
