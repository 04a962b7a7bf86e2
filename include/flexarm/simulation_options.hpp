#pragma once
/// @file What a run needs besides the model: horizon, output times, integrator, inputs.
#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <vector>

#include "flexarm/control/actuator_limit.hpp"
#include "flexarm/control/disturbance.hpp"
#include "flexarm/control/force_reference.hpp"
#include "flexarm/control/sampled_controller.hpp"
#include "flexarm/control/sensor_channel.hpp"
#include "flexarm/dae/contact.hpp"
#include "flexarm/integrator/ida_integrator.hpp"

namespace flexarm {

/// Two times nearer than this around t are one time for the output grid with step dt: a
/// row kΔt this close to a breakpoint or to t_end is at it (its rounding: 1e-9 of Δt, or a
/// few units of round-off of t, whichever is larger).
[[nodiscard]] inline double time_tolerance(double t, double dt)
{
  return std::max(1e-9 * dt, 8.0 * DBL_EPSILON * std::abs(t));
}

/// Rows a run writes: t = kΔt for k = 0 … K, with KΔt ≤ t_end up to time_tolerance; a
/// number too large to count (beyond 2^53) is returned as LONG_MAX.
[[nodiscard]] inline long output_rows(double t_end, double dt)
{
  const double q = std::floor(t_end / dt);
  if (!(q < 9e15)) return LONG_MAX;
  auto k = static_cast<long>(q);
  const double limit = t_end + time_tolerance(t_end, dt);
  while (double(k + 1) * dt <= limit) ++k;
  while (k > 0 && double(k) * dt > limit) --k;
  return k + 1;
}

/// How the closed loop is advanced in time.
enum class Method {
  automatic,  ///< exact where the closed loop is LTI between breakpoints (a linear, stateless
              ///< controller), IDA otherwise
  ida,        ///< SUNDIALS IDA (variable-order BDF) on the DAE: any controller
  exact,      ///< exact propagation of the LTI closed loop (analysis::linearize, analysis::propagator): linear,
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
  /// The contact's law (contact.type, …): bilateral unless it says otherwise.
  dae::ContactLaw contact;
  /// An open start (unilateral contact only): the arm at rest, undeformed, its tip this far
  /// from the surface [m], moving toward it at approach_velocity [m/s] by a rigid hub motion.
  double initial_gap = 0.0;
  double approach_velocity = 0.0;
  /// The most switches of the contact a run may make (solver.max_events): beyond, it stops
  /// (a chattering contact: raise contact.capture_velocity).
  long max_events = 10000;
  /// controller.sample_period, delay and sample_offset: a sampled law's timing (period 0:
  /// the law is continuous).
  control::Sampling sampling;
  /// sensors.<reading>: what the law's sensors add to its readings (noise and quantisation
  /// need a sampled law), and sensors.seed.
  control::Sensors sensors;
  /// actuators.<name>.limit and rate_limit (a rate limit needs a sampled law).
  std::vector<control::ActuatorLimit> actuator_limits;
  /// contact.desired_force as a trajectory (a step: the model's own constant target).
  control::ForceReference reference;
};

}  // namespace flexarm
