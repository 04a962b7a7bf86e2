#pragma once
/// @file Gauss–Legendre rules on [0, 1], exact for polynomials of degree 2n − 1.
#include <array>

namespace flexarm::fe {

/// n-point Gauss–Legendre rule mapped to [0, 1]: points and weights (weights sum to 1).
template <class Scalar, int n>
struct GaussLegendre;

template <class Scalar>
struct GaussLegendre<Scalar, 1> {
  static constexpr int n_points = 1;
  static constexpr std::array<Scalar, 1> points{Scalar(0.5)};
  static constexpr std::array<Scalar, 1> weights{Scalar(1)};
};

template <class Scalar>
struct GaussLegendre<Scalar, 3> {
  static constexpr int n_points = 3;
  static constexpr std::array<Scalar, 3> points{Scalar(0.1127016653792583114820734600217600), Scalar(0.5),
                                                Scalar(0.8872983346207416885179265399782400)};
  static constexpr std::array<Scalar, 3> weights{Scalar(5) / 18, Scalar(8) / 18, Scalar(5) / 18};
};

template <class Scalar>
struct GaussLegendre<Scalar, 4> {
  static constexpr int n_points = 4;
  // (1 ∓ x_i)/2 with x_i = √(3/7 ± (2/7)√(6/5)), weights (18 ± √30)/72.
  static constexpr std::array<Scalar, 4> points{
      Scalar(0.0694318442029737123880267555535953), Scalar(0.3300094782075718675986671204483777),
      Scalar(0.6699905217924281324013328795516223), Scalar(0.9305681557970262876119732444464048)};
  static constexpr std::array<Scalar, 4> weights{
      Scalar(0.1739274225687269286865319746109997), Scalar(0.3260725774312730713134680253890003),
      Scalar(0.3260725774312730713134680253890003), Scalar(0.1739274225687269286865319746109997)};
};

/// ∫₀ʰ f(x) dx with the rule `Rule`, accumulated in a `Result` (a scalar or a fixed-size
/// Eigen type, so no expression template outlives its operands).
template <class Result, class Rule, class Scalar, class F>
Result integrate(Scalar h, F&& f)
{
  Result sum = (Rule::weights[0] * h) * f(Rule::points[0] * h);
  for (int i = 1; i < Rule::n_points; ++i) sum += (Rule::weights[i] * h) * f(Rule::points[i] * h);
  return sum;
}

}  // namespace flexarm::fe
