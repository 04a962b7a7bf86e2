# Convergence tables (a plain executable; docs/validation.md) and per-call costs versus N
# (Google Benchmark). A reduced run of the latter is a ctest test, so that it cannot rot.
add_executable(flexarm_convergence convergence.cpp)
target_link_libraries(flexarm_convergence PRIVATE flexarm::flexarm flexarm::config flexarm_warnings)
target_compile_definitions(flexarm_convergence PRIVATE FLEXARM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

find_package(benchmark 1.7 REQUIRED)
add_executable(flexarm_per_call per_call.bench.cpp)
target_link_libraries(flexarm_per_call PRIVATE flexarm::flexarm benchmark::benchmark flexarm_warnings)
if(FLEXARM_BUILD_TESTS)
  add_test(NAME bench_per_call_reduced
           COMMAND flexarm_per_call --benchmark_min_time=0.001
                   "--benchmark_filter=(Assembly|Residual|Jacobian)/(16|64)$|ExactRow/(8|16)$|MatrixExponential/8$|ModalBasis/8$")
  set_tests_properties(bench_per_call_reduced PROPERTIES LABELS quick)
endif()
