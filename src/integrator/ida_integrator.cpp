#include "flexarm/integrator/ida_integrator.hpp"

#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <string>
#include <utility>

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "flexarm/error.hpp"
#include "sundials_handles.hpp"

namespace flexarm::integrator {

using namespace detail;

namespace {

std::string flag_name(int flag)
{
  std::unique_ptr<char, decltype(&std::free)> name(IDAGetReturnFlagName(flag), &std::free);
  return name ? std::string(name.get()) : std::to_string(flag);
}

Eigen::Map<const Eigen::VectorXd> view(N_Vector v)
{
  return {N_VGetArrayPointer(v), static_cast<Eigen::Index>(N_VGetLength(v))};
}

}  // namespace

struct IdaIntegrator::Impl {
  // Declaration order is creation order; destruction runs in reverse (IDA before context).
  ContextPtr ctx;
  Eigen::VectorXd y, yp;  // storage wrapped by the N_Vectors below
  NVectorPtr ny, nyp, nid, natol;
  Eigen::VectorXd y_out, yp_out;  // the state at the last output time (interpolated)
  double t_stop = std::numeric_limits<double>::infinity();
  double rtol = 0.0;
  long max_steps = 0;
  MatrixPtr jac;
  LinSolPtr linsol;
  IdaMemPtr mem;
  const dae::ResidualProblem* problem = nullptr;
  double t = 0.0;
  std::string last_message;
  std::exception_ptr pending;
  IdaStats before_restart;  // IDAReInit zeroes IDA's counters; runs report the totals
  // The event function is known to be >= 0 up to t_checked (phi_checked there), if checked.
  bool checked = false;
  double t_checked = 0.0, phi_checked = 0.0;
  Eigen::VectorXd y_event, yp_event;  // the interpolant where the event function is checked

  IdaStats counters() const
  {
    void* m = mem.get();
    IdaStats st;
    IDAGetNumSteps(m, &st.steps);
    IDAGetNumResEvals(m, &st.residual_evaluations);
    IDAGetNumJacEvals(m, &st.jacobian_evaluations);
    IDAGetNumNonlinSolvIters(m, &st.nonlinear_iterations);
    IDAGetNumErrTestFails(m, &st.error_test_failures);
    IDAGetNumNonlinSolvConvFails(m, &st.convergence_failures);
    IDAGetLastOrder(m, &st.last_order);
    sunrealtype h = 0;
    IDAGetLastStep(m, &h);
    st.last_step = h;
    st.steps += before_restart.steps;
    st.residual_evaluations += before_restart.residual_evaluations;
    st.jacobian_evaluations += before_restart.jacobian_evaluations;
    st.nonlinear_iterations += before_restart.nonlinear_iterations;
    st.error_test_failures += before_restart.error_test_failures;
    st.convergence_failures += before_restart.convergence_failures;
    return st;
  }

  void check(int flag, const char* call) const
  {
    if (flag < 0) {
      std::string what = std::string(call) + " failed at t = " + readable(t) + " s: " + flag_name(flag);
      if (!last_message.empty()) what += " (" + last_message + ")";
      throw SolverError(t, what);
    }
  }

  static int residual_cb(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* user) noexcept
  {
    auto& self = *static_cast<Impl*>(user);
    try {
      Eigen::Map<Eigen::VectorXd> out(N_VGetArrayPointer(r), N_VGetLength(r));
      self.problem->residual(t, view(y), view(yp), out);
      return out.allFinite() ? 0 : 1;  // a non-finite residual: let IDA retry a smaller step
    } catch (...) {
      self.pending = std::current_exception();
      return -1;
    }
  }

  static int jacobian_cb(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector /*r*/, SUNMatrix J,
                         void* user, N_Vector, N_Vector, N_Vector) noexcept
  {
    auto& self = *static_cast<Impl*>(user);
    try {
      // IDA zeroes J (pattern included) before each call. The pattern written back is always
      // the same, so KLU keeps its first symbolic analysis and only refactors numerically.
      self.copy_pattern(J);
      self.problem->jacobian_values(t, cj, view(y), view(yp), SM_DATA_S(J));
      return 0;
    } catch (...) {
      self.pending = std::current_exception();
      return -1;
    }
  }

  static void error_cb(int /*code*/, const char* /*module*/, const char* function, char* msg, void* user) noexcept
  {
    auto& self = *static_cast<Impl*>(user);
    self.last_message = std::string(function) + ": " + msg;
  }

