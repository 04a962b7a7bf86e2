#include "flexarm/models/endo/exact_spectrum.hpp"

#include <cmath>

namespace flexarm::models::endo {

namespace {

struct Dispersion {
  double mu1, mu2;  ///< roots μ = λ², μ₁ > μ₂ (μ₂ < 0 always)
};

Dispersion dispersion(const EndoArm& arm, double omega)
{
  const double EI = arm.bending_stiffness(), K = arm.shear_stiffness();
  const double rho = arm.mass_per_length, Ir = arm.rotary_inertia_per_length, w2 = omega * omega;
  // EI·K μ² + B μ + C = 0 with B > 0. Its discriminant, written without cancellation, is
  // ω⁴(K I_ρ − ρEI)² + 4ρEI K² ω² > 0: the roots are real and distinct for ω > 0. q is the
  // larger-magnitude root times EI·K; the other one, C/q, goes to 0 at the cutoff accurately.
  const double B = w2 * (K * Ir + rho * EI), C = rho * w2 * (Ir * w2 - K);
  const double d = w2 * (K * Ir - rho * EI);
  const double q = -0.5 * (B + std::sqrt(d * d + 4 * rho * EI * K * K * w2));
  return {C / q, q / (EI * K)};
}

struct CS {
  double c, s;
};

/// c = cosh √μ l and s = sinh(√μ l)/√μ, both divided by cosh √μ l when μ > 0.
CS cs(double mu, double l)
{
  if (mu > 0) {
    const double a = std::sqrt(mu);
    return {1.0, std::tanh(a * l) / a};
  }
  if (mu < 0) {
    const double b = std::sqrt(-mu);
    return {std::cos(b * l), std::sin(b * l) / b};
  }
  return {1.0, l};
}

}  // namespace

double locked_hub_characteristic(const EndoArm& arm, double omega)
{
  // Basis of solutions for each μ (from e^{±√μ x}, regular as μ → 0):
  //   H₁: w = cosh √μ x,        φ = p·sinh(√μ x)/√μ,
  //   H₂: w = √μ sinh √μ x,     φ = p·cosh √μ x,          p = ρω²/K + μ.
  // w(0) = φ(0) = 0 leave H₁(μ₁) − H₁(μ₂) and p₂H₂(μ₁) − p₁H₂(μ₂); w(l) = φ'(l) = 0 on these
  // give the bracket below times (p₂ − p₁) = μ₂ − μ₁ ≠ 0 (p ≠ 0: p = 0 would force μ = 0).
  // At exactly ω = ω_c nothing special is done: C = 0 gives μ₁ = 0, where cs() returns the
  // common limit of both branches (c = 1, s = l) and H₁, H₂ are the double-root solutions
  // (w, φ) = (1, ρω²x/K) and (0, ρω²/K). Only μ₁ can be positive, so only its column is
  // rescaled (by 1/cosh √μ₁ l > 0, which keeps the sign and tends to 1 at ω_c).
  const double l = arm.length;
  const auto [mu1, mu2] = dispersion(arm, omega);
  const double r = arm.mass_per_length * omega * omega / arm.shear_stiffness();
  const CS h1 = cs(mu1, l), h2 = cs(mu2, l);
  return (r + mu2) * mu1 * h1.s * h2.c - (r + mu1) * mu2 * h1.c * h2.s;
}

}  // namespace flexarm::models::endo
