#include "flexarm/models/endo/exact_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <vector>

#include <Eigen/Core>

#include "flexarm/analysis/bisect.hpp"
#include "flexarm/analysis/dynamic_stiffness.hpp"
#include "flexarm/math_constants.hpp"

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

namespace {

/// How many members the count at ω cuts the beam into: short enough that none has a clamped–
/// clamped frequency below ω (J₀ = 0). With P = (π/a)², Poincaré's inequality on w, φ (both
/// vanish at a clamped member's ends) bounds its Rayleigh quotient below by
/// min(K P/(2ρ), EI P²/(2ρ + I_ρ P)) (docs/theory.md §10); P is chosen so that both exceed ω²,
/// with 10 % to spare. More members do for every lower ω too.
int members_for(const EndoArm& arm, double omega)
{
  const double EI = arm.bending_stiffness(), K = arm.shear_stiffness(), rho = arm.mass_per_length;
  const double Irho = arm.rotary_inertia_per_length, w2 = omega * omega;
  const double P =
      1.1 * std::max(2 * rho * w2 / K, (w2 * Irho + std::sqrt(w2 * w2 * Irho * Irho + 8 * EI * rho * w2)) / (2 * EI));
  return std::max(1, int(std::ceil(arm.length * std::sqrt(P) / pi)));
}

/// The exact dynamic stiffness at ω > 0 of any hub condition, on m members, in the absolute
/// displacement u = s + xθ + w and section rotation ψ = θ + φ (which obey the same beam
/// equations): u(0) = s and ψ(0) = θ are the root node's dofs, carrying the slider's M and the
/// motor's J when free, held when locked; the tip is pinned by the contact (u(l) = 0, the tip
/// mass does not move).
Eigen::MatrixXd dynamic_stiffness_at(const EndoArm& arm, double omega, int m, HeldHubs held)
{
  const double l = arm.length, EI = arm.bending_stiffness(), K = arm.shear_stiffness(), rho = arm.mass_per_length;
  const double Irho = arm.rotary_inertia_per_length, w2 = omega * omega;
  analysis::MemberField beam{Eigen::MatrixXd::Zero(4, 4), Eigen::MatrixXd::Zero(2, 4), Eigen::MatrixXd::Zero(2, 4)};
  // y = (w, φ, w', φ'): K(w'' − φ') = −ρω² w, EIφ'' + K(w' − φ) = −I_ρω² φ.
  beam.A(0, 2) = beam.A(1, 3) = 1.0;
  beam.A(2, 0) = -rho * w2 / K;
  beam.A(2, 3) = 1.0;
  beam.A(3, 1) = (K - Irho * w2) / EI;
  beam.A(3, 2) = -K / EI;
  beam.displacement(0, 0) = beam.displacement(1, 1) = 1.0;
  beam.force(0, 1) = -K;  // conjugate to w: the shear force K(w' − φ)
  beam.force(0, 2) = K;
  beam.force(1, 3) = EI;                                                                    // to φ: the moment EIφ'
  Eigen::MatrixXd D = analysis::chain(analysis::dynamic_stiffness(beam, l / m), m, false);  // nodes 0..m
  D(0, 0) -= w2 * arm.slider_mass;                                                          // s = u(0)
  D(1, 1) -= w2 * arm.motor_inertia;                                                        // θ = ψ(0)
  const Eigen::Index n = D.rows(), tip = n - 2;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < n; ++i)
    if (i != tip && !(i == 0 && held.slider) && !(i == 1 && held.motor)) keep.push_back(i);
  return D(keep, keep);
}

int count_below(const EndoArm& arm, double omega, HeldHubs held)
{
  if (!(omega > 0.0)) return 0;
  return analysis::negative_eigenvalues(dynamic_stiffness_at(arm, omega, members_for(arm, omega), held));
}

double frequency_scale(const EndoArm& arm)
{
  return std::sqrt(arm.bending_stiffness() / arm.mass_per_length) / (arm.length * arm.length);
}

}  // namespace

int locked_hub_count_below(const EndoArm& arm, double omega) { return count_below(arm, omega, {true, true}); }

int free_hub_count_below(const EndoArm& arm, double omega) { return count_below(arm, omega, {false, false}); }

int hub_count_below(const EndoArm& arm, HeldHubs held, double omega) { return count_below(arm, omega, held); }

std::vector<double> exact_locked_hub_frequencies(const EndoArm& arm, int count)
{
  const double scale = frequency_scale(arm);
  // The count brackets each root; the characteristic function's sign change pins it down (a
  // double root has none: the count's limit stays).
  auto refine = [&](double lo, double hi) {
    return analysis::sign_change_in([&](double w) { return locked_hub_characteristic(arm, w); }, lo, hi);
  };
  return analysis::roots_by_count([&](double w) { return locked_hub_count_below(arm, w); }, count, scale, refine);
}

std::vector<double> exact_free_hub_frequencies(const EndoArm& arm, int count)
{
  return exact_hub_frequencies(arm, {false, false}, count);
}

std::vector<double> exact_hub_frequencies(const EndoArm& arm, HeldHubs held, int count)
{
  if (held.slider && held.motor) return exact_locked_hub_frequencies(arm, count);
  // Once the count isolates a root in (lo, hi], the determinant of the dynamic stiffness on the
  // members that serve hi (no member pole below hi) changes sign there once.
  auto refine = [&](double lo, double hi) {
    const int m = members_for(arm, hi);
    return analysis::sign_change_in(
        [&](double w) { return double(analysis::determinant_sign(dynamic_stiffness_at(arm, w, m, held))); }, lo, hi);
  };
  return analysis::roots_by_count([&](double w) { return count_below(arm, w, held); }, count, frequency_scale(arm),
                                  refine);
}

}  // namespace flexarm::models::endo
