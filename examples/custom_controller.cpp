// Your own controller on the Morita arm, through the library API only: a PID on the motor
// angle with an integrator state, root-strain feedback and actuator saturation. It writes the
// same CSV trace as `flexsim run`.
//
//   custom_controller [trace.csv]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <flexarm/flexarm.hpp>

namespace {

/// τ = sat(−K_p(θ − θ_d) − K_i∫(θ − θ_d) − K_d θ̇ − K_s(M − M_d) + M_d), |τ| ≤ τ_max.
/// The integrator is the controller's own state x₀, integrated by IDA with the arm.
/// The saturation is a smooth tanh, since the law is evaluated inside the DAE residual.
class SaturatedPid final : public flexarm::control::Controller {
 public:
  SaturatedPid(double theta_d, double moment_d) : theta_d_(theta_d), moment_d_(moment_d) {}

  int n_states() const override { return 1; }

  flexarm::control::Command command(double, const flexarm::control::Measurement& m,
                                    const ConstVector& x) const override
  {
    const double raw = -kp * (m.theta - theta_d_) - ki * x[0] - kd * m.theta_dot -
                       ks * (m.root_moment - moment_d_) + moment_d_;
    return {tau_max * std::tanh(raw / tau_max)};
  }

  void state_rates(double, const flexarm::control::Measurement& m, const ConstVector&,
                   Vector x_dot) const override
  {
    x_dot[0] = m.theta - theta_d_;
  }

  std::string name() const override { return "saturated PID"; }

  double kp = 20, ki = 5, kd = 10, ks = 2, tau_max = 4.0;  // [N·m/rad], [N·m/(rad·s)], ...

 private:
  double theta_d_, moment_d_;
};

}  // namespace

int main(int argc, char** argv)
{
  const std::string out = argc > 1 ? argv[1] : "custom_controller.csv";
  const flexarm::model::MoritaArm arm = flexarm::model::morita2002_arm();  // Section 5

  const auto desired = flexarm::analysis::desired_state(arm, 2.0);
  const auto disc = flexarm::assembly::assemble_morita(arm, 16);
  const auto statics = flexarm::analysis::fe_static_solve(disc, 2.0);
  const SaturatedPid pid(desired.theta_d, desired.root_moment_d);
  flexarm::dae::ClosedLoopDae dae(disc.system, pid, {flexarm::control::Channel::contact_force, 200.0});
  const flexarm::trace::MoritaObserver observer(disc, dae, statics.q, {1.0, 1.0 + pid.ks, pid.kp});

  flexarm::SimulationOptions options;
  options.t_end = 2.0;
  flexarm::trace::CsvWriter csv(out);
  double peak_tau = 0;
  flexarm::simulate(dae, options, [&](double t, const Eigen::VectorXd& y, const Eigen::VectorXd& yp) {
    const flexarm::trace::TraceRow row = observer.row(t, y, yp);
    peak_tau = std::max(peak_tau, std::abs(row.tau));
    csv.write(row);
  });
  csv.commit();
  std::printf("%s: peak |tau| = %.3f N m (limit %.1f), trace %s\n", pid.name().c_str(), peak_tau, pid.tau_max,
              out.c_str());
  return 0;
}
