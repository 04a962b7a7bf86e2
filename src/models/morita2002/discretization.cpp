#include "flexarm/models/morita2002/discretization.hpp"

#include <algorithm>
#include <cmath>

#include "flexarm/assembly/scatter.hpp"
#include "flexarm/error.hpp"
#include "flexarm/fe/hermite_beam.hpp"
#include "flexarm/fe/quadratic_torsion_bar.hpp"
#include "flexarm/fe/torsion_bar.hpp"

namespace flexarm::models::morita2002 {

using assembly::add_symmetric;
using assembly::from_triplets;
using assembly::ElementDofs;
using assembly::scatter_add;
using assembly::Triplets;
using dae::Part;

namespace {

template <class Bar>
ElementDofs<Bar> torsion_dofs(const MoritaDofMap& dofs, int e)
{
  if constexpr (Bar::n_nodes == 2) return {dofs.phi(e), dofs.phi(e + 1)};
  else return {dofs.phi(e), dofs.phi_mid(e), dofs.phi(e + 1)};
}

template <class Bar>
MoritaDiscretization assemble(const MoritaArm& arm, const MoritaDofMap& dofs, const RayleighDamping& damping,
                              const MoritaSensors& sensors)
{
  const int n_elements = dofs.n_elements;
  const Eigen::Index n = dofs.n_dofs();
  const Eigen::Index th = MoritaDofMap::theta;
  const int N = n_elements;
  const double L = arm.length, h = dofs.element_length();
  const auto& tip = arm.tip;

  using Beam = fe::HermiteBeam<double>;
  const Beam beam{h, arm.bending_stiffness, arm.mass_per_length};
  const Bar bar{h, arm.torsional_stiffness, arm.torsional_inertia_per_length};
  const Beam::Matrix Mb = beam.mass(), Kb = beam.stiffness();
  const typename Bar::Matrix Mt = bar.mass(), Kt = bar.stiffness();

  Triplets m, k;
  m.reserve(std::size_t(N) * 28 + 8);
  k.reserve(std::size_t(N) * 20);
  for (int e = 0; e < N; ++e) {
    const ElementDofs<Beam> bd{dofs.w(e), dofs.slope(e), dofs.w(e + 1), dofs.slope(e + 1)};
    const ElementDofs<Bar> td = torsion_dofs<Bar>(dofs, e);
    scatter_add<Beam>(m, Mb, bd);
    scatter_add<Beam>(k, Kb, bd);
    scatter_add<Bar>(m, Mt, td);
    scatter_add<Bar>(k, Kt, td);
    // T_arm = ½∫ρ(rθ̇ − ẇ)²: the cross term −θ̇∫ρ r ẇ couples θ with the bending dofs.
    const Beam::Vector coupling = beam.first_moment(dofs.node_position(e));
    for (int i = 0; i < 4; ++i)
      if (bd[i] >= 0) add_symmetric(m, th, bd[i], -coupling(i));
  }
  // Tip body: ½m(Lθ̇ − ẇ_E − e_zφ̇_E)² + ½J_xφ̇_E²; arm rigid rotation ½(ρL³/3)θ̇²; motor ½J_mθ̇².
  const Eigen::Index wE = dofs.w(N), pE = dofs.phi(N);
  const double ez = tip.com_offset;
  add_symmetric(m, th, th, arm.motor_inertia + arm.mass_per_length * L * L * L / 3 + tip.mass * L * L);
  add_symmetric(m, th, wE, -tip.mass * L);
  add_symmetric(m, th, pE, -tip.mass * L * ez);
  add_symmetric(m, wE, wE, tip.mass);
  add_symmetric(m, wE, pE, tip.mass * ez);
  add_symmetric(m, pE, pE, tip.mass * ez * ez + tip.inertia_x);

  MoritaDiscretization out;
  out.arm = arm;
  out.dofs = dofs;
  auto& sys = out.system;
  sys.M = from_triplets(n, n, m);
  sys.K = from_triplets(n, n, k);
  sys.C = rayleigh_damping(n, m, k, th + 1, damping);  // θ is coordinate 0: not damped
  sys.B = Eigen::MatrixXd::Zero(n, 1);
  sys.B(th, 0) = 1.0;
  sys.actuators = {{"hub_torque", "N·m"}};
  Triplets g;
  g.emplace_back(0, th, L);
  g.emplace_back(0, wE, -1.0);
  g.emplace_back(0, pE, -tip.contact_offset);
  sys.G = from_triplets(1, n, g);

  // Readings, in the order traces list them.
  auto reading = [&](const char* name, const char* unit) -> dae::Functional& {
    sys.readings.push_back({name, unit, {}});
    return sys.readings.back().functional;
  };
  reading("theta", "rad").add(Part::q, th, 1.0);
  reading("theta_dot", "rad/s").add(Part::v, th, 1.0);
  reading("contact_force", "N").add(Part::multiplier, 0, -1.0);
  reading("root_moment_gauge", "N·m") = bending_moment_at(out, sensors.gauge_position);
  // Motor balance J_m θ̈ = τ − M_root (eq. (8)).
  reading("root_moment_reaction", "N·m").add(Part::input, 0, 1.0).add(Part::a, th, -arm.motor_inertia);
  // GJ φ'(0) on the first element (its root dof is clamped).
  {
    Eigen::Matrix<double, Bar::n_dofs, 1> d1;
    if constexpr (Bar::n_nodes == 2) d1 = bar.shape_d1();
    else d1 = bar.shape_d1(0.0);
    const ElementDofs<Bar> td = torsion_dofs<Bar>(dofs, 0);
    auto& torsion = reading("torsion_moment", "N·m");
    for (int i = 0; i < Bar::n_dofs; ++i)
      if (td[std::size_t(i)] >= 0) torsion.add(Part::q, td[std::size_t(i)], arm.torsional_stiffness * d1(i));
  }
  reading("w_tip", "m").add(Part::q, wE, 1.0);
  reading("phi_tip", "rad").add(Part::q, pE, 1.0);
  return out;
}

}  // namespace

dae::Functional bending_moment_at(const MoritaDiscretization& disc, double r)
{
  const MoritaDofMap& dofs = disc.dofs;
  const int N = dofs.n_elements;
  const double h = dofs.element_length();
  const fe::HermiteBeam<double> beam{h, disc.arm.bending_stiffness, disc.arm.mass_per_length};
  const int e = std::min(N - 1, int(std::floor(r / h)));
  const fe::HermiteBeam<double>::Vector d2 = beam.shape_d2(r - dofs.node_position(e));
  const Eigen::Index gd[4] = {dofs.w(e), dofs.slope(e), dofs.w(e + 1), dofs.slope(e + 1)};
  dae::Functional f;
  for (int i = 0; i < 4; ++i)
    if (gd[i] >= 0) f.add(Part::q, gd[i], disc.arm.bending_stiffness * d2(i));
  return f;
}

dae::Functional displacement_at(const MoritaDiscretization& disc, double r)
{
  const MoritaDofMap& dofs = disc.dofs;
  const double h = dofs.element_length();
  const fe::HermiteBeam<double> beam{h, disc.arm.bending_stiffness, disc.arm.mass_per_length};
  const int e = std::clamp(int(std::floor(r / h)), 0, dofs.n_elements - 1);
  const fe::HermiteBeam<double>::Vector n = beam.shape(r - dofs.node_position(e));
  const Eigen::Index gd[4] = {dofs.w(e), dofs.slope(e), dofs.w(e + 1), dofs.slope(e + 1)};
  dae::Functional f;
  for (int i = 0; i < 4; ++i)
    if (gd[i] >= 0) f.add(Part::q, gd[i], n(i));
  return f;
}

namespace {

template <class Bar>
dae::Functional torsion_on(const MoritaDiscretization& disc, double r)
{
  const MoritaDofMap& dofs = disc.dofs;
  const double h = dofs.element_length();
  const Bar bar{h, disc.arm.torsional_stiffness, disc.arm.torsional_inertia_per_length};
  const int e = std::clamp(int(std::floor(r / h)), 0, dofs.n_elements - 1);
  const typename Bar::Vector n = bar.shape(r - dofs.node_position(e));
  const ElementDofs<Bar> td = torsion_dofs<Bar>(dofs, e);
  dae::Functional f;
  for (int i = 0; i < Bar::n_dofs; ++i)
    if (td[std::size_t(i)] >= 0) f.add(Part::q, td[std::size_t(i)], n(i));
  return f;
}

}  // namespace

dae::Functional torsion_at(const MoritaDiscretization& disc, double r)
{
  if (disc.dofs.torsion == TorsionElement::linear) return torsion_on<fe::TorsionBar<double>>(disc, r);
  return torsion_on<fe::QuadraticTorsionBar<double>>(disc, r);
}

MoritaDiscretization assemble_morita(const MoritaArm& arm, const MoritaDiscretizationOptions& options,
                                     const MoritaSensors& sensors)
{
  if (options.elements < 1) throw ConfigError("assemble_morita: need at least 1 element");
  if (!(sensors.gauge_position >= 0.0 && sensors.gauge_position <= arm.length))
    throw ConfigError("assemble_morita: the strain gauge must lie on the arm, 0 <= r_g <= L");
  const MoritaDofMap dofs{options.elements, arm.length, options.torsion};
  if (!(options.damping.alpha >= 0.0 && options.damping.beta >= 0.0))
    throw ConfigError("assemble_morita: Rayleigh damping coefficients must be >= 0");
  if (options.torsion == TorsionElement::linear)
    return assemble<fe::TorsionBar<double>>(arm, dofs, options.damping, sensors);
  return assemble<fe::QuadraticTorsionBar<double>>(arm, dofs, options.damping, sensors);
}

}  // namespace flexarm::models::morita2002
