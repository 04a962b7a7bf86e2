#pragma once
// A control law written in Python (a flexarm.Controller) as the C++ law the run calls: sampled
// (control::SampledController, called once per sample) or, opted into, continuous
// (control::Controller, called from IDA's residual). Each call takes the GIL, hands the
// readings over as a NumPy array and checks what comes back; the run itself holds no GIL.
// A Python exception raised in command() leaves as pybind11::error_already_set, through the
// run, to the module's run(), which keeps the rows so far on it.
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "flexarm/control/controller.hpp"
#include "flexarm/control/sampled_controller.hpp"

namespace flexarm::python {

/// What the run takes from a flexarm.Controller, read once (with the GIL) before it starts.
class PythonLaw {
 public:
  /// `law`'s readings, actuators and name, its command method; `sample_period` is the period
  /// the run uses (0 for a continuous law). Throws ConfigError on names that are not strings
  /// or an empty list of actuators.
  PythonLaw(pybind11::object law, double sample_period);
  /// command(t, m) called with the GIL taken: u from the sequence it returns (or a number, for
  /// one actuator). Throws SolverError at t for a length that is not the actuators' or a value
  /// that is not a finite number.
  void command(double t, const Eigen::Ref<const Eigen::VectorXd>& m, Eigen::Ref<Eigen::VectorXd> u) const;

  std::vector<std::string> readings, actuators;
  std::string name;
  double period = 0.0;

 private:
  pybind11::object law_, command_;
};

/// The law sampled (its own state is the Python object's; no discrete states here).
class PythonSampledLaw final : public control::SampledController {
 public:
  explicit PythonSampledLaw(const PythonLaw& law) : law_(law) {}
  [[nodiscard]] std::vector<std::string> readings() const override { return law_.readings; }
  [[nodiscard]] std::vector<std::string> actuators() const override { return law_.actuators; }
  [[nodiscard]] double sample_period() const override { return law_.period; }
  void command(double t_k, const ConstVector& m, Vector, Vector u) const override { law_.command(t_k, m, u); }
  [[nodiscard]] std::string name() const override { return law_.name; }

 private:
  const PythonLaw& law_;
};

/// The law as a continuous one: u = command(t, m), which must then be a pure function of
/// (t, m), continuous in m. Its Newton matrix comes from forward differences (one call per
/// reading more per Jacobian).
class PythonContinuousLaw final : public control::Controller {
 public:
  explicit PythonContinuousLaw(const PythonLaw& law) : law_(law) {}
  [[nodiscard]] std::vector<std::string> readings() const override { return law_.readings; }
  [[nodiscard]] std::vector<std::string> actuators() const override { return law_.actuators; }
  void command(double t, const ConstVector& m, const ConstVector&, Vector u) const override { law_.command(t, m, u); }
  [[nodiscard]] std::string name() const override { return law_.name; }

 private:
  const PythonLaw& law_;
};

}  // namespace flexarm::python