  /// IDA's first step is 0.5/‖ẏ‖, the weighted RMS norm over the differential components;
  /// when that norm overflows, the step is 0 and IDA answers "tstop … is behind current t"
  /// (IDA_ILL_INPUT). Throws what that means instead, if it is what happened.
  void explain_first_step() const
  {
    long steps = 0;
    IDAGetNumSteps(mem.get(), &steps);
    if (steps != 0) return;
    const Eigen::VectorXd id = problem->differential_ids();
    const Eigen::Map<const Eigen::VectorXd> atol(N_VGetArrayPointer(natol.get()), N_VGetLength(natol.get()));
    double sum = 0.0, worst = 0.0;
    Eigen::Index at = 0;
    for (Eigen::Index i = 0; i < id.size(); ++i) {
      if (id[i] == 0.0) continue;
      const double w = std::abs(yp_out[i]) / (rtol * std::abs(y_out[i]) + atol[i]);
      sum += w * w;
      if (!(w <= worst)) {
        worst = w;
        at = i;
      }
    }
    if (!std::isinf(sum)) return;
    throw SolverError(t, "IDA cannot take a first step: the rates it starts from are too large "
                         "for double precision (|dy/dt| / (rtol |y| + atol) overflows; the largest is that of " +
                             problem->component_name(at) + ", |dy/dt| = " + readable(std::abs(yp_out[at]), 3) +
                             "): an input is far out of the range the model can be integrated in");
  }

  /// The interpolated state at t within the last step, into (yi, ypi).
  void interpolate(double t_at, Eigen::VectorXd& yi, Eigen::VectorXd& ypi) const
  {
    yi.resize(y.size());
    ypi.resize(y.size());
    N_Vector out = N_VMake_Serial(sunindextype(yi.size()), yi.data(), ctx.get());
    N_Vector out_p = N_VMake_Serial(sunindextype(ypi.size()), ypi.data(), ctx.get());
    const NVectorPtr hold(out), hold_p(out_p);
    check(IDAGetDky(mem.get(), t_at, 0, out), "IDAGetDky");
    check(IDAGetDky(mem.get(), t_at, 1, out_p), "IDAGetDky");
  }

  /// Checks the event function on (t_checked, b], b within the last step (at its end `at_end`:
  /// the step's own solution). Returns the event's time, the state there in y_out/yp_out, or
  /// NaN (then t_checked = b).
  double check_event(double b, bool at_end, const IdaIntegrator::EventFunction& event)
  {
    // At a step's end the step's own solution; inside it the interpolant, into scratch sized
    // once (this runs at every internal step).
    if (!at_end) interpolate(b, y_event, yp_event);
    const double phi_b = at_end ? event(b, y, yp) : event(b, y_event, yp_event);
    if (!(phi_b < 0.0) || !(phi_checked >= 0.0)) {
      t_checked = b;
      phi_checked = phi_b;
      return std::numeric_limits<double>::quiet_NaN();
    }
    // Bisection: φ >= 0 at lo, < 0 at hi (φ may jump, so no secant); the state at hi ends in
    // y_out, yp_out.
    y_out = at_end ? y : y_event;
    yp_out = at_end ? yp : yp_event;
    double lo = t_checked, hi = b;
    for (int i = 0; i < 200 && hi - lo > 4.0 * std::numeric_limits<double>::epsilon() * std::abs(hi); ++i) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      interpolate(mid, y_event, yp_event);
      if (event(mid, y_event, yp_event) < 0.0) {
        hi = mid;
        y_out = y_event;
        yp_out = yp_event;
      } else {
        lo = mid;
      }
    }
    t_checked = hi;
    return hi;
  }

  void copy_pattern(SUNMatrix J) const
  {
    const auto& p = problem->jacobian_pattern();
    auto* ptr = SM_INDEXPTRS_S(J);
    auto* idx = SM_INDEXVALS_S(J);
    for (std::size_t j = 0; j < p.col_ptr.size(); ++j) ptr[j] = sunindextype(p.col_ptr[j]);
    for (std::size_t k = 0; k < p.row_index.size(); ++k) idx[k] = sunindextype(p.row_index[k]);
  }
};

