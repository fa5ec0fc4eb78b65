# libFuzzer targets, one per reader of user files and one for the conversion of every number
# (SWELLDEM_FUZZ=ON, clang only).
# The library itself is instrumented by the top-level CMakeLists.txt; these
# link libFuzzer's main. Run them with scripts/fuzz.sh.
foreach(name compression_csv measured_csv scene_toml packing_json number)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE swelldem)
  target_compile_definitions(fuzz_${name} PRIVATE SWELLDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${SWELLDEM_SANITIZE} -g)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# The packing target's seed is prepared at fuzzing time (scripts/fuzz.sh).
add_executable(packing_seed packing_seed.cpp)
target_link_libraries(packing_seed PRIVATE swelldem)
