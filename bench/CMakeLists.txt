# Benchmarks: plain executables that print tables (run time against error).
# They are built with the project but never run by ctest.
file(GLOB SWELLDEM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${SWELLDEM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE swelldem swelldem_warnings)
  target_compile_definitions(${name} PRIVATE SWELLDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# dem_bench, fit_bench and prediction_bench read and write its stored reference and results under the source tree's bench/.
foreach(target dem_bench fit_bench prediction_bench)
  if(TARGET ${target})
    target_compile_definitions(${target} PRIVATE SWELLDEM_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
endforeach()