IdaIntegrator::IdaIntegrator(const dae::ResidualProblem& problem, const IdaOptions& options, double t0,
                             const Eigen::VectorXd& y0, const Eigen::VectorXd& yp0)
    : impl_(std::make_unique<Impl>())
{
  Impl& s = *impl_;
  s.problem = &problem;
  s.t = t0;
  s.t_checked = t0;
  const auto n = static_cast<sunindextype>(problem.size());
  if (y0.size() != n || yp0.size() != n) throw Error("IdaIntegrator: y0 and yp0 must have the problem's size");

  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw Error("SUNContext_Create failed");
  s.ctx.reset(ctx);
  s.y = y0;
  s.yp = yp0;
  s.y_out = y0;
  s.yp_out = yp0;
  s.ny.reset(N_VMake_Serial(n, s.y.data(), ctx));
  s.nyp.reset(N_VMake_Serial(n, s.yp.data(), ctx));
  s.nid.reset(N_VNew_Serial(n, ctx));
  if (!s.ny || !s.nyp || !s.nid) throw Error("IdaIntegrator: N_Vector allocation failed");
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(s.nid.get()), n) = problem.differential_ids();

  s.mem.reset(IDACreate(ctx));
  if (!s.mem) throw Error("IDACreate failed");
  void* mem = s.mem.get();
  s.check(IDASetErrHandlerFn(mem, &Impl::error_cb, &s), "IDASetErrHandlerFn");
  s.check(IDAInit(mem, &Impl::residual_cb, t0, s.ny.get(), s.nyp.get()), "IDAInit");
  s.check(IDASetUserData(mem, &s), "IDASetUserData");
  // Algebraic components (id 0) are out of the error test, but IDA's Newton convergence
  // test still weighs them. With tight tolerances the index-2 multipliers' round-off
  // (amplified like c_j ~ 1/h) then fails that test, IDA cuts h, and the cut amplifies it
  // further until h underflows. The constraints themselves are linear rows that every
  // Newton iteration satisfies exactly, so a looser absolute tolerance on the algebraic
  // components costs no accuracy in q, v, nor in G q = G v = 0.
  s.natol.reset(N_VNew_Serial(n, ctx));
  if (!s.natol) throw Error("IdaIntegrator: N_Vector allocation failed");
  {
    Eigen::Map<Eigen::VectorXd> atol(N_VGetArrayPointer(s.natol.get()), n);
    const Eigen::VectorXd id = problem.differential_ids();
    for (Eigen::Index i = 0; i < n; ++i) atol[i] = id[i] != 0.0 ? options.atol : options.algebraic_atol;
  }
  s.rtol = options.rtol;
  s.check(IDASVtolerances(mem, options.rtol, s.natol.get()), "IDASVtolerances");
  s.check(IDASetId(mem, s.nid.get()), "IDASetId");
  s.check(IDASetSuppressAlg(mem, SUNTRUE), "IDASetSuppressAlg");
  s.check(IDASetMaxOrd(mem, options.max_order), "IDASetMaxOrd");
  s.max_steps = options.max_steps;  // counted here: IDA counts per call, one step in ONE_STEP mode
  if (options.max_step > 0.0) s.check(IDASetMaxStep(mem, options.max_step), "IDASetMaxStep");

  const auto& p = problem.jacobian_pattern();
  s.jac.reset(SUNSparseMatrix(n, n, sunindextype(p.nnz()), CSC_MAT, ctx));
  if (!s.jac) throw Error("SUNSparseMatrix failed");
  s.copy_pattern(s.jac.get());
  s.linsol.reset(SUNLinSol_KLU(s.ny.get(), s.jac.get(), ctx));
  if (!s.linsol) throw Error("SUNLinSol_KLU failed");
  s.check(IDASetLinearSolver(mem, s.linsol.get(), s.jac.get()), "IDASetLinearSolver");
  s.check(IDASetJacFn(mem, &Impl::jacobian_cb), "IDASetJacFn");
  // With a Jacobian from an older c_j, IDA scales each Newton correction by 2/(1 + c_j ratio).
  // That scaling spoils what makes the constraints exact: G q = 0 and G v = 0 are rows
  // without ẏ, identical in every Jacobian, so an unscaled correction satisfies them exactly.
  s.check(IDASetLinearSolutionScaling(mem, SUNFALSE), "IDASetLinearSolutionScaling");
}

IdaIntegrator::~IdaIntegrator() = default;
IdaIntegrator::IdaIntegrator(IdaIntegrator&&) noexcept = default;
IdaIntegrator& IdaIntegrator::operator=(IdaIntegrator&&) noexcept = default;

void IdaIntegrator::set_stop_time(double t_stop)
{
  impl_->t_stop = t_stop;
  impl_->check(IDASetStopTime(impl_->mem.get(), t_stop), "IDASetStopTime");
}

