#pragma once
/// @file The closed loop (mechanical system + controller) as a stabilised index-2 DAE.
#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "flexarm/control/controller.hpp"
#include "flexarm/dae/contact.hpp"
#include "flexarm/dae/output_filter.hpp"
#include "flexarm/dae/mechanical_system.hpp"
#include "flexarm/dae/residual_problem.hpp"

namespace flexarm::dae {

/// Offsets of the blocks of y = [q, v, x, s, u, λ, μ].
struct StateLayout {
  Eigen::Index n_q = 0;            ///< generalised coordinates (and velocities)
  Eigen::Index n_states = 0;       ///< controller states x
  Eigen::Index n_filter = 0;       ///< output-filter states s (0 or 2)
  Eigen::Index n_inputs = 0;       ///< actuator commands u
  Eigen::Index n_constraints = 0;  ///< multipliers λ and μ

  [[nodiscard]] Eigen::Index q() const { return 0; }
  [[nodiscard]] Eigen::Index v() const { return n_q; }
  [[nodiscard]] Eigen::Index x() const { return 2 * n_q; }
  [[nodiscard]] Eigen::Index s() const { return 2 * n_q + n_states; }
  [[nodiscard]] Eigen::Index u() const { return s() + n_filter; }
  [[nodiscard]] Eigen::Index lambda() const { return u() + n_inputs; }
  [[nodiscard]] Eigen::Index mu() const { return lambda() + n_constraints; }
  [[nodiscard]] Eigen::Index size() const { return mu() + n_constraints; }
};

/// Gear–Gupta–Leimkuhler stabilised form of M q̈ + C q̇ + K q = B(u + d) + Gᵀλ, G q = g(t)
/// (g the prescribed hub motions, 0 in the rows of the contact and of locked hubs):
///
///     q̇ − v + Gᵀμ                 = 0      (differential, μ → 0 on exact solutions)
///     M v̇ + C v + K q − B(u + d) − Gᵀλ = 0  (differential)
///     ẋ − g(t, m, x)               = 0      (controller states, differential)
///     u − c(t, m, x)               = 0      (controller output, algebraic)
///     G q − g(t)                   = 0      (position constraint, algebraic)
///     G v − ġ(t)                   = 0      (velocity constraint, algebraic)
///
/// with m the readings the controller binds (linear in q, v, v̇, u + d, λ). An optional output
/// filter adds a second-order Butterworth low-pass of one reading (OutputFilter) as two more
/// differential states s: an instrument integrated with the model, so that its reading is
/// free of the aliasing a filter applied to sampled output would suffer. Both constraint levels are
/// enforced exactly at every step: no drift, no penalty, no Baumgarte parameters. λ, μ and u
/// are algebraic. d is an input disturbance held constant per integration interval.
///
/// A unilateral contact (ContactLaw) switches the contact row c between modes, the size and
/// the Jacobian's pattern staying the same (so KLU's symbolic factorisation survives a
/// switch): closed on a rigid surface, the rows above; open, λ_c = 0 and μ_c = 0; closed on a
/// compliant surface, λ_c + k G_c q + c G_c v = 0 and μ_c = 0 (the surface's push k p + c ṗ,
/// p = G_c q the penetration).

class ClosedLoopDae final : public ResidualProblem {
 public:
  /// Binds the controller's readings and actuators (and the filter's reading) to the
  /// system's by name; a name the system does not declare throws ConfigError. Both
  /// references must outlive the DAE.
  /// A unilateral `contact` needs the system's contact row (MechanicalSystem::contact_row).
  ClosedLoopDae(const MechanicalSystem& system, const control::Controller& controller, const OutputFilter& filter = {},
                const ContactLaw& contact = {});

  /// The filtered channel at y (0 without a filter).
  [[nodiscard]] double filtered(const ConstVector& y) const { return layout_.n_filter > 0 ? y[layout_.s()] : 0.0; }

  [[nodiscard]] const StateLayout& layout() const { return layout_; }
  [[nodiscard]] const MechanicalSystem& system() const { return system_; }
  [[nodiscard]] const control::Controller& controller() const { return controller_; }
  [[nodiscard]] const OutputFilter& filter() const { return filter_; }
  [[nodiscard]] const ContactLaw& contact_law() const { return contact_; }

  /// The contact's mode (always closed for a bilateral contact); set it only between
  /// intervals, then make the state consistent.
  void set_contact_mode(ContactMode mode);
  [[nodiscard]] ContactMode contact_mode() const { return mode_; }
  /// The gap −G_c q [m] (< 0: a penetration), the tip's speed toward the surface G_c v
  /// [m/s] and the contact force −λ_c [N]; 0 where the system has no contact row.
  [[nodiscard]] double gap(const ConstVector& y) const;
  [[nodiscard]] double approach_rate(const ConstVector& y) const;
  [[nodiscard]] double contact_force(const ConstVector& y) const;

  /// Disturbance added to the commands until the next call, one entry per system actuator
  /// (set it only between intervals).
  void set_disturbance(const Eigen::VectorXd& d);
  [[nodiscard]] const Eigen::VectorXd& disturbance() const { return disturbance_; }

