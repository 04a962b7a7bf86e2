# The Python package flexarm: _flexarm (pybind11, linking the library and flexsim's verbs) and
# the pure-Python flexarm/__init__.py, laid out as a package in <build>/python, which
# PYTHONPATH=<build>/python puts on Python's path; installed into Debian's dist-packages.
pybind11_add_module(_flexarm MODULE NO_EXTRAS src/module.cpp src/python_law.cpp src/to_python.cpp)
target_link_libraries(_flexarm PRIVATE flexsim_verbs flexarm_warnings)
set(flexarm_python_package ${PROJECT_BINARY_DIR}/python/flexarm)
set_target_properties(_flexarm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${flexarm_python_package})
configure_file(flexarm/__init__.py ${flexarm_python_package}/__init__.py COPYONLY)

set(FLEXARM_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the package flexarm (relative to the prefix)")
install(TARGETS _flexarm LIBRARY DESTINATION ${FLEXARM_PYTHON_INSTALL_DIR}/flexarm)
install(FILES flexarm/__init__.py DESTINATION ${FLEXARM_PYTHON_INSTALL_DIR}/flexarm)

if(FLEXARM_BUILD_TESTS)
  # pytest (Debian's python3-pytest) on the module against the CLI beside it; skipped where
  # pytest is missing. Then the examples, each writing its plot.
  set(flexarm_python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "FLEXSIM=$<TARGET_FILE:flexsim>"
                         "FLEXARM_ROOT=${PROJECT_SOURCE_DIR}" "MPLBACKEND=Agg")
  foreach(suite verbs controller resources sweep)
    add_test(NAME python_${suite}
             COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_pytest.py
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${suite}.py)
    set_tests_properties(python_${suite} PROPERTIES ENVIRONMENT "${flexarm_python_env}" SKIP_RETURN_CODE 77)
  endforeach()
  set_tests_properties(python_verbs PROPERTIES COST 60)  # a minute: started early (tests/CMakeLists.txt)
  foreach(example pds_step pi_force_law root_locus)
    add_test(NAME python_example_${example}
             COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/${example}.py
                     -o ${CMAKE_CURRENT_BINARY_DIR}/${example}.png)
    set_tests_properties(python_example_${example} PROPERTIES ENVIRONMENT "${flexarm_python_env}")
  endforeach()
endif()
