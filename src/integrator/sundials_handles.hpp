#pragma once
/// @file RAII owners of SUNDIALS handles (private to src/, never installed).
#include <memory>
#include <type_traits>

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace flexarm::integrator::detail {

struct ContextFree {
  void operator()(SUNContext c) const noexcept { SUNContext_Free(&c); }
};
struct IdaMemFree {
  void operator()(void* mem) const noexcept { IDAFree(&mem); }
};
struct NVectorFree {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct MatrixFree {
  void operator()(SUNMatrix a) const noexcept { SUNMatDestroy(a); }
};
struct LinSolFree {
  void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};

using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextFree>;
using IdaMemPtr = std::unique_ptr<void, IdaMemFree>;
using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorFree>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixFree>;
using LinSolPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinSolFree>;

}  // namespace flexarm::integrator::detail