  [[nodiscard]] Eigen::Index size() const override { return layout_.size(); }
  void residual(double t, const ConstVector& y, const ConstVector& yp, Vector r) const override;
  [[nodiscard]] const JacobianPattern& jacobian_pattern() const override { return pattern_; }
  void jacobian_values(double t, double cj, const ConstVector& y, const ConstVector& yp, double* values) const override;
  [[nodiscard]] Eigen::VectorXd differential_ids() const override;
  [[nodiscard]] std::string component_name(Eigen::Index i) const override;

  /// A linear reading of (y, ẏ), e.g. one of system().readings.
  [[nodiscard]] double read(const Functional& f, const ConstVector& y, const ConstVector& yp) const;
  /// Reading `k` of system().readings at (y, ẏ).
  [[nodiscard]] double read(Eigen::Index k, const ConstVector& y, const ConstVector& yp) const
  {
    return read(system_.readings[std::size_t(k)].functional, y, yp);
  }
  /// Indices into system().readings of the controller's readings, in its order.
  [[nodiscard]] const std::vector<Eigen::Index>& bound_readings() const { return readings_; }
  /// Indices into system().actuators of the controller's commands, in its order.
  [[nodiscard]] const std::vector<Eigen::Index>& bound_actuators() const { return commands_; }

  /// Completes (y, ẏ) into a consistent state at time t, keeping q, v and x of y:
  /// sets μ = 0, q̇ = v, and solves for v̇, ẋ, u, λ with the acceleration-level constraint
  /// G v̇ = 0. The position and velocity constraints must already hold.
  void make_consistent(double t, Vector y, Vector yp) const;

  /// A consistent start at rest, q = 0, v = 0, x = controller's initial states.
  void initial_state(double t, Vector y, Vector yp) const;

  /// Closed-loop equilibrium (ẏ = 0) with the current disturbance, by Newton on F(t, y, 0).
  [[nodiscard]] Eigen::VectorXd steady_state(double t) const;

  /// ∂F/∂y and ∂F/∂ẏ at (t, y, ẏ), on the pattern of jacobian_pattern().
  void jacobian_parts(double t, const ConstVector& y, const ConstVector& yp, Eigen::SparseMatrix<double>& dF_dy,
                      Eigen::SparseMatrix<double>& dF_dyp) const;

 private:
  struct Entry {  ///< a slot in the value array and how a channel reading moves it
    std::int64_t slot;
    double by_y;
    double by_yp;
  };

  // The constructor's steps, in order (closed_loop_jacobian.cpp has the last and its parts).
  void check_shapes() const;
  void bind_by_name();
  void size_layout();
  void build_jacobian_pattern();
  /// The pattern of the constant entries ∂F/∂y (`y`), ∂F/∂ẏ (`yp`) and the controller rows'
  /// `reserved` ones, fixed, with the constant entries' values on it.
  void fix_pattern(const std::vector<Eigen::Triplet<double>>& y, const std::vector<Eigen::Triplet<double>>& yp,
                   const std::vector<Eigen::Triplet<double>>& reserved);
  /// Where each controller row's entries lie in the value array (reading_entries_, state_slots_).
  void index_controller_slots();

  /// The contact row's λ and μ rows where the mode holds them by a law (open, or a compliant
  /// surface's push) instead of G_c q = G_c v = 0.
  [[nodiscard]] bool contact_by_law() const
  {
    return contact_.unilateral && (mode_ == ContactMode::open || !contact_.surface.rigid());
  }
  /// The controller's readings at (y, ẏ) into m_.
  void measure(const ConstVector& y, const ConstVector& yp) const;
  /// Why a Newton solve (`what`) at t found no solution: what in the loop makes it fail.
  [[nodiscard]] std::string newton_failure(const char* what, double t) const;

  const MechanicalSystem& system_;
  const control::Controller& controller_;
  OutputFilter filter_;
  ContactLaw contact_;
  ContactMode mode_ = ContactMode::closed;
  const Functional* filter_input_ = nullptr;
  StateLayout layout_;
  std::vector<Eigen::Index> readings_;             ///< bound: controller reading j is system reading readings_[j]
  std::vector<Eigen::Index> commands_;             ///< bound: controller command j drives actuator commands_[j]
  std::vector<Eigen::Index> command_of_actuator_;  ///< inverse of commands_, −1: not commanded
  Eigen::VectorXd disturbance_;
  // Scratch for the residual and Jacobian calls, sized once: they allocate nothing.
  mutable Eigen::VectorXd m_, u_, g_;
  mutable control::Linearization lin_;
  JacobianPattern pattern_;
  Eigen::SparseMatrix<double> structure_;  ///< pattern_ as a matrix, values unused
  std::vector<double> values_y_;           ///< constant part of ∂F/∂y, in the current contact mode
  std::vector<double> values_y_closed_;    ///< that part in each mode of a unilateral contact
  std::vector<double> values_y_open_;
  std::vector<double> values_yp_;  ///< constant part of ∂F/∂ẏ
  /// Controller rows (u rows, then x rows): per bound reading and per state, the slots they touch.
  std::vector<std::vector<std::vector<Entry>>> reading_entries_;
  std::vector<std::vector<std::int64_t>> state_slots_;
};

}  // namespace flexarm::dae
