#include "flexarm/models/morita2002/exact_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "flexarm/analysis/bisect.hpp"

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

std::vector<double> exact_locked_motor_frequencies(const MoritaArm& arm, int count)
{
  const double L = arm.length;
  const double bending_scale = std::sqrt(arm.bending_stiffness / arm.mass_per_length) / (L * L);
  const double torsion_spacing =
      pi / (L * std::sqrt(arm.torsional_inertia_per_length / arm.torsional_stiffness));
  auto f = [&](double w) { return locked_motor_characteristic(arm, w); };

  std::vector<double> roots;
  double a = 1e-6 * bending_scale, fa = f(a);
  while (int(roots.size()) < count) {
    // ω = (kL)² · bending_scale: bending roots are about π apart in kL.
    const double kL = std::sqrt(a / bending_scale);
    const double bending_spacing = 2 * std::max(kL, 1.0) * pi * bending_scale;
    const double b = a + std::min(bending_spacing, torsion_spacing) / 2048;
    const double fb = f(b);
    if (fa == 0.0) {
      roots.push_back(a);
    } else if ((fa < 0) != (fb < 0)) {
      roots.push_back(analysis::bisect_sign_change(f, a, b, fa));
    }
    a = b;
    fa = fb;
  }
  return roots;
}

}  // namespace flexarm::models::morita2002
