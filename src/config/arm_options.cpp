#include "flexarm/config/arm_options.hpp"

namespace flexarm::config {

ArmReduction read_arm_reduction(const Section& top, const Section& disc, int elements, long max_modes)
{
  ArmReduction r;
  // `all` (or absent): the full FE arm; k: the modal arm.
  const YAML::Node modes = disc.node("modes");
  const bool all_modes = modes.IsDefined() && modes.IsScalar() && modes.Scalar() == "all";
  r.modes = all_modes ? 0 : int(disc.integer("modes", 0, 1, max_modes));
  // The modal basis factorises the interior stiffness, whose condition grows like N⁴: past
  // about 3·10⁴ elements it is not positive definite in double precision (measured on
  // Morita's arm: 2·10⁴ works, 5·10⁴ fails), and the lowest modes are converged to round-off
  // long before.
  constexpr int modal_limit = 20000;
  if (r.modes > 0 && elements > modal_limit)
    disc.fail("elements", "a modal arm (discretization.modes) takes at most " + std::to_string(modal_limit) +
                              " elements: the interior stiffness it factorises has a condition number growing like "
                              "N^4 (its lowest modes are converged to round-off at N ~ 10^3); use fewer elements or modes: all");
  const Section damping = top.section("damping", {"rayleigh", "modal_ratio"});
  r.modal_ratio = damping.real("modal_ratio", 0.0, non_negative, ">= 0");
  if (r.modal_ratio > 0.0 && r.modes == 0)
    damping.fail("modal_ratio", "needs a modal arm (discretization.modes: k); on the full FE arm use damping.rayleigh");
  const Section rayleigh = damping.section("rayleigh", {"alpha", "beta"});
  r.damping.alpha = rayleigh.real("alpha", 0.0, non_negative, ">= 0");
  r.damping.beta = rayleigh.real("beta", 0.0, non_negative, ">= 0");
  return r;
}

}  // namespace flexarm::config
