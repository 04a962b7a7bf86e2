#pragma once
/// @file What a run needs besides the model: horizon, output times, integrator, inputs.
#include "flexarm/control/disturbance.hpp"
#include "flexarm/integrator/ida_integrator.hpp"

namespace flexarm {

/// How the closed loop is advanced in time.
enum class Method {
  automatic,  ///< exact where the closed loop is LTI between breakpoints (a linear, stateless
              ///< controller), IDA otherwise
  ida,        ///< SUNDIALS IDA (variable-order BDF) on the DAE: any controller
  exact,      ///< exact propagation of the LTI closed loop (analysis::LinearClosedLoop): linear,
              ///< stateless controllers with inputs constant between breakpoints; no time error
};

[[nodiscard]] inline const char* method_name(Method m)
{
  return m == Method::exact ? "exact" : m == Method::ida ? "ida" : "auto";
}

struct SimulationOptions {
  Method method = Method::automatic;
  double t_end = 5.0;             ///< [s]
  double output_interval = 1e-3;  ///< Δt [s]; rows at t = kΔt exactly (IDA's interpolant)
  integrator::IdaOptions ida;
  control::InputDisturbance disturbance;
  /// Start from the closed-loop equilibrium (the desired state) instead of rest: for
  /// disturbance responses.
  bool start_at_equilibrium = false;
};

}  // namespace flexarm
