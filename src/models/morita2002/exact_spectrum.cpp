#include "flexarm/models/morita2002/exact_spectrum.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace flexarm::models::morita2002 {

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

}  // namespace flexarm::models::morita2002
