#pragma once
/// @file The config keys every arm model shares: discretization.modes and the damping section
/// (docs/config.md); part of flexarm::config.
#include "flexarm/config/section.hpp"
#include "flexarm/models/arm_options.hpp"

namespace flexarm::config {

struct ArmReduction {
  int modes = 0;  ///< 0: the full FE arm (`modes: all` or absent)
  double modal_ratio = 0.0;
  models::RayleighDamping damping;
};

/// `discretization.modes` (1 … max_modes, or `all`), `damping.rayleigh.{alpha, beta}` and
/// `damping.modal_ratio` (modal arm only), checked; a modal arm takes at most 20 000 elements.
[[nodiscard]] ArmReduction read_arm_reduction(const Section& top, const Section& discretization, int elements,
                                              long max_modes);

}  // namespace flexarm::config
