# The warnings flexarm's own code is compiled with: FLEXARM_WARNINGS for the libraries (as
# options, so that no target of them is exported) and the target flexarm_warnings for the rest.
set(FLEXARM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)
add_library(flexarm_warnings INTERFACE)
target_compile_options(flexarm_warnings INTERFACE ${FLEXARM_WARNINGS})
