#pragma once
/// @file Named linear readings of the DAE state: how a model declares its sensors.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace flexarm::dae {

/// Which part of the extended state a Functional term reads.
enum class Part {
  q,          ///< generalised coordinates
  v,          ///< generalised velocities
  a,          ///< generalised accelerations v̇
  input,      ///< applied actuator input u + disturbance, by actuator index
  multiplier  ///< constraint multiplier λ
};

/// A linear functional of (q, v, v̇, applied input, λ): how a sensor reads the state.
struct Functional {
  struct Term {
    Part part;
    Eigen::Index index;
    double coefficient;
  };
  std::vector<Term> terms;

  Functional& add(Part part, Eigen::Index index, double coefficient)
  {
    terms.push_back({part, index, coefficient});
    return *this;
  }
};

/// f at explicit values of its parts: q, v, v̇, the applied input (u + d) and λ. (The DAE
/// reads its own state layout in dae::ClosedLoopDae::read, without copies.)
[[nodiscard]] inline double evaluate(const Functional& f, const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v,
                                     const Eigen::Ref<const Eigen::VectorXd>& a,
                                     const Eigen::Ref<const Eigen::VectorXd>& input,
                                     const Eigen::Ref<const Eigen::VectorXd>& multiplier)
{
  double value = 0.0;
  for (const auto& t : f.terms) {
    switch (t.part) {
      case Part::q: value += t.coefficient * q[t.index]; break;
      case Part::v: value += t.coefficient * v[t.index]; break;
      case Part::a: value += t.coefficient * a[t.index]; break;
      case Part::input: value += t.coefficient * input[t.index]; break;
      case Part::multiplier: value += t.coefficient * multiplier[t.index]; break;
    }
  }
  return value;
}

/// A reading a model declares: a name controllers and traces bind to, its unit, its functional.
struct Reading {
  std::string name;  ///< e.g. "theta"; unique within a model
  std::string unit;  ///< SI, e.g. "rad"
  Functional functional;
};

}  // namespace flexarm::dae
