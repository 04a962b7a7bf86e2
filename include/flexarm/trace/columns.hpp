#pragma once
/// @file Trace columns: what each CSV column reads from the DAE state at an output time.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "flexarm/dae/closed_loop_dae.hpp"

namespace flexarm::trace {

/// An energy of the mechanical state, ½(q − q_ref)ᵀW_q(q − q_ref) + ½vᵀW_v v.
struct Energy {
  Eigen::SparseMatrix<double> wq, wv;  ///< symmetric weights
  Eigen::VectorXd q_ref;

  [[nodiscard]] double operator()(const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& v) const
  {
    const Eigen::VectorXd dq = q - q_ref;
    return 0.5 * dq.dot(wq * dq) + 0.5 * v.dot(wv * v);
  }
};

/// One trace column: a name (the CSV header), its SI unit, and how to evaluate it from the
/// state (y, ẏ) of the closed loop at an output time. Models build their column list from
/// the factories below (their declared readings and actuators) plus extras of their own
/// (Morita's Lyapunov function). Evaluated once per output row, never inside the integrator.
struct Column {
  using Value = std::function<double(const dae::ClosedLoopDae&, const Eigen::VectorXd& y, const Eigen::VectorXd& yp)>;
  /// How `value` depends on the state, so that the exact propagator can evaluate the column
  /// on its own state z without forming (y, ẏ) (trace::LinearRows): `affine` in (y, ẏ) for
  /// a fixed disturbance, an `energy` (then `energy` holds it), or `general`.
  enum class Form { general, affine, energy };

  std::string name;
  std::string unit;
  Value value;
  Form form = Form::general;
  std::shared_ptr<const Energy> energy;  ///< for Form::energy
  /// What the column is, for readers other than the DAE (flexsim reference computes the
  /// continuum's value of a reading, a command, a disturbance or the filtered reading).
  struct Source {
    enum class Kind { other, reading, command, disturbance, filtered } kind = Kind::other;
    std::string name;  ///< the reading or actuator
  } source;
};

/// A declared reading, under its own name or `name`. Throws ConfigError if `system` lacks it.
[[nodiscard]] Column reading_column(const dae::MechanicalSystem& system, const std::string& reading,
                                    std::string name = {});
/// Any linear functional of (q, v, v̇, u + d, λ) as a column (affine), e.g. a field value w_h(x).
[[nodiscard]] Column functional_column(std::string name, std::string unit, dae::Functional functional);
/// The controller's command to a declared actuator (without the disturbance).
[[nodiscard]] Column command_column(const dae::MechanicalSystem& system, const std::string& actuator,
                                    std::string name = {});
/// The input disturbance added to a declared actuator's command.
[[nodiscard]] Column disturbance_column(const dae::MechanicalSystem& system, const std::string& actuator,
                                        std::string name = {});
/// The output filter's reading (dae::OutputFilter), `name` in `unit`.
[[nodiscard]] Column filtered_column(std::string name, std::string unit);
/// Constraint row `row` at position (G q) and velocity (G v) level, divided by `scale`.
[[nodiscard]] Column position_residual_column(Eigen::Index row, double scale, std::string name, std::string unit);
[[nodiscard]] Column velocity_residual_column(Eigen::Index row, double scale, std::string name, std::string unit);

/// An energy of the mechanical state (Form::energy), e.g. a Lyapunov function.
[[nodiscard]] Column energy_column(std::string name, std::string unit, Energy energy);

/// Every reading, each actuator's command and disturbance (`<actuator>`,
/// `<actuator>_disturbance`), the filtered reading (`<reading>_filtered`, if filtered), and
/// each constraint's residuals (`constraint_residual`, `velocity_residual`, numbered from the
/// second row on): the layout of a model that declares none of its own.
[[nodiscard]] std::vector<Column> default_columns(const dae::MechanicalSystem& system, const dae::OutputFilter& filter);

/// "t" and the column names: the CSV header.
[[nodiscard]] std::vector<std::string> header(const std::vector<Column>& columns);

/// row = (t, columns at (y, ẏ)); `row` is resized once and then reused.
void evaluate(const std::vector<Column>& columns, const dae::ClosedLoopDae& dae, double t, const Eigen::VectorXd& y,
              const Eigen::VectorXd& yp, std::vector<double>& row);

}  // namespace flexarm::trace
