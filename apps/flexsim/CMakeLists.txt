find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)  # every verb's --format json, and the traces' sidecars
# One file per verb (verbs/<verb>.cpp registers its options: verb.hpp); what several share beside them.
# They are a library so that the Python module (python/) gives the same answers, JSON keys and
# files as the verbs: it calls them, not a copy of them.
add_library(flexsim_verbs STATIC
  verb.cpp
  run_checks.cpp
  run_report.cpp
  sidecar.cpp
  output_file.cpp
  signals.cpp
  verbs/run.cpp
  verbs/validate.cpp
  verbs/equilibrium.cpp
  verbs/modes.cpp
  verbs/spectrum.cpp
  verbs/reference.cpp
  verbs/compare.cpp
  verbs/sweep.cpp
  sweep/sweep_file.cpp
  sweep/task_result.cpp)
set_target_properties(flexsim_verbs PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(flexsim_verbs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flexsim_verbs PUBLIC flexarm::flexarm flexarm::config CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE flexarm_warnings)
add_executable(flexsim main.cpp)
target_link_libraries(flexsim PRIVATE flexsim_verbs flexarm_warnings)
# flexsim sweep run's MPI engine (mpirun -n N flexsim sweep run ...): Open MPI from Debian
# (libopenmpi-dev, openmpi-bin), a module the binary loads under mpirun only (the Python module
# has executors instead).
if(FLEXARM_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API from C++; not the removed C++ bindings
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)  # a module beside the binary, loaded under mpirun only (sweep/mpi_engine.hpp)
  add_library(flexsim_mpi MODULE sweep/mpi_engine.cpp)
  target_link_libraries(flexsim_mpi PRIVATE MPI::MPI_CXX flexarm::flexarm flexarm_warnings)
  target_include_directories(flexsim_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(flexsim_mpi PROPERTIES CXX_VISIBILITY_PRESET hidden PREFIX "")
  add_dependencies(flexsim flexsim_mpi)
  target_compile_definitions(flexsim PRIVATE FLEXARM_MPI_MODULE="$<TARGET_FILE:flexsim_mpi>")
  target_link_libraries(flexsim PRIVATE ${CMAKE_DL_LIBS})
elseif(FLEXARM_MPI)
  message(STATUS "flexarm: Open MPI not found: flexsim sweep runs on local processes only, its MPI test is skipped "
                 "(apt-get install libopenmpi-dev openmpi-bin)")
endif()
set(FLEXARM_MPIEXEC "${MPIEXEC_EXECUTABLE}" PARENT_SCOPE)
set(FLEXARM_HAVE_MPI ${MPI_CXX_FOUND} PARENT_SCOPE)
install(TARGETS flexsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
