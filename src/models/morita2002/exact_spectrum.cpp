#include "flexarm/models/morita2002/exact_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "flexarm/analysis/bisect.hpp"
#include "flexarm/analysis/dynamic_stiffness.hpp"
#include "flexarm/math_constants.hpp"

namespace flexarm::models::morita2002 {

namespace {
}

double locked_motor_characteristic(const MoritaArm& arm, double omega)
{
  const double L = arm.length, EI = arm.bending_stiffness, GJ = arm.torsional_stiffness;
  const double lz = arm.tip.contact_offset, ez = arm.tip.com_offset;
  const double k = std::pow(arm.mass_per_length * omega * omega / EI, 0.25);
  const double alpha = omega * std::sqrt(arm.torsional_inertia_per_length / GJ);
  const double Jt = arm.tip.mass * (ez - lz) * (ez - lz) + arm.tip.inertia_x;
  const double c = std::cos(k * L), s = std::sin(k * L), e = std::exp(-k * L);
  // u₁ = (cos + sin − e^{kr}) e^{−kL} and u₂ = cos − sin − e^{−kr} at r = L, and their
  // derivatives divided by kⁿ. Both satisfy u(0) = u'(0) = 0.
  const double u1 = (c + s) * e - 1, u1_2 = (-c - s) * e - 1, u1_3 = (s - c) * e - 1;
  const double u2 = c - s - e, u2_2 = -c + s - e, u2_3 = s + c + e;
  const double sa = std::sin(alpha * L), ca = std::cos(alpha * L);
  Eigen::Matrix3d A;
  // clang-format off
  A << u1_2,                 u2_2,                 0.0,
       u1,                   u2,                   lz * sa,
       lz * EI * k * k * k * u1_3, lz * EI * k * k * k * u2_3, -omega * omega * Jt * sa + GJ * alpha * ca;
  // clang-format on
  return A.determinant();
}

namespace {

/// How many members the count at ω cuts the arm into: short enough that their clamped–clamped
/// frequencies lie above ω (J₀ = 0): bending k a < 4.730 (the first root of cos·cosh = 1),
/// torsion α a < π; 5 % to spare. More members do for every lower ω too.
int members_for(const MoritaArm& arm, double omega)
{
  const double w2 = omega * omega, beta = arm.mass_per_length * w2 / arm.bending_stiffness;
  const double alpha2 = arm.torsional_inertia_per_length * w2 / arm.torsional_stiffness;
  const double a_max = 0.95 * std::min(4.730040744862704 / std::pow(beta, 0.25), pi / std::sqrt(alpha2));
  return std::max(1, int(std::ceil(arm.length / a_max)));
}

/// The exact dynamic stiffness at ω > 0 of either hub condition, on m members. The bending
/// unknown is the absolute transverse displacement u = rθ − w (Morita's sign; u = −w with the
/// motor locked), which obeys the same beam equation, with u(0) = 0 and u'(0) = θ: a free motor
/// is the root node's slope dof with the motor's inertia J_m on it. The tip body on (u_E, φ_E):
/// ½m(u̇_E − e_zφ̇_E)² + ½J_xφ̇_E²; the contact u_E − l_zφ_E = 0, eliminated.
Eigen::MatrixXd dynamic_stiffness_at(const MoritaArm& arm, double omega, int m, bool motor_free)
{
  const double L = arm.length, EI = arm.bending_stiffness, GJ = arm.torsional_stiffness, rho = arm.mass_per_length;
  const double w2 = omega * omega, beta = rho * w2 / EI, alpha2 = arm.torsional_inertia_per_length * w2 / GJ;
  const double a = L / m;
  analysis::MemberField bend{Eigen::MatrixXd::Zero(4, 4), Eigen::MatrixXd::Zero(2, 4), Eigen::MatrixXd::Zero(2, 4)};
  bend.A(0, 1) = bend.A(1, 2) = bend.A(2, 3) = 1.0;
  bend.A(3, 0) = beta;  // the fourth derivative of u is (ρω²/EI) u
  bend.displacement(0, 0) = bend.displacement(1, 1) = 1.0;
  bend.force(0, 3) = -EI;  // conjugate to u: minus EI times the third derivative
  bend.force(1, 2) = EI;   // to the slope: EI times the curvature
  analysis::MemberField twist{Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 2)};
  twist.A(0, 1) = 1.0;
  twist.A(1, 0) = -alpha2;  // φ'' = −(ρκ²ω²/GJ) φ
  twist.displacement(0, 0) = 1.0;
  twist.force(0, 1) = GJ;
  const Eigen::MatrixXd Db = analysis::chain(analysis::dynamic_stiffness(bend, a), m, false);  // nodes 0..m
  const Eigen::MatrixXd Dt = analysis::chain(analysis::dynamic_stiffness(twist, a), m);        // nodes 1..m
  // Full dofs: (u_i, u'_i) for i = 0..m, then φ_i for i = 1..m.
  const Eigen::Index nb = 2 * (m + 1), n = nb + m, uE = nb - 2, pE = n - 1;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  D.topLeftCorner(nb, nb) = Db;
  D.bottomRightCorner(m, m) = Dt;
  D(1, 1) -= w2 * arm.motor_inertia;  // θ = u'(0)
  const double mt = arm.tip.mass, ez = arm.tip.com_offset, lz = arm.tip.contact_offset;
  D(uE, uE) -= w2 * mt;
  D(uE, pE) += w2 * mt * ez;
  D(pE, uE) += w2 * mt * ez;
  D(pE, pE) -= w2 * (mt * ez * ez + arm.tip.inertia_x);
  // Reduced dofs: all but u(0), u'(0) with the motor locked, and u_E = l_zφ_E: TᵀDT for the
  // T that copies the kept dofs and sets u_E from φ_E, written out (T is a selection).
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < n; ++i)
    if (i != 0 && i != uE && (motor_free || i != 1)) kept.push_back(i);
  Eigen::MatrixXd R = D(kept, kept);
  const Eigen::Index p = Eigen::Index(kept.size()) - 1;  // φ_E, the last dof
  const Eigen::VectorXd coupling = D(kept, std::vector<Eigen::Index>{uE});
  R.col(p) += lz * coupling;
  R.row(p) += lz * coupling.transpose();
  R(p, p) += lz * lz * D(uE, uE);
  return R;
}

