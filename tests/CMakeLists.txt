find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Unit tests mirror the headers they test (tests/<folder>/<header>.test.cpp); the capability
# tests of several headers together (reference, simulate, accuracy, exact) sit at the top.
add_executable(flexarm_tests
  main.cpp
  fe/hermite_beam.test.cpp
  fe/torsion_bar.test.cpp
  fe/element_contract.test.cpp
  fe/timoshenko_beam.test.cpp
  dae/closed_loop_dae.test.cpp
  dae/allocation.test.cpp
  dae/motion.test.cpp
  integrator/ida_integrator.test.cpp
  control/controller.test.cpp
  trace/run_summary.test.cpp
  trace/csv_writer.test.cpp
  trace/linear_rows.test.cpp
  analysis/lti_closed_loop.test.cpp
  analysis/propagator.test.cpp
  analysis/modes.test.cpp
  analysis/dynamic_stiffness.test.cpp
  analysis/laplace_response.test.cpp
  models/morita2002/discretization.test.cpp
  models/morita2002/closed_forms.test.cpp
  models/morita2002/exact_spectrum.test.cpp
  models/morita2002/model.test.cpp
  models/endo/model.test.cpp
  models/endo/exact_spectrum.test.cpp
  models/endo/discretization.test.cpp
  models/arm/arm.test.cpp
  models/arm/continuum.test.cpp
  models/arm/cross_section.test.cpp
  models/arm/natural_frequencies.test.cpp
  models/slider_contact.test.cpp
  reference.test.cpp
  simulate.test.cpp
  contact.test.cpp
  sampled.test.cpp
  accuracy.test.cpp
  exact.test.cpp
  config/load_scenario.test.cpp
  config/section.test.cpp)
target_link_libraries(flexarm_tests PRIVATE flexarm::flexarm flexarm::config Catch2::Catch2 flexarm_warnings)
if(FLEXARM_SANITIZE)  # Catch2's own main is not what the sanitizers are for (a minute to build)
  set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all")
endif()
if(NOT FLEXARM_SANITIZE)  # the sanitizers interpose malloc themselves
  target_sources(flexarm_tests PRIVATE support/counting_malloc.cpp)
  target_compile_definitions(flexarm_tests PRIVATE FLEXARM_COUNTING_MALLOC)
