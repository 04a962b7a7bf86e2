#include "flexarm/models/arm_options.hpp"

#include <cstdio>

#include "flexarm/analysis/modes.hpp"
#include "flexarm/analysis/reduction.hpp"

namespace flexarm::models {

Eigen::SparseMatrix<double> rayleigh_damping(Eigen::Index n, const assembly::Triplets& mass,
                                             const assembly::Triplets& stiffness, Eigen::Index first_elastic,
                                             const RayleighDamping& damping)
{
  assembly::Triplets c;
  if (damping.alpha != 0.0 || damping.beta != 0.0) {
    c.reserve(mass.size() + stiffness.size());
    for (const auto& e : mass)
      if (e.row() >= first_elastic && e.col() >= first_elastic)
        c.emplace_back(e.row(), e.col(), damping.alpha * e.value());
    for (const auto& e : stiffness) c.emplace_back(e.row(), e.col(), damping.beta * e.value());
  }
  return assembly::from_triplets(n, n, c);
}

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
  if (modal_ratio > 0.0) s += ", modal damping ratio " + format_number("%g", modal_ratio);
  return s;
}

std::string format_number(const char* fmt, double value)
{
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, value);
  return buffer;
}

}  // namespace flexarm::models
