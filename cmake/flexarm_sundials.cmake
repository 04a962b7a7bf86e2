# SUNDIALS 6.x exports only suffixed targets (SUNDIALS::ida_shared, ...).
find_package(SUNDIALS 6 REQUIRED CONFIG)
set(FLEXARM_SUNDIALS_TARGETS
  SUNDIALS::ida_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixsparse_shared
  SUNDIALS::sunlinsolklu_shared)
