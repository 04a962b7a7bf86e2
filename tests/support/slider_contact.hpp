#pragma once
// A second model, written only against flexarm's public extension points (the proof that a
// new model is an addition): a slider of mass M driven by a force F, with a rigid link whose
// tip presses a plate of mass m_w held by a spring k_w. Coordinates q = (s, y); the tip stays
// on the plate, s − y = 0, with multiplier λ; the contact force f = −λ pushes the plate:
//   M s̈ = F + λ,   m_w ÿ + k_w y = −λ.
// Controller: F = −k_p(s − s_d) − k_d ṡ + f_d, s_d = f_d/k_w (the plate's static deflection).
// Config sections: slider {mass}, plate {mass, stiffness}, controller {kp, kd}, contact
// {desired_force}.
#include <cmath>
#include <memory>

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/analysis/statics.hpp"
#include "flexarm/models/model.hpp"

namespace test_support::slider_contact {

struct Parameters {
  double slider_mass = 2.0;        ///< M [kg]
  double plate_mass = 0.5;         ///< m_w [kg]
  double plate_stiffness = 800.0;  ///< k_w [N/m]
};

/// M = diag(M, m_w), K = diag(0, k_w), B = e_s, G = [1, −1]; readings s, s_dot,
/// contact_force, plate_force (k_w y); actuator slider_force.
inline flexarm::dae::MechanicalSystem assemble(const Parameters& p)
{
  using flexarm::dae::Part;
  flexarm::dae::MechanicalSystem S;
  std::vector<Eigen::Triplet<double>> m{{0, 0, p.slider_mass}, {1, 1, p.plate_mass}}, k{{1, 1, p.plate_stiffness}},
      g{{0, 0, 1.0}, {0, 1, -1.0}};
  S.M.resize(2, 2);
  S.M.setFromTriplets(m.begin(), m.end());
  S.K.resize(2, 2);
  S.K.setFromTriplets(k.begin(), k.end());
  S.G.resize(1, 2);
  S.G.setFromTriplets(g.begin(), g.end());
  S.B = Eigen::MatrixXd::Zero(2, 1);
  S.B(0, 0) = 1.0;
  S.actuators = {{"slider_force", "N"}};
  S.readings.push_back({"s", "m", {}});
  S.readings.back().functional.add(Part::q, 0, 1.0);
  S.readings.push_back({"s_dot", "m/s", {}});
  S.readings.back().functional.add(Part::v, 0, 1.0);
  S.readings.push_back({"contact_force", "N", {}});
  S.readings.back().functional.add(Part::multiplier, 0, -1.0);
  S.readings.push_back({"plate_force", "N", {}});
  S.readings.back().functional.add(Part::q, 1, p.plate_stiffness);
  return S;
}

class PdForce final : public flexarm::control::Controller {
 public:
  PdForce(double kp, double kd, double s_d, double f_d) : kp_(kp), kd_(kd), s_d_(s_d), f_d_(f_d) {}
  std::vector<std::string> readings() const override { return {"s", "s_dot"}; }
  std::vector<std::string> actuators() const override { return {"slider_force"}; }
  void command(double, const ConstVector& m, const ConstVector&, Vector u) const override
  {
    u[0] = -kp_ * (m[0] - s_d_) - kd_ * m[1] + f_d_;
  }
  void linearize(double, const ConstVector&, const ConstVector&, flexarm::control::Linearization& lin) const override
  {
    lin.command_by_reading(0, 0) = -kp_;  // exact: the analyses take it as the law itself
    lin.command_by_reading(0, 1) = -kd_;
  }
  bool is_linear() const override { return true; }
  std::string name() const override { return "PD force"; }

 private:
  double kp_, kd_, s_d_, f_d_;
};

struct SliderContact final : flexarm::models::ModelSpec {
  Parameters parameters;
  double kp = 200.0, kd = 40.0;  // [N/m], [N·s/m]
  double desired_force = 10.0;   // f_d [N]
  double filter_bandwidth = 100.0;

