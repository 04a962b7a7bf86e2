#include "flexarm/models/modal_arm.hpp"

#include "flexarm/analysis/modes.hpp"
#include "flexarm/analysis/reduction.hpp"
#include "flexarm/error.hpp"

namespace flexarm::models {

ModalArm modal_arm(const dae::MechanicalSystem& full, const std::vector<Eigen::Index>& hub, int modes,
                   double modal_ratio)
{
  ModalArm out;
  out.basis = analysis::craig_bampton_basis(full, hub, modes, Eigen::MatrixXd(full.G).transpose());
  out.system = analysis::project(full, out.basis);
  if (modal_ratio > 0.0) {
    const Eigen::MatrixXd C = Eigen::MatrixXd(out.system.C) + analysis::modal_damping(out.system, hub, modal_ratio);
    out.system.C = C.sparseView();
  }
  return out;
}

std::string describe_discretization(const std::string& elements, Eigen::Index reduced_coordinates, int modes,
                                    double modal_ratio)
{
  std::string s = elements;
  if (modes > 0)
    s += ", reduced to " + std::to_string(reduced_coordinates) + " coordinates (" + std::to_string(modes) + " modes)";
  if (modal_ratio > 0.0) s += ", modal damping ratio " + formatted("%g", modal_ratio);
  return s;
}

}  // namespace flexarm::models
