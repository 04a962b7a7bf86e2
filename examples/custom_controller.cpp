// Your own controller on the Morita arm, through the library API only: a PID on the motor
// angle with an integrator state, root-strain feedback and actuator saturation, continuous
// (integrated by IDA with the arm); then the same law as it would run on a computer, a
// discrete PI at 1 kHz with a hard torque limit, between whose samples the arm is propagated
// exactly. Each writes the same CSV trace as `flexsim run`.
//
//   custom_controller [trace.csv]   (the sampled run beside it: trace_sampled.csv)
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

  // The model's readings and actuators, by name; m and u follow these orders.
  std::vector<std::string> readings() const override { return {"theta", "theta_dot", "root_moment_reaction"}; }
  std::vector<std::string> actuators() const override { return {"hub_torque"}; }
  int n_states() const override { return 1; }

  void command(double, const ConstVector& m, const ConstVector& x, Vector u) const override
  {
    const double raw = -kp * (m[0] - theta_d_) - ki * x[0] - kd * m[1] - ks * (m[2] - moment_d_) + moment_d_;
    u[0] = tau_max * std::tanh(raw / tau_max);
  }

  void state_rates(double, const ConstVector& m, const ConstVector&, Vector x_dot) const override
  {
    x_dot[0] = m[0] - theta_d_;
  }

  std::string name() const override { return "saturated PID"; }

  double kp = 20, ki = 5, kd = 10, ks = 2, tau_max = 4.0;  // [N·m/rad], [N·m/(rad·s)], ...

 private:
  double theta_d_, moment_d_;
};

/// The same law on a computer: at each sample t_k = k T it reads the readings, updates its
/// integrator x ← x + T (θ − θ_d) and commands τ = clamp(…, ±τ_max), held until the next
/// sample. Called once per sample, never inside an integrator: the clamp needs no smoothing.
class SampledPid final : public flexarm::control::SampledController {
 public:
  SampledPid(double theta_d, double moment_d, double period) : theta_d_(theta_d), moment_d_(moment_d), T_(period) {}

  std::vector<std::string> readings() const override { return {"theta", "theta_dot", "root_moment_reaction"}; }
  std::vector<std::string> actuators() const override { return {"hub_torque"}; }
  double sample_period() const override { return T_; }
  int n_states() const override { return 1; }

  void command(double, const ConstVector& m, Vector x, Vector u) const override
  {
    const double raw = -kp * (m[0] - theta_d_) - ki * x[0] - kd * m[1] - ks * (m[2] - moment_d_) + moment_d_;
    u[0] = std::clamp(raw, -tau_max, tau_max);
    x[0] += T_ * (m[0] - theta_d_);  // the integrator's next state
  }

  std::string name() const override { return "sampled PID"; }

  double kp = 20, ki = 5, kd = 10, ks = 2, tau_max = 4.0;

 private:
  double theta_d_, moment_d_, T_;
};

}  // namespace

int main(int argc, char** argv)
{
  namespace morita = flexarm::models::morita2002;
  const std::string out = argc > 1 ? argv[1] : "custom_controller.csv";

  // 1. The Morita model of Section 5 as flexsim builds it (its trace columns included) ...
  morita::Morita2002 spec;  // the paper's arm, N = 16, f_d = 2 N
  flexarm::models::BuiltModel model = spec.build();
  // 2. ... with our controller in place of PD/PDS. The Lyapunov column keeps the PDS weights.
  const auto desired = morita::desired_state(spec.arm, spec.desired_force);
  auto pid = std::make_unique<SaturatedPid>(desired.theta_d, desired.root_moment_d);
  const SaturatedPid& law = *pid;
  model.controller = std::move(pid);

  // 3. Simulate, streaming rows to CSV.
  flexarm::SimulationOptions options;
  options.t_end = 2.0;
  flexarm::trace::CsvWriter csv(out, flexarm::trace::header(model.columns));
  const std::size_t tau = 3;  // t, theta, theta_dot, tau, ...: docs/trace.md
  double peak_tau = 0;
  const auto summary = flexarm::run_model(model, options, [&](const std::vector<double>& row) {
    peak_tau = std::max(peak_tau, std::abs(row[tau]));
    csv.write(row);
  });
  csv.commit();
  std::printf("%s: peak |tau| = %.3f N m (limit %.1f), final contact force %.4f N, wall %.3f s, trace %s\n",
              law.name().c_str(), peak_tau, law.tau_max, summary.final_force, summary.wall_seconds, out.c_str());

  // 4. The law on a computer at 1 kHz: the arm between samples is propagated exactly.
  const SampledPid sampled(desired.theta_d, desired.root_moment_d, 1e-3);
  const std::string sampled_out = out.substr(0, out.rfind(".csv")) + "_sampled.csv";
  flexarm::trace::CsvWriter sampled_csv(sampled_out, flexarm::trace::header(model.columns));
  double sampled_peak = 0;
  const auto sampled_summary = flexarm::run_model(
      model, options,
      [&](const std::vector<double>& row) {
        sampled_peak = std::max(sampled_peak, std::abs(row[tau]));
        sampled_csv.write(row);
      },
      sampled);
  sampled_csv.commit();
  std::printf("%s at 1 kHz: peak |tau| = %.3f N m (limit %.1f), final contact force %.4f N, %s, wall %.3f s, "
              "trace %s\n",
              sampled.name().c_str(), sampled_peak, sampled.tau_max, sampled_summary.final_force,
              sampled_summary.method.c_str(), sampled_summary.wall_seconds, sampled_out.c_str());
  return 0;
}
