#include "flexarm/analysis/closed_loop_modes.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "flexarm/error.hpp"

namespace flexarm::analysis {

using Index = Eigen::Index;

namespace {

/// The mechanics' eigenvalues followed by the instrument's poles ω(−1 ± i)/√2, exactly.
Eigen::VectorXcd with_instrument(const LtiClosedLoop& loop, const Eigen::VectorXcd& mechanical)
{
  if (!loop.instrument.active()) return mechanical;
  const std::complex<double> pole = dae::OutputFilter::pole(loop.instrument.omega);
  Eigen::VectorXcd all(mechanical.size() + 2);
  all << mechanical, pole, std::conj(pole);
  return all;
}

/// A driven loop's own spectrum: A without the exosystem's rows and columns; no basis.
Eigensystem driven_eigensystem(const LtiClosedLoop& loop)
{
  std::vector<Index> keep;
  for (Index i = 0; i < loop.A.rows(); ++i)
    if (i < loop.r || i >= loop.r + loop.nw) keep.push_back(i);
  Eigen::MatrixXd Ac(Index(keep.size()), Index(keep.size()));
  for (std::size_t i = 0; i < keep.size(); ++i)
    for (std::size_t j = 0; j < keep.size(); ++j) Ac(Index(i), Index(j)) = loop.A(keep[i], keep[j]);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(Ac, false);
  if (eig.info() != Eigen::Success) throw NumericalError("the closed loop's eigen-decomposition failed");
  Eigensystem out;
  out.values = with_instrument(loop, eig.eigenvalues());
  out.errors = Eigen::VectorXd::Constant(out.values.size(), std::numeric_limits<double>::infinity());
  if (loop.instrument.active()) out.errors.tail(2).setZero();
  return out;
}

/// The whole matrix's eigenvectors from the mechanics' (λ, v): the instrument's part u solves
/// (λ − ωF̂) u = ω (0, c v), so u = (1, λ/ω) c v / (1 + √2 λ/ω + (λ/ω)²); its own two are
/// F̂ w = (p/ω) w: w = (1, p/ω).
Eigen::MatrixXcd eigenvectors(const LtiClosedLoop& loop, const Eigen::VectorXcd& values,
                              const Eigen::MatrixXcd& mechanical)
{
  const Index nz = loop.n_mechanics();
  Eigen::MatrixXcd V = Eigen::MatrixXcd::Zero(loop.size(), loop.size());
  V.topLeftCorner(nz, nz) = mechanical;
  if (!loop.instrument.active()) return V;
  const double omega = loop.instrument.omega;
  for (Index i = 0; i < nz; ++i) {
    const std::complex<double> l = values[i] / omega,
                               cv = loop.instrument.by_z.cast<std::complex<double>>().dot(V.col(i).head(nz));
    const std::complex<double> u1 = cv / (1.0 + dae::OutputFilter::two_zeta() * l + l * l);
    V(nz, i) = u1;
    V(nz + 1, i) = l * u1;
  }
  for (Index j = 0; j < 2; ++j) {
    V(nz, nz + j) = 1.0;
    V(nz + 1, nz + j) = values[nz + j] / omega;
  }
  return V;
}

}  // namespace

Eigensystem eigensystem(const LtiClosedLoop& loop)
{
  if (loop.driven()) return driven_eigensystem(loop);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(loop.A);
  if (eig.info() != Eigen::Success) throw NumericalError("the closed loop's eigen-decomposition failed");
  Eigensystem out;
  out.values = with_instrument(loop, eig.eigenvalues());
  out.vectors = eigenvectors(loop, out.values, eig.eigenvectors());
  out.basis.compute(out.vectors);
  out.rcond = out.basis.rcond();
  // The rows of V⁻¹ are the left eigenvectors scaled to yᴴx = 1 (the mechanical ones are
  // zero on the filter's states), so each condition is ‖x‖‖y‖ over the mechanics.
  const Eigen::MatrixXcd left = out.basis.inverse();
  // The eigensolver's backward error, with margin: a random perturbation of ε‖A‖_F and the
  // two solves' own round-off moved eigenvalues by up to 4.3 times ε‖A‖_F times the condition.
  const double backward = 10.0 * std::numeric_limits<double>::epsilon() * loop.A.norm();
  const Index nz = loop.n_mechanics();
  out.errors = Eigen::VectorXd::Zero(loop.size());
  for (Index i = 0; i < nz; ++i) {
    const double condition = out.vectors.col(i).head(nz).norm() * left.row(i).head(nz).norm();
    out.errors[i] = std::isfinite(condition) ? backward * condition : std::numeric_limits<double>::infinity();
  }
  return out;
}

ModalResponse modal_response(const LtiClosedLoop& loop, Eigensystem modes)
{
  // A nearly defective A has a nearly singular eigenvector basis: then only propagator() is exact.
  if (!modes.spans())
    throw Error("modal_response: the eigenvector basis is ill-conditioned (rcond " + std::to_string(modes.rcond) +
                "); propagate with propagator() instead");
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(loop.E.cols());
  ModalResponse out;
  out.final = equilibrium(loop, d);
  out.coefficients = modes.basis.solve((rest(loop, d) - out.final).cast<std::complex<double>>());
  out.modes = std::move(modes);
  return out;
}

LtiClosedLoop::State from_rest(const LtiClosedLoop& loop, const ModalResponse& response, double t)
{
  const Eigen::VectorXcd modal = response.coefficients.array() * (response.modes.values.array() * t).exp();
  const Eigen::VectorXd z = response.final + (response.modes.vectors * modal).real();
  return state(loop, z, Eigen::VectorXd::Zero(loop.E.cols()));
}

Eigen::VectorXcd residues(const LtiClosedLoop& loop, const ModalResponse& response, const dae::Functional& reading)
{
  // The reading is affine in z: its row R from the unit states, then r = (R V) ∘ V⁻¹(z(0) − z∞).
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(loop.E.cols());
  Eigen::VectorXd e = Eigen::VectorXd::Zero(loop.size());
  const double at_zero = read(reading, state(loop, e, d));
  Eigen::RowVectorXcd row(loop.size());
  for (Index j = 0; j < loop.size(); ++j) {
    e[j] = 1.0;
    row[j] = read(reading, state(loop, e, d)) - at_zero;
    e[j] = 0.0;
  }
  return (row * response.modes.vectors).transpose().cwiseProduct(response.coefficients);
}

}  // namespace flexarm::analysis
