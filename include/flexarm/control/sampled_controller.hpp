#pragma once
/// @file The sampled-data control law: read at sample times, its command held between them.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexarm/control/controller.hpp"

namespace flexarm::control {

/// When a sampled law reads and acts: samples at t_k = offset + kT (k = 0, 1, …); the command
/// computed from sample k is applied at t_k + delay and held (zero-order hold) until the next
/// one arrives. Before the first arrives the actuators' input is zero.
struct Sampling {
  double period = 0.0;  ///< T [s]; 0: continuous control
  double delay = 0.0;   ///< [s], >= 0; any value, not only multiples of T
  double offset = 0.0;  ///< the first sample [s], >= 0

  [[nodiscard]] bool active() const { return period > 0.0; }
  /// t_k, a product (never a running sum).
  [[nodiscard]] double sample(long k) const { return offset + double(k) * period; }
};

/// A discrete-time control law u_k = c(t_k, m_k, x_k), x_{k+1} = f(t_k, m_k, x_k), called
/// once per sample with the readings m_k (named by readings(), in that order) taken at t_k
/// with the input held from before. Its commands u_k go to the actuators named by actuators().
/// Unlike a Controller it is called only at the samples, never inside an integrator, so it may
/// be anything computable: saturations, lookup tables, branches.
///
/// \code
/// struct DiscretePi final : flexarm::control::SampledController {
///   std::vector<std::string> readings() const override { return {"contact_force"}; }
///   std::vector<std::string> actuators() const override { return {"hub_torque"}; }
///   int n_states() const override { return 1; }
///   double sample_period() const override { return 1e-3; }
///   void command(double, const ConstVector& m, Vector x, Vector u) const override
///   {
///     const double e = 2.0 - m[0];
///     x[0] += 1e-3 * e;                                    // the integrator's next state
///     u[0] = std::clamp(0.5 * e + 20.0 * x[0], -1.0, 1.0);
///   }
///   std::string name() const override { return "PI"; }
/// };
/// \endcode
class SampledController {
 public:
  using ConstVector = Eigen::Ref<const Eigen::VectorXd>;
  using Vector = Eigen::Ref<Eigen::VectorXd>;

  virtual ~SampledController() = default;

  /// Names of the model readings it reads, in the order of m.
  [[nodiscard]] virtual std::vector<std::string> readings() const = 0;
  /// Names of the model actuators it commands, in the order of u.
  [[nodiscard]] virtual std::vector<std::string> actuators() const = 0;
  /// T [s], > 0.
  [[nodiscard]] virtual double sample_period() const = 0;
  /// Number of discrete states x.
  [[nodiscard]] virtual int n_states() const { return 0; }
  /// x_0; the default is zero.
  virtual void initial_states(Vector x) const { x.setZero(); }
  /// At sample t_k: the command u_k, and x advanced in place from x_k to x_{k+1}.
  virtual void command(double t_k, const ConstVector& m, Vector x, Vector u) const = 0;
  /// True when the law is affine in (m, x) with constant coefficients: u_k = u₀ + L m_k + K x_k,
  /// x_{k+1} = x₀ + F x_k + G m_k, as linearize() gives them; then the sampled loop has a
  /// one-period map whose eigenvalues say whether it is stable (analysis/sampled_spectrum.hpp).
  [[nodiscard]] virtual bool is_linear() const { return false; }
  /// ∂u/∂m (L), ∂u/∂x (K), ∂x_{k+1}/∂m (G, in lin.rate_by_reading) and ∂x_{k+1}/∂x (F, in
  /// lin.rate_by_state) at (t, m, x); the default differentiates command() by forward
  /// differences.
  virtual void linearize(double t, const ConstVector& m, const ConstVector& x, Linearization& lin) const;
  /// Short name for summaries and traces.
  [[nodiscard]] virtual std::string name() const = 0;
};

/// A continuous law sampled at period T: u_k = c(t_k, m_k, x_k), and its states, if any, moved
/// on by one explicit Euler step, x_{k+1} = x_k + T g(t_k, m_k, x_k) (the usual emulation of a
/// continuous design on a computer). Linear where the continuous law is.
class SampledLaw final : public SampledController {
 public:
  /// `law` must outlive this.
  SampledLaw(const Controller& law, double period);

  [[nodiscard]] std::vector<std::string> readings() const override { return law_.readings(); }
  [[nodiscard]] std::vector<std::string> actuators() const override { return law_.actuators(); }
  [[nodiscard]] double sample_period() const override { return period_; }
  [[nodiscard]] int n_states() const override { return law_.n_states(); }
  void initial_states(Vector x) const override { law_.initial_states(x); }
  void command(double t_k, const ConstVector& m, Vector x, Vector u) const override;
  [[nodiscard]] bool is_linear() const override { return law_.is_linear(); }
  void linearize(double t, const ConstVector& m, const ConstVector& x, Linearization& lin) const override;
  [[nodiscard]] std::string name() const override { return law_.name() + " sampled"; }
  [[nodiscard]] const Controller& continuous() const { return law_; }

 private:
  const Controller& law_;
  double period_;
  mutable Eigen::VectorXd rate_;
};

}  // namespace flexarm::control
