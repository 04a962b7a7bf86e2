# Convergence versus element count (a plain executable writing CSV/JSON, plotted by
# plot_convergence.py; docs/accuracy.md) and per-call costs versus N (Google Benchmark).
# Reduced runs of both are ctest tests, so that they cannot rot.
add_executable(flexarm_convergence convergence.cpp)
target_link_libraries(flexarm_convergence PRIVATE flexarm::flexarm flexarm::config flexarm_warnings)
target_compile_definitions(flexarm_convergence PRIVATE FLEXARM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
if(FLEXARM_BUILD_TESTS)
  add_test(NAME bench_convergence_reduced
           COMMAND flexarm_convergence --max-n 8 --trace-max-n 8 --t-end 0.2 --reference-frequency 6000 --out ${CMAKE_CURRENT_BINARY_DIR}/convergence_reduced)
  set_tests_properties(bench_convergence_reduced PROPERTIES LABELS quick FIXTURES_SETUP convergence_reduced)
endif()

# The LTI closed loop as text matrices, for the side-by-side with scipy.signal.lsim
# (bench/whole_run.py).
add_executable(flexarm_lti_export lti_export.cpp)
target_link_libraries(flexarm_lti_export PRIVATE flexarm::flexarm flexarm::config flexarm_warnings)

find_package(benchmark 1.7 REQUIRED)
add_executable(flexarm_per_call per_call.bench.cpp)
target_link_libraries(flexarm_per_call PRIVATE flexarm::flexarm benchmark::benchmark flexarm_warnings)
if(FLEXARM_BUILD_TESTS)
  add_test(NAME bench_per_call_reduced
           COMMAND flexarm_per_call --benchmark_min_time=0.001
                   "--benchmark_filter=(Assembly|Residual|Jacobian)/(16|64)$|ExactRow/(8|16)$|MatrixExponential/8$|ModalBasis/64$")
  set_tests_properties(bench_per_call_reduced PROPERTIES LABELS quick)
endif()
# The whole-run comparison (bench/whole_run.py) in its reduced form, where its Python
# dependencies are installed (scripts/install-deps.sh installs them).
# Debian's interpreter first: the one python3-scipy installs into.
find_program(FLEXARM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(FLEXARM_PYTHON3 python3)
if(FLEXARM_BUILD_TESTS AND FLEXARM_BUILD_APPS AND FLEXARM_PYTHON3)
  execute_process(COMMAND ${FLEXARM_PYTHON3} -c "import numpy, scipy" RESULT_VARIABLE flexarm_no_scipy
                  OUTPUT_QUIET ERROR_QUIET)
  if(flexarm_no_scipy EQUAL 0)
    add_test(NAME bench_whole_run_quick
             COMMAND ${FLEXARM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/whole_run.py --quick --build ${PROJECT_BINARY_DIR}
                     --out ${CMAKE_CURRENT_BINARY_DIR}/whole_run_quick)
    set_tests_properties(bench_whole_run_quick PROPERTIES LABELS quick)
    add_test(NAME bench_convergence_plot_reduced
             COMMAND ${FLEXARM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/plot_convergence.py ${CMAKE_CURRENT_BINARY_DIR}/convergence_reduced)
    set_tests_properties(bench_convergence_plot_reduced PROPERTIES LABELS quick FIXTURES_REQUIRED convergence_reduced)
  else()
    message(WARNING "numpy/scipy not found for ${FLEXARM_PYTHON3}: bench_whole_run_quick is not registered")
  endif()
endif()
