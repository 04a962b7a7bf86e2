find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)  # every verb's --format json, and the traces' sidecars
# One file per verb (verbs/<verb>.cpp registers its options: verb.hpp); what several share beside them.
add_executable(flexsim
  main.cpp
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
  verbs/compare.cpp)
target_link_libraries(flexsim PRIVATE flexarm::flexarm flexarm::config CLI11::CLI11 nlohmann_json::nlohmann_json
                      flexarm_warnings)
install(TARGETS flexsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
