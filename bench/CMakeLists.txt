# Convergence and cost tables (plain executables; run them by hand, see docs/validation.md).
add_executable(flexarm_convergence convergence.cpp)
target_link_libraries(flexarm_convergence PRIVATE flexarm::flexarm flexarm::config flexarm_warnings)
target_compile_definitions(flexarm_convergence PRIVATE FLEXARM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
