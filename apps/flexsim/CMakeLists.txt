find_package(CLI11 CONFIG REQUIRED)
add_executable(flexsim main.cpp analysis_verbs.cpp output_file.cpp signals.cpp)
target_link_libraries(flexsim PRIVATE flexarm::flexarm flexarm::config CLI11::CLI11 flexarm_warnings)
install(TARGETS flexsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
