#pragma once
/// @file The extension point for models: a parsed model description (ModelSpec) builds one
/// BuiltModel, which every verb and analysis takes. Nothing after it reads a dof map.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "flexarm/control/controller.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/dae/mechanical_system.hpp"
#include "flexarm/trace/columns.hpp"

namespace flexarm::analysis {
struct FeMesh;
class Continuum;
}

namespace flexarm::models {

/// One quantity of the desired static state, from the model's closed forms and from the FE
/// static solve (flexsim equilibrium prints them side by side).
struct EquilibriumRow {
  std::string key;   ///< JSON key, e.g. "theta_d"
  std::string unit;  ///< SI
  double closed_form = 0.0;
  double fe = 0.0;
};

/// One quantity of the arm's field output (output.field): e.g. w [m] along the arm.
struct FieldQuantity {
  std::string name;  ///< CSV column, e.g. "w", "rotation"
  std::string unit;  ///< SI
};

/// Everything a scenario's model section builds. Movable; the DAE and traces are made from
/// it by reference (dae::ClosedLoopDae(model.system, *model.controller, model.instrument)).
struct BuiltModel {
  std::string name;                                 ///< the config's `model`, e.g. "morita2002"
  std::string discretization;                       ///< for messages, e.g. "N = 16 elements"
  std::string discretization_brief;                 ///< e.g. "N = 16"
  std::string notes;                                ///< one line for the run summary, e.g. the sensor in use
  dae::MechanicalSystem system;                     ///< declares readings and actuators
  std::unique_ptr<control::Controller> controller;  ///< bound to them by name in the DAE
  dae::OutputFilter instrument;                     ///< the low-pass instrument integrated with the model
  Eigen::VectorXd q_static;                         ///< desired equilibrium: coordinates
  Eigen::VectorXd u_static;                         ///< and actuator inputs
  double desired_force = 0.0;                       ///< the contact force the controller aims at [N]
  /// ∂u/∂f_d of the law's constant part, one entry per controller command: the law aiming at
  /// f is `controller` plus (f − desired_force) times this (its targets are linear in f_d), how
  /// a reference trajectory moves it (control::ReferenceLaw). Empty where the law has no target.
  Eigen::VectorXd command_by_desired_force;
  std::vector<trace::Column> columns;      ///< trace layout after `t`
  std::vector<std::string> summary_peaks;  ///< columns whose peak |value| the summary reports
  /// A column that cannot rise while no disturbance acts (a Lyapunov function of the
  /// semi-discrete closed loop: Morita's `lyapunov`); empty: none. run_model stops a run in
  /// which it rises beyond what the tolerances explain (a numerically unstable integration).
  std::string non_increasing;
  /// False where the controller's gains lie outside what its stability proof covers (allowed
  /// by controller.allow_unproven_gains): `non_increasing` is then empty, a rise of V being
  /// the loop's own behaviour rather than a sign of integration error, and the run summary
  /// gives the closed loop's spectral abscissa.
  bool gains_proven = true;
  /// Optional closed-form statics (empty: the model has none).
  std::string equilibrium_heading;  ///< e.g. "desired static state for f_d = 2 N"
  std::string closed_form_label;    ///< e.g. "closed form (16)-(18)"
  std::vector<EquilibriumRow> equilibrium;
  std::vector<std::pair<std::string, long>> equilibrium_counts;  ///< e.g. {"elements", 16}
  /// Optional field output along the arm (empty: none): the quantities, the arm's length
  /// (stations lie in [0, field_length]) and each quantity at x as a functional of `system`'s
  /// coordinates (projected on the modal basis where the arm is modal).
  std::vector<FieldQuantity> field_quantities;
  double field_length = 0.0;
  std::function<dae::Functional(std::size_t quantity, double x)> field_at;
  /// The hub coordinates of `system` (s, θ as the arm has them; they keep their indices in a
  /// modal arm): what `flexsim modes --hub locked` holds, and their names ("slider", "motor").
  std::vector<Eigen::Index> hub_coordinates;
  std::vector<std::string> hub_names;
  /// The FE mesh behind `system` (analysis/modes.hpp: elements, how K's round-off grows with
  /// them, a modal arm's mesh matrices and basis), for `flexsim modes`' round-off bound; null:
  /// `system` is its own mesh, of unknown size.
  std::shared_ptr<const analysis::FeMesh> fe_mesh;
  /// Optional: the model undiscretised (analysis/continuum.hpp; every arm's: models/arm/continuum.hpp),
  /// for `flexsim reference`, `spectrum --exact` and `modes --exact`; null, with the reason in
  /// continuum_unavailable.
  std::shared_ptr<const analysis::Continuum> continuum;
  std::string continuum_unavailable = "the model has no continuum counterpart";
};

/// Where the config keys came from, for messages that name them after parsing (the numerical
/// range checks of a build): "file:line:column: key", "--set key", or the key alone where no
/// config is known.
struct KeyLocations {
  std::function<std::string(const std::string& key)> where;  ///< empty: the key alone
  std::function<bool(const std::string& key)> given;         ///< empty: none is given
  [[nodiscard]] std::string operator()(const std::string& key) const { return where ? where(key) : key; }
  /// Several keys' locations, "; "-separated.
  [[nodiscard]] std::string operator()(const std::vector<std::string>& keys) const
  {
    std::string out;
    for (const auto& key : keys) out += (out.empty() ? "" : "; ") + (*this)(key);
    return out;
  }
  [[nodiscard]] bool has(const std::string& key) const { return given && given(key); }
};

/// A quantity a config parser derived rather than read (EI from arm.section and
/// arm.youngs_modulus, …), for `flexsim validate` and a trace's sidecar to show.
struct DerivedQuantity {
  std::string key;  ///< the key it stands for, e.g. "arm.bending_stiffness"
  double value = 0.0;
  std::string unit;     ///< SI, e.g. "N m^2"
  std::string formula;  ///< how it was derived, e.g. "E I, I = w t^3/12 = 1.33333e-11 m^4"
  std::string unused;   ///< empty, or why the model does not use it (shown for reference), e.g. "torsion is off"
};

/// A model section of a scenario, parsed and checked: plain data that builds the model.
class ModelSpec {
 public:
  virtual ~ModelSpec() = default;
  /// Assembles the system, binds the controller, solves the desired statics. Throws
  /// ConfigError for parameters that the types could not refuse.
  [[nodiscard]] virtual BuiltModel build() const = 0;
  /// The keys' locations in the config this spec was parsed from (config::load_scenario sets them).
  KeyLocations keys;
  /// What the parser derived from the config, in the order it was derived (empty: nothing).
  std::vector<DerivedQuantity> derived;
};

}  // namespace flexarm::models
