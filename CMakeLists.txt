cmake_minimum_required(VERSION 3.21)
project(flexarm VERSION 0.1.0 LANGUAGES CXX)

option(FLEXARM_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(FLEXARM_BUILD_APPS "Build the flexsim CLI" ${PROJECT_IS_TOP_LEVEL})
option(FLEXARM_BUILD_BENCHMARKS "Build the convergence benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(FLEXARM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLEXARM_BUILD_FUZZER "Build the config-loader fuzzer (needs clang: libFuzzer)" OFF)
option(FLEXARM_PYTHON "Build the Python module flexarm where pybind11 is found" ${PROJECT_IS_TOP_LEVEL})
option(FLEXARM_MPI "Build flexsim sweep's MPI engine where Open MPI is found" ${PROJECT_IS_TOP_LEVEL})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(FLEXARM_SANITIZE OR FLEXARM_BUILD_FUZZER)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spectra 1.0 REQUIRED CONFIG)  # header-only, private: the lowest modes of large arms
include(cmake/flexarm_sundials.cmake)
include(cmake/flexarm_warnings.cmake)

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/flexarm/version.hpp @ONLY)

# flexarm::flexarm, the core: Eigen (public) and SUNDIALS (private). No YAML.
add_library(flexarm
  src/dae/mechanical_system.cpp
  src/dae/motion.cpp
  src/dae/closed_loop_dae.cpp
  src/dae/closed_loop_jacobian.cpp
  src/dae/consistent_state.cpp
  src/dae/contact_switch.cpp
  src/integrator/ida_integrator.cpp
  src/control/controller.cpp
  src/control/sampled_controller.cpp
  src/control/instrumented_law.cpp
  src/control/force_reference.cpp
  src/simulate.cpp
  src/stepping/ida_stepper.cpp
  src/stepping/exact_stepper.cpp
  src/trace/columns.cpp
  src/trace/linear_rows.cpp
  src/trace/csv_writer.cpp
  src/trace/csv_table.cpp
  src/trace/trace_difference.cpp
  src/trace/run_summary.cpp
  src/analysis/null_space.cpp
  src/analysis/statics.cpp
  src/analysis/modes.cpp
  src/analysis/dynamic_stiffness.cpp
  src/analysis/laplace_response.cpp
  src/analysis/lti_closed_loop.cpp
  src/analysis/linearize.cpp
  src/analysis/contact_loop.cpp
  src/analysis/crossing_search.cpp
  src/analysis/propagator.cpp
  src/analysis/closed_loop_modes.cpp
  src/analysis/closed_loop_spectrum.cpp
  src/analysis/sampled_spectrum.cpp
  src/analysis/reduction.cpp
  src/analysis/reference.cpp
  src/models/structural_damping.cpp
  src/models/modal_arm.cpp
  src/models/arm/continuum.cpp
  src/models/arm/discretization.cpp
  src/models/arm/model.cpp
  src/models/arm/natural_frequencies.cpp
  src/models/arm/numerical_range.cpp
  src/models/morita2002/discretization.cpp
  src/models/morita2002/closed_forms.cpp
  src/models/morita2002/exact_spectrum.cpp
  src/models/morita2002/lyapunov.cpp
  src/models/morita2002/model.cpp
  src/models/endo/discretization.cpp
  src/models/endo/closed_forms.cpp
  src/models/endo/exact_spectrum.cpp
  src/models/endo/model.cpp
  src/scenario_runner.cpp
  src/resource_estimate.cpp)
