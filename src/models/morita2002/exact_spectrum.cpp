#include "flexarm/models/morita2002/exact_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "flexarm/analysis/bisect.hpp"
#include "flexarm/analysis/dynamic_stiffness.hpp"

namespace flexarm::models::morita2002 {

namespace {
constexpr double pi = 3.14159265358979323846;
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

int locked_motor_count_below(const MoritaArm& arm, double omega)
{
  if (!(omega > 0.0)) return 0;
  const double L = arm.length, EI = arm.bending_stiffness, GJ = arm.torsional_stiffness, rho = arm.mass_per_length;
  const double w2 = omega * omega, beta = rho * w2 / EI, alpha2 = arm.torsional_inertia_per_length * w2 / GJ;
  // Members short enough that their clamped–clamped frequencies lie above ω (J₀ = 0): bending
  // k a < 4.730 (the first root of cos·cosh = 1), torsion α a < π; 5 % to spare.
  const double a_max = 0.95 * std::min(4.730040744862704 / std::pow(beta, 0.25), pi / std::sqrt(alpha2));
  const int m = std::max(1, int(std::ceil(L / a_max)));
  const double a = L / m;
  analysis::MemberField bend{Eigen::MatrixXd::Zero(4, 4), Eigen::MatrixXd::Zero(2, 4), Eigen::MatrixXd::Zero(2, 4)};
  bend.A(0, 1) = bend.A(1, 2) = bend.A(2, 3) = 1.0;
  bend.A(3, 0) = beta;  // the fourth derivative of w is (ρω²/EI) w
  bend.displacement(0, 0) = bend.displacement(1, 1) = 1.0;
  bend.force(0, 3) = -EI;  // conjugate to w: minus EI times the third derivative
  bend.force(1, 2) = EI;   // to the slope: EI times the curvature
  analysis::MemberField twist{Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 2)};
  twist.A(0, 1) = 1.0;
  twist.A(1, 0) = -alpha2;  // φ'' = −(ρκ²ω²/GJ) φ
  twist.displacement(0, 0) = 1.0;
  twist.force(0, 1) = GJ;
  const Eigen::MatrixXd Db = analysis::chain(analysis::dynamic_stiffness(bend, a), m);
  const Eigen::MatrixXd Dt = analysis::chain(analysis::dynamic_stiffness(twist, a), m);
  // dofs: (w_i, w'_i) for i = 1..m, then φ_i; the tip body on (w_E, φ_E): ½m(ẇ_E + e_zφ̇_E)² + ½J_xφ̇_E².
  const Eigen::Index nb = 2 * m, n = nb + m, wE = nb - 2, pE = n - 1;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  D.topLeftCorner(nb, nb) = Db;
  D.bottomRightCorner(m, m) = Dt;
  const double mt = arm.tip.mass, ez = arm.tip.com_offset, lz = arm.tip.contact_offset;
  D(wE, wE) -= w2 * mt;
  D(wE, pE) -= w2 * mt * ez;
  D(pE, wE) -= w2 * mt * ez;
  D(pE, pE) -= w2 * (mt * ez * ez + arm.tip.inertia_x);
  // The contact with θ = 0: w_E = −l_z φ_E, eliminated.
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n - 1);
  for (Eigen::Index i = 0, j = 0; i < n; ++i)
    if (i != wE) T(i, j++) = 1.0;
  T(wE, pE - 1) = -lz;
  return analysis::negative_eigenvalues(T.transpose() * D * T);
}

std::vector<double> exact_locked_motor_frequencies(const MoritaArm& arm, int count)
{
  const double scale = std::sqrt(arm.bending_stiffness / arm.mass_per_length) / (arm.length * arm.length);
  // The count brackets each root; the characteristic function's sign change pins it down (a
  // double root has none: the count's limit stays).
  auto refine = [&](double lo, double hi) {
    return analysis::sign_change_in([&](double w) { return locked_motor_characteristic(arm, w); }, lo, hi);
  };
  return analysis::roots_by_count([&](double w) { return locked_motor_count_below(arm, w); }, count, scale, refine);
}

}  // namespace flexarm::models::morita2002
