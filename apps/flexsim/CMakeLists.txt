find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)  # the run summary as JSON (flexsim run --format json)
add_executable(flexsim main.cpp analysis_verbs.cpp output_file.cpp signals.cpp)
target_link_libraries(flexsim PRIVATE flexarm::flexarm flexarm::config CLI11::CLI11 nlohmann_json::nlohmann_json
                      flexarm_warnings)
install(TARGETS flexsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