endif()
target_compile_definitions(flexarm_tests PRIVATE
  FLEXARM_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  FLEXARM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# Label "quick": everything but the minute-long runs (tagged [long] in Catch), so that
# `ctest -L quick` is a fast subset; plain `ctest` (the README's test command) runs all.
catch_discover_tests(flexarm_tests TEST_SPEC "~[long]" PROPERTIES LABELS quick)
# COST: a fresh machine has no timings of earlier runs, and ctest starts the dearest tests first
# by it; without it a minute-long test started last would run alone at the end (a CI run).
catch_discover_tests(flexarm_tests TEST_SPEC "[long]" PROPERTIES LABELS long COST 150)

if(FLEXARM_BUILD_APPS)
  # The CLI's scripted checks (tests/cli/<name>.sh FLEXSIM ROOT), each a quick test:
  #   flexsim_cli      every verb end to end against the shipped configs
  #   data_safety      outputs, interruption, the time grid, strict YAML, limits, messages
  #   summary_checks   the run summary (linear range, JSON, readable numbers), the numerics' limits
  #   output_safety    descriptor outputs as streams, partials never replaced, every signal, names
  #   refuse_early     estimates from the config alone refuse before the work; notes; --set blame
  #   modes_checks     flexsim modes: like with like, round-off, sizes and rows before the work
  #   numeric_range    inputs beyond double precision's range refused by key; the instrument
  #                    never moves the arm
  #   exact_verifier   the exact verifier's refusals: up front, naming the option or config line
  #   provenance       the sidecar <trace>.json beside every trace, flexsim compare, the verbs' JSON
  #   contact_checks   a contact that opens: its columns, events file and summary, chattering, refusals
  #   sweep_checks     flexsim sweep: the plan, single runs' metrics, processes and shards alike, resume
  foreach(script flexsim_cli data_safety summary_checks output_safety refuse_early modes_checks numeric_range
                 exact_verifier provenance contact_checks sweep_checks)
    add_test(NAME ${script} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script}.sh
                                    $<TARGET_FILE:flexsim> ${PROJECT_SOURCE_DIR})
    set_tests_properties(${script} PROPERTIES LABELS quick)
  endforeach()
  set_tests_properties(output_safety provenance flexsim_cli exact_verifier PROPERTIES COST 50)
  # flexsim sweep run under mpirun, where flexsim was built with Open MPI (FLEXARM_MPI).
  if(FLEXARM_HAVE_MPI AND FLEXARM_MPIEXEC)
    add_test(NAME sweep_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_mpi.sh $<TARGET_FILE:flexsim>
                                    ${PROJECT_SOURCE_DIR} ${FLEXARM_MPIEXEC})
    set_tests_properties(sweep_mpi PROPERTIES LABELS quick)
  else()
    add_test(NAME sweep_mpi COMMAND ${CMAKE_COMMAND} -E echo
                                    "skipped: flexsim is built without Open MPI (FLEXARM_MPI off, or libopenmpi-dev missing)")
    set_tests_properties(sweep_mpi PROPERTIES LABELS quick SKIP_REGULAR_EXPRESSION "skipped")
  endif()
  # The schema-driven property test (tests/property; Debian's python3-hypothesis,
  # hence /usr/bin/python3). Quick: the probe's fast reproducers and a seeded sample of drawn
  # configs within about a minute; long: the slow reproducers (the continuum verbs, big models).
  # Exit 77 (skipped, with a message) where hypothesis is missing.
  find_program(FLEXARM_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(FLEXARM_SYSTEM_PYTHON3)
    set(property_test ${FLEXARM_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/property/flexsim_properties.py
                      $<TARGET_FILE:flexsim>)
    if(FLEXARM_SANITIZE)  # no address-space limit under ASan, longer times
      list(APPEND property_test --sanitized)
    endif()
    add_test(NAME flexsim_properties COMMAND ${property_test} --quick)
    set_tests_properties(flexsim_properties PROPERTIES LABELS quick SKIP_RETURN_CODE 77 TIMEOUT 900 COST 100)
    add_test(NAME flexsim_properties_slow COMMAND ${property_test} --regressions slow --properties none)
    set_tests_properties(flexsim_properties_slow PROPERTIES LABELS long SKIP_RETURN_CODE 77 TIMEOUT 1800 COST 80)
    # scripts/plot_trace.py on every kind of trace (Debian's python3-matplotlib; 77: skipped).
    add_test(NAME plot_trace COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/plot_trace.sh $<TARGET_FILE:flexsim>
                                     ${PROJECT_SOURCE_DIR} ${FLEXARM_SYSTEM_PYTHON3})
    set_tests_properties(plot_trace PROPERTIES LABELS quick SKIP_RETURN_CODE 77)
  endif()
endif()

# flexarm's CMake package works from another project (configure, build, run tests/package):
#   package_config            COMPONENTS config, installed (cmake --install into a fresh prefix)
#   package_core              no component, installed, yaml-cpp unfindable: the core needs none
#   package_core_build_tree   no component, flexarm_DIR the build tree itself, nothing installed
#   package_unknown_component COMPONENTS no_such_component fails to configure, naming it
# Not in a sanitizer build: the consumer would need the sanitizer runtimes too.
if(NOT FLEXARM_SANITIZE)
  foreach(check "package_config install config" "package_core install core"
                "package_core_build_tree build-tree core" "package_unknown_component build-tree unknown")
    separate_arguments(check)
    list(POP_FRONT check name)
    add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh
                                  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${check})
    set_tests_properties(${name} PROPERTIES LABELS quick)
  endforeach()
endif()

# The custom-controller example (a user's own controller through the library API).
add_subdirectory(${PROJECT_SOURCE_DIR}/examples ${PROJECT_BINARY_DIR}/examples)
add_test(NAME example_custom_controller
         COMMAND bash -c "cd \"$1\" && \"$2\" example.csv && head -1 example.csv | grep -q contact_force_filtered && test $(wc -l < example.csv) -eq 2002"
                 _ ${CMAKE_CURRENT_BINARY_DIR} $<TARGET_FILE:custom_controller>)
set_tests_properties(example_custom_controller PROPERTIES LABELS quick)

# Each public header compiles on its own.
get_target_property(eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_test(NAME headers_compile_alone COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/headers/compile_alone.sh
                                            ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} "${eigen_include}")
set_tests_properties(headers_compile_alone PROPERTIES LABELS long COST 90)