add_library(flexarm::flexarm ALIAS flexarm)
target_compile_features(flexarm PUBLIC cxx_std_17)
target_include_directories(flexarm PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(flexarm PROPERTIES EXPORT_NAME flexarm POSITION_INDEPENDENT_CODE ON)
target_link_libraries(flexarm PUBLIC Eigen3::Eigen PRIVATE ${FLEXARM_SUNDIALS_TARGETS})
# Spectra (headers) and the warnings are for compiling flexarm alone: as include directories and
# options, not links, so that neither reaches a consumer's link line, the build tree's export included.
target_include_directories(flexarm SYSTEM PRIVATE $<TARGET_PROPERTY:Spectra::Spectra,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(flexarm PRIVATE ${FLEXARM_WARNINGS})

# flexarm::config: strict YAML scenarios (yaml-cpp) and each model's config section.
find_package(yaml-cpp REQUIRED)
add_library(flexarm_config
  src/config/section.cpp
  src/config/load_scenario.cpp
  src/config/arm_keys.cpp
  src/models/morita2002/config.cpp
  src/models/endo/config.cpp
  src/models/arm/config.cpp)
add_library(flexarm::config ALIAS flexarm_config)
if(FLEXARM_BUILD_FUZZER)  # libFuzzer's coverage where the fuzzer's input goes: the config loader
  target_compile_options(flexarm_config PRIVATE -fsanitize=fuzzer-no-link)
endif()
set_target_properties(flexarm_config PROPERTIES EXPORT_NAME config POSITION_INDEPENDENT_CODE ON)
target_link_libraries(flexarm_config PUBLIC flexarm yaml-cpp)
target_compile_options(flexarm_config PRIVATE ${FLEXARM_WARNINGS})

# The CMake package, find_package(flexarm CONFIG [COMPONENTS config]): the core's targets in
# flexarmTargets.cmake, the config component's (and yaml-cpp) in flexarmConfigTargets.cmake, read
# only when the component is asked for. Installed (cmake --install) under lib/cmake/flexarm, and
# usable from this build tree as it is (flexarm_DIR=<build>, or the build folder in CMAKE_PREFIX_PATH).
install(TARGETS flexarm EXPORT flexarmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS flexarm_config EXPORT flexarmConfigTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/flexarm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/flexarm/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flexarm)
set(flexarm_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/flexarm)
foreach(export_set flexarmTargets flexarmConfigTargets)
  install(EXPORT ${export_set} NAMESPACE flexarm:: DESTINATION ${flexarm_package_dir})
  export(EXPORT ${export_set} NAMESPACE flexarm:: FILE ${PROJECT_BINARY_DIR}/${export_set}.cmake)
endforeach()
configure_package_config_file(cmake/flexarmConfig.cmake.in ${PROJECT_BINARY_DIR}/package/flexarmConfig.cmake
  INSTALL_DESTINATION ${flexarm_package_dir})
configure_package_config_file(cmake/flexarmConfig.cmake.in ${PROJECT_BINARY_DIR}/flexarmConfig.cmake
  INSTALL_DESTINATION ${PROJECT_BINARY_DIR} INSTALL_PREFIX ${PROJECT_BINARY_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/flexarmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/flexarmConfig.cmake ${PROJECT_BINARY_DIR}/flexarmConfigVersion.cmake
  DESTINATION ${flexarm_package_dir})

if(FLEXARM_BUILD_APPS)
  add_subdirectory(apps/flexsim)
endif()
if(FLEXARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The Python module needs the verbs (apps/flexsim) and pybind11 with Python's headers:
# python3-pybind11, pybind11-dev, python3-dev (scripts/install-deps.sh). Debian's python3 is
# preferred to one earlier on the PATH (pyenv, conda): Debian's NumPy and pytest are the tests'.
set(flexarm_python_module OFF)
if(FLEXARM_PYTHON AND FLEXARM_BUILD_APPS)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(Python_FOUND AND pybind11_FOUND)
    set(flexarm_python_module ON)
    add_subdirectory(python)
  else()
    message(STATUS "flexarm: pybind11 or Python's headers not found: the Python module is not built and its "
                   "tests are skipped (apt-get install python3-pybind11 pybind11-dev python3-dev python3-numpy)")
  endif()
endif()
if(FLEXARM_BUILD_TESTS AND NOT flexarm_python_module)
  add_test(NAME python COMMAND ${CMAKE_COMMAND} -E echo
                               "skipped: the Python module is not built (FLEXARM_PYTHON off, or pybind11 not found)")
  set_tests_properties(python PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
endif()
if(FLEXARM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(FLEXARM_BUILD_FUZZER)
  add_subdirectory(fuzz)
endif()
