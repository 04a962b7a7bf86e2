find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_executable(flexarm_tests
  main.cpp
  fe/hermite_beam.test.cpp
  fe/torsion_bar.test.cpp
  assembly/morita_arm.test.cpp
  analysis/statics.test.cpp
  analysis/spectrum.test.cpp
  analysis/linear_closed_loop.test.cpp
  dae/closed_loop_dae.test.cpp
  simulate.test.cpp
  accuracy.test.cpp
  config/load_scenario.test.cpp)
target_link_libraries(flexarm_tests PRIVATE flexarm::flexarm Catch2::Catch2 flexarm_warnings)
target_compile_definitions(flexarm_tests PRIVATE
  FLEXARM_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  FLEXARM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
catch_discover_tests(flexarm_tests)

if(FLEXARM_BUILD_APPS)
  add_test(NAME flexsim_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/flexsim_cli.sh
                                    $<TARGET_FILE:flexsim> ${PROJECT_SOURCE_DIR})
endif()

# The installed package works from another project (configure, build, run a consumer).
# Not in a sanitizer build: the consumer would need the sanitizer runtimes too.
if(NOT FLEXARM_SANITIZE)
  add_test(NAME package_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh
                                         ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endif()

# The custom-controller example (a user's own controller through the library API).
add_subdirectory(${PROJECT_SOURCE_DIR}/examples ${PROJECT_BINARY_DIR}/examples)
add_test(NAME example_custom_controller
         COMMAND bash -c "cd \"$1\" && \"$2\" example.csv && head -1 example.csv | grep -q contact_force_filtered && test $(wc -l < example.csv) -eq 2002"
                 _ ${CMAKE_CURRENT_BINARY_DIR} $<TARGET_FILE:custom_controller>)

# Each public header compiles on its own.
add_test(NAME headers_compile_alone COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/headers/compile_alone.sh
                                            ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