double IdaIntegrator::advance_to(double t_out)
{
  const std::optional<double> none = advance_to_event(t_out, nullptr);
  (void)none;
  return t_out;
}

std::optional<double> IdaIntegrator::advance_to_event(double t_out, const EventFunction& event)
{
  Impl& s = *impl_;
  if (event && !s.checked) {  // y_out is the state at t_checked (the start, or the last output)
    s.phi_checked = event(s.t_checked, s.y_out, s.yp_out);
    s.checked = true;
  }
  void* mem = s.mem.get();
  if (t_out > s.t_stop) throw Error("IdaIntegrator::advance_to: t_out is past the stop time");
  sunrealtype tn = 0;
  IDAGetCurrentTime(mem, &tn);
  long steps = 0;
  while (tn < t_out) {
    if (++steps > s.max_steps) {
      s.t = tn;
      throw SolverError(tn, "IDASolve stopped at t = " + readable(tn) +
                                " s: more than solver.max_steps = " + std::to_string(s.max_steps) +
                                " steps without reaching the next output time " + readable(t_out) + " s");
    }
    // IDA clips the step that would pass the stop time, but a step that lands just short
    // leaves a sliver, and a sliver step (c_j ~ 1/h huge) makes the index-2 Newton matrix
    // singular in practice. When the remaining interval holds between one and two steps,
    // stop halfway first: the last two steps are then of similar size.
    sunrealtype h = 0;
    IDAGetCurrentStep(mem, &h);
    const double remaining = s.t_stop - tn;
    const bool halve = std::isfinite(remaining) && h < remaining && remaining < 2 * h;
    s.check(IDASetStopTime(mem, halve ? tn + 0.5 * remaining : s.t_stop), "IDASetStopTime");
    if (event && s.t_checked < tn) {  // the rest of the last step, before it is left
      const double t_event = s.check_event(tn, true, event);
      if (!std::isnan(t_event)) return t_event;
    }
    s.last_message.clear();
    s.t = tn;
    const int flag = IDASolve(mem, t_out, &tn, s.ny.get(), s.nyp.get(), IDA_ONE_STEP);
    if (s.pending) std::rethrow_exception(std::exchange(s.pending, nullptr));
    if (flag < 0) IDAGetCurrentTime(mem, &tn);
    s.t = tn;
    if (flag == IDA_ILL_INPUT) s.explain_first_step();
    s.check(flag, "IDASolve");
  }
  if (event && s.t_checked < t_out) {
    const double t_event = s.check_event(t_out, tn == t_out, event);
    if (!std::isnan(t_event)) return t_event;
  }
  if (tn == t_out) {
    s.y_out = s.y;
    s.yp_out = s.yp;
  } else {  // interpolate within the last step
    s.interpolate(t_out, s.y_out, s.yp_out);
  }
  if (!event) s.checked = false;
  s.t_checked = std::max(s.t_checked, t_out);
  return std::nullopt;
}

bool IdaIntegrator::interpolate_at(double t)
{
  Impl& s = *impl_;
  sunrealtype tn = 0, h = 0;
  IDAGetCurrentTime(s.mem.get(), &tn);
  IDAGetLastStep(s.mem.get(), &h);
  if (!(t <= tn && t >= tn - h)) return false;
  s.interpolate(t, s.y_out, s.yp_out);
  return true;
}

void IdaIntegrator::restart(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& yp, double initial_step)
{
  Impl& s = *impl_;
  s.y = y;
  s.yp = yp;
  s.y_out = y;
  s.yp_out = yp;
  s.t = t;
  s.t_checked = t;
  s.checked = false;
  s.before_restart = s.counters();
  s.check(IDAReInit(s.mem.get(), t, s.ny.get(), s.nyp.get()), "IDAReInit");
  // IDA's own first-step heuristic weighs ẏ by 1/atol where a component is near zero, which
  // after a jump in the input gives steps so short that the index-2 Newton matrix is
  // numerically singular. The caller passes a step of the scale the solution lives on.
  s.check(IDASetInitStep(s.mem.get(), initial_step), "IDASetInitStep");
}

const Eigen::VectorXd& IdaIntegrator::y() const { return impl_->y_out; }
const Eigen::VectorXd& IdaIntegrator::yp() const { return impl_->yp_out; }

IdaStats IdaIntegrator::stats() const { return impl_->counters(); }

}  // namespace flexarm::integrator