  flexarm::models::BuiltModel build() const override
  {
    flexarm::models::BuiltModel m;
    m.name = "slider_contact";
    m.discretization = "2 coordinates";
    m.discretization_brief = "rigid";
    m.system = assemble(parameters);
    const double s_d = desired_force / parameters.plate_stiffness;
    m.controller = std::make_unique<PdForce>(kp, kd, s_d, desired_force);
    m.instrument = {"contact_force", filter_bandwidth};
    const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(1, -desired_force);
    const auto fe = flexarm::analysis::static_solve(m.system, lambda, {0});
    m.q_static = fe.q;
    m.u_static = fe.u;
    m.desired_force = desired_force;
    m.columns = flexarm::trace::default_columns(m.system, m.instrument);
    const double k_w = parameters.plate_stiffness;  // an extra column: the plate spring's energy
    m.columns.push_back(
        {"plate_energy",
         "J",
         [k_w](const flexarm::dae::ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd&) {
           return 0.5 * k_w * y[dae.layout().q() + 1] * y[dae.layout().q() + 1];
         },
         flexarm::trace::Column::Form::general,
         nullptr,
         {}});  // left general: LinearRows' fallback
    m.summary_peaks = {"plate_force"};
    m.equilibrium_heading = "static state for f_d = " + std::to_string(desired_force) + " N";
    m.closed_form_label = "s_d = f_d/k_w";
    m.equilibrium = {{"s_d", "m", s_d, fe.q[0]}, {"slider_force_d", "N", desired_force, fe.u[0]}};
    return m;
  }
};

/// The closed loop's response from rest, in closed form: it reduces to
/// (M + m_w) s̈ + k_d ṡ + (k_w + k_p) s = (k_w + k_p) s_d, an underdamped oscillator:
/// s = s_d (1 − e^{−σt}(cos ω_d t + σ/ω_d sin ω_d t)), σ = k_d/(2(M + m_w)),
/// ω_n² = (k_w + k_p)/(M + m_w), ω_d² = ω_n² − σ² (> 0); the contact force is
/// f = k_w s + m_w s̈ from the plate's equation.
struct ClosedForm {
  double sigma, omega_n, omega_d, s_d, k_w, m_w;
  explicit ClosedForm(const SliderContact& m)
  {
    const auto& p = m.parameters;
    sigma = m.kd / (2 * (p.slider_mass + p.plate_mass));
    omega_n = std::sqrt((p.plate_stiffness + m.kp) / (p.slider_mass + p.plate_mass));
    omega_d = std::sqrt(omega_n * omega_n - sigma * sigma);
    s_d = m.desired_force / p.plate_stiffness;
    k_w = p.plate_stiffness;
    m_w = p.plate_mass;
  }
  /// sin(ω_d t)/ω_d without cancellation as ω_d → 0 (near critical damping).
  double sinc(double t) const
  {
    const double x = omega_d * t;
    return std::abs(x) < 1e-4 ? t * (1 - x * x / 6) : std::sin(x) / omega_d;
  }
  double s(double t) const { return s_d * (1 - std::exp(-sigma * t) * (std::cos(omega_d * t) + sigma * sinc(t))); }
  double s_ddot(double t) const
  {
    return s_d * omega_n * omega_n * std::exp(-sigma * t) * (std::cos(omega_d * t) - sigma * sinc(t));
  }
  double force(double t) const { return k_w * s(t) + m_w * s_ddot(t); }
};

/// The parser a ModelTable entry needs.
inline flexarm::config::ModelParser parser()
{
  return {{"slider", "plate", "controller", "contact"}, [](const flexarm::config::Section& top) {
            using flexarm::config::positive;
            auto s = std::make_shared<SliderContact>();
            s->parameters.slider_mass = top.section("slider", {"mass"}).real("mass", std::nullopt, positive, "> 0");
            const auto plate = top.section("plate", {"mass", "stiffness"});
            s->parameters.plate_mass = plate.real("mass", std::nullopt, positive, "> 0");
            s->parameters.plate_stiffness = plate.real("stiffness", std::nullopt, positive, "> 0");
            const auto ctl = top.section("controller", {"kp", "kd"});
            s->kp = ctl.real("kp", 200.0, positive, "> 0");
            s->kd = ctl.real("kd", 40.0, positive, "> 0");
            s->desired_force = top.section("contact", {"desired_force"}).real("desired_force", 10.0);
            return std::shared_ptr<const flexarm::models::ModelSpec>(s);
          }};
}

}  // namespace test_support::slider_contact
