#include "flexarm/models/arm/natural_frequencies.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <initializer_list>

#include <Eigen/Core>

#include "flexarm/analysis/bisect.hpp"
#include "flexarm/analysis/dynamic_stiffness.hpp"
#include "flexarm/math_constants.hpp"
#include "flexarm/models/arm/continuum.hpp"

namespace flexarm::models::arm {

namespace {

/// The rows of the identity on `components` of a state of size n.
Eigen::MatrixXd selection(std::initializer_list<int> components, int n)
{
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(Eigen::Index(components.size()), n);
  Eigen::Index row = 0;
  for (const int c : components) P(row++, c) = 1.0;
  return P;
}

/// How many members the count at ω cuts the beam into: short enough that none has a clamped–
/// clamped frequency below ω (J₀ = 0), 5 % to spare. Euler–Bernoulli bending: k a < 4.730 (the
/// first root of cos·cosh = 1), k⁴ = ρω²/EI. Timoshenko bending: with P = (π/a)², Poincaré's
/// inequality on u and ψ (both vanish at a clamped member's ends) bounds the Rayleigh quotient
/// below by min(κGA·P/(2ρ), EI P²/(2ρ + ρI·P)) (docs/theory.md §10), which must exceed ω².
/// Torsion: αa < π, α² = ρκ²ω²/GJ. More members do for every lower ω too.
int members_for(const ArmDescription& arm, double omega)
{
  const Beam& b = arm.beam;
  const double w2 = omega * omega, EI = b.bending_stiffness, rho = b.mass_per_length;
  double longest = 0.0;
  if (b.theory == BeamTheory::euler_bernoulli) {
    longest = 4.730040744862704 / std::pow(rho * w2 / EI, 0.25);
  } else {
    const double Ir = b.rotary_inertia_per_length;
    const double P = std::max(2 * rho * w2 / b.shear_stiffness,
                              (w2 * Ir + std::sqrt(w2 * w2 * Ir * Ir + 8 * EI * rho * w2)) / (2 * EI));
    longest = pi / std::sqrt(P);
  }
  if (arm.torsion.present)
    longest = std::min(longest, pi / (omega * std::sqrt(arm.torsion.inertia_per_length / arm.torsion.stiffness)));
  return std::max(1, int(std::ceil(b.length / (0.95 * longest))));
}

/// The exact dynamic stiffness at ω > 0 on m members, in the absolute u, ψ, φ̃ of the field
/// matrix (continuum.hpp): the members' (bending on (u, ψ) with the conjugate forces (Q, M),
/// torsion on φ̃ with T: the two diagonal blocks of the field matrix at s = iω, which the tip
/// body alone couples) on nodes 0..m, φ̃₀ = 0; a free hub's −ω²M on u₀ = S or −ω²J on ψ₀ = Θ,
/// a held or absent one's dof removed; the tip body's −ω²M_tip on (u_m, φ̃_m) from
/// ½m(u̇ + e_zφ̃̇)² + ½J_xφ̃̇²; the contact u_m = −l_zφ̃_m folded in (without torsion: u_m = 0).
template <class Real>
analysis::Dense<Real> dynamic_stiffness_at(const ArmDescription& arm, HeldHubs held, double omega, int m)
{
  const bool twist = arm.torsion.present;
  const Eigen::MatrixXd A = field_matrix(arm, std::complex<double>(0.0, omega)).real();
  const double a = arm.beam.length / m;
  const Real w2 = Real(omega) * Real(omega);
  const analysis::MemberField bending{A.topLeftCorner(4, 4), selection({Section::u, Section::psi}, 4),
                                      selection({Section::shear, Section::moment}, 4)};
  const analysis::Dense<Real> Db = analysis::chain(analysis::dynamic_stiffness<Real>(bending, a), m, false);
  const Eigen::Index nb = Db.rows(), nt = twist ? m : 0, n = nb + nt, uE = nb - 2, pE = n - 1;
  analysis::Dense<Real> D = analysis::Dense<Real>::Zero(n, n);
  D.topLeftCorner(nb, nb) = Db;  // (u_j, ψ_j), j = 0..m
  if (twist) {
    const analysis::MemberField torsion{A.bottomRightCorner(2, 2), selection({0}, 2), selection({1}, 2)};
    D.bottomRightCorner(nt, nt) = analysis::chain(analysis::dynamic_stiffness<Real>(torsion, a), m);  // φ̃_j, j = 1..m
  }
  const auto is_free = [](const Hub& h, bool hold) { return h.present && h.drive.drive == Drive::actuated && !hold; };
  const bool slider = is_free(arm.slider, held.slider), motor = is_free(arm.motor, held.motor);
  if (slider) D(0, 0) -= w2 * arm.slider.inertia;
  if (motor) D(1, 1) -= w2 * arm.motor.inertia;
  const TipBody& tip = arm.tip;
  D(uE, uE) -= w2 * tip.mass;
  if (twist) {
    D(uE, pE) -= w2 * tip.mass * tip.com_offset;
    D(pE, uE) -= w2 * tip.mass * tip.com_offset;
    D(pE, pE) -= w2 * (tip.mass * tip.com_offset * tip.com_offset + tip.inertia_x);
  }
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < n; ++i)
    if (i != uE && (i != 0 || slider) && (i != 1 || motor)) kept.push_back(i);
  analysis::Dense<Real> R = D(kept, kept);
  if (twist) {  // TᵀDT for the T that copies the kept dofs and sets u_m = c φ̃_m, c = −l_z
    const Real c = -tip.contact_offset;
    const Eigen::Index p = Eigen::Index(kept.size()) - 1;  // φ̃_m, the last dof
    const Eigen::Matrix<Real, Eigen::Dynamic, 1> coupling = D(kept, std::vector<Eigen::Index>{uE});
    R.col(p) += c * coupling;
    R.row(p) += c * coupling.transpose();
    R(p, p) += c * c * D(uE, uE);
  }
  return R;
}

}  // namespace

int natural_frequencies_below(const ArmDescription& arm, HeldHubs held, double omega)
{
  if (!(omega > 0.0)) return 0;
  return analysis::negative_eigenvalues(dynamic_stiffness_at<double>(arm, held, omega, members_for(arm, omega)));
}

std::vector<double> natural_frequencies(const ArmDescription& arm, HeldHubs held, int count)
{
  const Beam& b = arm.beam;
  const double scale = std::sqrt(b.bending_stiffness / b.mass_per_length) / (b.length * b.length);
  // Once the count isolates a root in (lo, hi], the determinant of the dynamic stiffness on the
  // members that serve hi (no member pole below hi) changes sign there once; its sign change,
  // to the few ulps the dynamic stiffness's round-off allows, is then polished in long double.
  const auto refine = [&](double lo, double hi) {
    const int m = members_for(arm, hi);
    const double root = analysis::sign_change_in(
        [&](double w) { return double(analysis::determinant_sign(dynamic_stiffness_at<double>(arm, held, w, m))); }, lo,
        hi);
    if (!std::isfinite(root)) return root;
    return analysis::polish_root([&](double w) { return dynamic_stiffness_at<long double>(arm, held, w, m); }, root);
  };
  return analysis::roots_by_count([&](double w) { return natural_frequencies_below(arm, held, w); }, count, scale,
                                  refine);
}

}  // namespace flexarm::models::arm
