#include "flexarm/models/arm/numerical_range.hpp"

#include <cmath>
#include <cstdio>

#include "flexarm/error.hpp"

namespace flexarm::models::arm {

namespace {

/// One dimensionless combination of the arm's parameters, the keys behind it, and its range.
struct Ratio {
  const char* what;  ///< e.g. "tip_body.mass / (arm.mass_per_length · arm.length)"
  double value;
  double low, high;    ///< allowed: low ≤ value ≤ high (low 0: no lower bound)
  const char* scales;  ///< which scales it sets apart, for the message
  std::vector<const std::vector<std::string>*> keys;
};

void check(const Ratio& r, const KeyLocations& where)
{
  if (r.value >= r.low && r.value <= r.high) return;
  std::vector<std::string> keys;
  for (const auto* group : r.keys) keys.insert(keys.end(), group->begin(), group->end());
  const std::string located = where(keys);
  char range[160];
  if (r.low > 0.0 && std::isfinite(r.high))
    std::snprintf(range, sizeof range, "%.3g lies outside [%.0e, %.0e]", r.value, r.low, r.high);
  else if (r.value < r.low) std::snprintf(range, sizeof range, "%.3g is below %.0e", r.value, r.low);
  else std::snprintf(range, sizeof range, "%.3g is above %.0e", r.value, r.high);
  throw ConfigError(located + ": " + r.what + " = " + range + ": " + r.scales +
                    " would lie further apart than double precision resolves (docs/config.md, \"Numerical range\")");
}

const std::vector<std::string> alpha_key{"damping.rayleigh.alpha"}, beta_key{"damping.rayleigh.beta"},
    modal_key{"damping.modal_ratio"}, kp_key{"controller.kp"}, kd_key{"controller.kd"};

/// ω_b = √(EI/(ρl⁴)), the beam's own bending rate [1/s].
double bending_rate(const ArmDescription& a)
{
  const double l = a.beam.length;
  return std::sqrt(a.beam.bending_stiffness / (a.beam.mass_per_length * l * l * l * l));
}

}  // namespace

void check_damping_range(const ArmDescription& a, const RayleighDamping& damping, double modal_ratio, const ArmKeys& k,
                         const KeyLocations& where)
{
  const double w = bending_rate(a), B = scale_ratio_limit;
  check({"alpha / omega_b",
         damping.alpha / w,
         0.0,
         B,
         "the damping's rate and the beam's bending rate",
         {&alpha_key, &k.bending_stiffness, &k.mass_per_length, &k.length}},
        where);
  check({"beta omega_b",
         damping.beta * w,
         0.0,
         B,
         "the damping's rate and the beam's bending rate",
         {&beta_key, &k.bending_stiffness, &k.mass_per_length, &k.length}},
        where);
  check({"damping.modal_ratio", modal_ratio, 0.0, B, "a mode's fast and slow decay rates", {&modal_key}}, where);
}

void check_pd_range(const ArmDescription& a, double kp, double kd, const ArmKeys& k, const KeyLocations& where)
{
  const double l = a.beam.length, EI = a.beam.bending_stiffness, B = scale_ratio_limit;
  // Magnitudes: a negative gain (allow_unproven_gains) is a question for the stability proof, not for round-off.
  check({"|K_p| l / EI",
         std::abs(kp) * l / EI,
         0.0,
         B,
         "the hub's stiffness and the beam's",
         {&kp_key, &k.bending_stiffness, &k.length}},
        where);
  check({"|K_d| omega_b l / EI",
         std::abs(kd) * bending_rate(a) * l / EI,
         0.0,
         B,
         "the hub's damping and the beam's",
         {&kd_key, &k.bending_stiffness, &k.mass_per_length, &k.length}},
        where);
}

void check_numerical_range(const ArmDescription& a, const ArmKeys& k, const KeyLocations& where)
{
  const double l = a.beam.length, rho = a.beam.mass_per_length, EI = a.beam.bending_stiffness;
  const double B = scale_ratio_limit;
  const double beam_mass = rho * l, beam_inertia = rho * l * l * l;
  std::vector<Ratio> ratios;
  ratios.push_back({"tip_body.mass / (rho l)",
                    a.tip.mass / beam_mass,
                    0.0,
                    B,
                    "the tip's mass and the beam's",
                    {&k.tip_mass, &k.mass_per_length, &k.length}});
  if (a.slider.present)
    ratios.push_back({"slider mass / (rho l)",
                      a.slider.inertia / beam_mass,
                      0.0,
                      B,
                      "the slider's mass and the beam's",
                      {&k.slider_mass, &k.mass_per_length, &k.length}});
  if (a.motor.present)
    ratios.push_back({"motor inertia / (rho l^3)",
                      a.motor.inertia / beam_inertia,
                      0.0,
                      B,
                      "the motor's inertia and the beam's",
                      {&k.motor_inertia, &k.mass_per_length, &k.length}});
  if (a.beam.theory == BeamTheory::timoshenko) {
    ratios.push_back({"rotary inertia / (rho l^2)",
                      a.beam.rotary_inertia_per_length / (rho * l * l),
                      0.0,
                      B,
                      "the sections' rotary inertia and the beam's",
                      {&k.rotary_inertia, &k.mass_per_length, &k.length}});
    ratios.push_back({"kappa G A l^2 / EI",
                      a.beam.shear_stiffness * l * l / EI,
                      1.0 / B,
                      HUGE_VAL,
                      "the shear stiffness and the bending stiffness",
                      {&k.shear_stiffness, &k.bending_stiffness, &k.length}});
  }
  if (a.torsion.present) {
    const double GJ = a.torsion.stiffness, rk2 = a.torsion.inertia_per_length, torsion_inertia = rk2 * l;
    ratios.push_back({"GJ / EI",
                      GJ / EI,
                      1.0 / B,
                      B,
                      "the torsional and the bending stiffness",
                      {&k.torsional_stiffness, &k.bending_stiffness}});
    ratios.push_back({"torsional inertia / (rho l^2)",
                      rk2 / (rho * l * l),
                      1.0 / B,
                      B,
                      "the torsional inertia and the bending inertia",
                      {&k.torsional_inertia, &k.mass_per_length, &k.length}});
    ratios.push_back({"tip_body.inertia_x / (torsional inertia l)",
                      a.tip.inertia_x / torsion_inertia,
                      0.0,
                      B,
                      "the tip's inertia about the beam's axis and the beam's",
                      {&k.tip_inertia_x, &k.torsional_inertia, &k.length}});
    ratios.push_back({"|tip_body.com_offset| / l",
                      std::abs(a.tip.com_offset) / l,
                      0.0,
                      offset_ratio_limit,
                      "the tip body's size and the arm's",
                      {&k.tip_com_offset, &k.length}});
    ratios.push_back({"|tip_body.contact_offset| / l",
                      std::abs(a.tip.contact_offset) / l,
                      0.0,
                      offset_ratio_limit,
                      "the tip body's size and the arm's",
                      {&k.tip_contact_offset, &k.length}});
    ratios.push_back({"tip_body.mass com_offset^2 / (torsional inertia l)",
                      a.tip.mass * a.tip.com_offset * a.tip.com_offset / torsion_inertia,
                      0.0,
                      B,
                      "the tip's inertia about the beam's axis and the beam's",
                      {&k.tip_mass, &k.tip_com_offset, &k.torsional_inertia, &k.length}});
  }
  for (const Ratio& r : ratios) check(r, where);
}

}  // namespace flexarm::models::arm
