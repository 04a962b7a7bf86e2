# libFuzzer target for the config loader (FLEXARM_BUILD_FUZZER=ON, clang only; the whole
# build then carries ASan + UBSan, and flexarm::config libFuzzer's coverage, so that the same
# tree runs the tests under the sanitizers: scripts/test-sanitizers.sh). scripts/fuzz.sh runs it.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FLEXARM_BUILD_FUZZER needs clang's libFuzzer: configure with CXX=clang++")
endif()
add_executable(fuzz_load_scenario fuzz_load_scenario.cpp)
target_link_libraries(fuzz_load_scenario PRIVATE flexarm::config)
target_link_options(fuzz_load_scenario PRIVATE -fsanitize=fuzzer)