int count_below(const MoritaArm& arm, double omega, bool motor_free)
{
  if (!(omega > 0.0)) return 0;
  return analysis::negative_eigenvalues(dynamic_stiffness_at(arm, omega, members_for(arm, omega), motor_free));
}

double frequency_scale(const MoritaArm& arm)
{
  return std::sqrt(arm.bending_stiffness / arm.mass_per_length) / (arm.length * arm.length);
}

}  // namespace

int locked_motor_count_below(const MoritaArm& arm, double omega) { return count_below(arm, omega, false); }

int free_motor_count_below(const MoritaArm& arm, double omega) { return count_below(arm, omega, true); }

std::vector<double> exact_locked_motor_frequencies(const MoritaArm& arm, int count)
{
  // The count brackets each root; the characteristic function's sign change pins it down (a
  // double root has none: the count's limit stays).
  auto refine = [&](double lo, double hi) {
    return analysis::sign_change_in([&](double w) { return locked_motor_characteristic(arm, w); }, lo, hi);
  };
  return analysis::roots_by_count([&](double w) { return locked_motor_count_below(arm, w); }, count,
                                  frequency_scale(arm), refine);
}

std::vector<double> exact_free_motor_frequencies(const MoritaArm& arm, int count)
{
  // Once the count isolates a root in (lo, hi], the determinant of the dynamic stiffness on the
  // members that serve hi (no member pole below hi) changes sign there once.
  auto refine = [&](double lo, double hi) {
    const int m = members_for(arm, hi);
    return analysis::sign_change_in(
        [&](double w) { return double(analysis::determinant_sign(dynamic_stiffness_at(arm, w, m, true))); }, lo, hi);
  };
  return analysis::roots_by_count([&](double w) { return free_motor_count_below(arm, w); }, count, frequency_scale(arm),
                                  refine);
}

}  // namespace flexarm::models::morita2002
