#include "flexarm/models/morita2002/discretization.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "flexarm/assembly/scatter.hpp"
#include "flexarm/error.hpp"
#include "flexarm/fe/hermite_beam.hpp"
#include "flexarm/fe/hub_coupling.hpp"
#include "flexarm/fe/timoshenko_beam.hpp"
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

/// The bending element of the arm: Hermite (Euler–Bernoulli) or Timoshenko, same dof layout.
template <class Beam>
Beam bending_element(const MoritaArm& arm, double h)
{
  if constexpr (std::is_same_v<Beam, fe::HermiteBeam<double>>) return Beam{h, arm.bending_stiffness, arm.mass_per_length};
  else
    return Beam{h, {arm.bending_stiffness, arm.shear_stiffness, arm.mass_per_length, arm.rotary_inertia_per_length}};
}

/// EI × the curvature shape functions at x: w'' (Hermite) or ψ' (Timoshenko).
template <class Beam>
typename Beam::Vector bending_curvature(const Beam& beam, double x)
{
  if constexpr (std::is_same_v<Beam, fe::HermiteBeam<double>>) return beam.shape_d2(x);
  else return beam.curvature_shape(x);
}

template <class Bar, class Beam>
MoritaDiscretization assemble(const MoritaArm& arm, const MoritaDofMap& dofs, const RayleighDamping& damping,
                              const MoritaSensors& sensors, BeamTheory theory, TimoshenkoVariant variant)
{
  const int n_elements = dofs.n_elements;
  const Eigen::Index n = dofs.n_dofs();
  const Eigen::Index th = MoritaDofMap::theta;
  const int N = n_elements;
  const double L = arm.length, h = dofs.element_length();
  const auto& tip = arm.tip;

  const Beam beam = bending_element<Beam>(arm, h);
  const Bar bar{h, arm.torsional_stiffness, arm.torsional_inertia_per_length};
  const typename Beam::Matrix Mb = beam.mass(), Kb = beam.stiffness();
  const double rotary = theory == BeamTheory::timoshenko ? arm.rotary_inertia_per_length : 0.0;
  const fe::HubCoupling<Beam> hub(beam, arm.mass_per_length, rotary);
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
    // T_arm = ½∫ρ(rθ̇ − ẇ)² (+ ½∫ρI(θ̇ − ψ̇)² on a Timoshenko beam): the cross terms
    // −θ̇∫ρ r ẇ (− θ̇∫ρI ψ̇) couple θ with the bending dofs.
    const typename Beam::Vector coupling = hub.by_rotation(dofs.node_position(e));
    for (int i = 0; i < 4; ++i)
      if (bd[i] >= 0) add_symmetric(m, th, bd[i], -coupling(i));
  }
  // Tip body: ½m(Lθ̇ − ẇ_E − e_zφ̇_E)² + ½J_xφ̇_E²; arm rigid rotation ½(ρL³/3)θ̇²; motor ½J_mθ̇².
  const Eigen::Index wE = dofs.w(N), pE = dofs.phi(N);
  const double ez = tip.com_offset;
  add_symmetric(m, th, th, arm.motor_inertia + arm.mass_per_length * L * L * L / 3 + rotary * L + tip.mass * L * L);
  add_symmetric(m, th, wE, -tip.mass * L);
  add_symmetric(m, th, pE, -tip.mass * L * ez);
  add_symmetric(m, wE, wE, tip.mass);
  add_symmetric(m, wE, pE, tip.mass * ez);
  add_symmetric(m, pE, pE, tip.mass * ez * ez + tip.inertia_x);

  MoritaDiscretization out;
  out.arm = arm;
  out.dofs = dofs;
  out.beam = theory;
  out.timoshenko = variant;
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

namespace {

/// `scale` × the element's `shape`-functions at r (w: displacement, else EI × curvature).
template <class Beam>
dae::Functional bending_at(const MoritaDiscretization& disc, double r, bool curvature)
{
  const MoritaDofMap& dofs = disc.dofs;
  const double h = dofs.element_length();
  const Beam beam = bending_element<Beam>(disc.arm, h);
  const int e = std::clamp(int(std::floor(r / h)), 0, dofs.n_elements - 1);
  const double x = r - dofs.node_position(e);
  const typename Beam::Vector n = curvature ? typename Beam::Vector(disc.arm.bending_stiffness * bending_curvature(beam, x))
                                            : beam.shape(x);
  const Eigen::Index gd[4] = {dofs.w(e), dofs.slope(e), dofs.w(e + 1), dofs.slope(e + 1)};
  dae::Functional f;
  for (int i = 0; i < 4; ++i)
    if (gd[i] >= 0) f.add(Part::q, gd[i], n(i));
  return f;
}

dae::Functional bending(const MoritaDiscretization& disc, double r, bool curvature)
{
  if (disc.beam == BeamTheory::euler_bernoulli) return bending_at<fe::HermiteBeam<double>>(disc, r, curvature);
  if (disc.timoshenko == TimoshenkoVariant::linear) return bending_at<fe::TimoshenkoLinearBeam<double>>(disc, r, curvature);
  return bending_at<fe::TimoshenkoExactBeam<double>>(disc, r, curvature);
}

}  // namespace

dae::Functional bending_moment_at(const MoritaDiscretization& disc, double r) { return bending(disc, r, true); }

dae::Functional displacement_at(const MoritaDiscretization& disc, double r) { return bending(disc, r, false); }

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
  if (options.beam == BeamTheory::timoshenko && !(arm.shear_stiffness > 0.0 && arm.rotary_inertia_per_length >= 0.0))
    throw ConfigError("assemble_morita: a Timoshenko beam needs shear_stiffness > 0 and rotary_inertia_per_length >= 0");
  using fe::HermiteBeam, fe::TimoshenkoExactBeam, fe::TimoshenkoLinearBeam, fe::TorsionBar, fe::QuadraticTorsionBar;
  const bool linear_torsion = options.torsion == TorsionElement::linear;
  const auto with = [&](auto bar, auto beam) {
    return assemble<decltype(bar), decltype(beam)>(arm, dofs, options.damping, sensors, options.beam, options.timoshenko);
  };
  if (options.beam == BeamTheory::euler_bernoulli)
    return linear_torsion ? with(TorsionBar<double>{}, HermiteBeam<double>{}) : with(QuadraticTorsionBar<double>{}, HermiteBeam<double>{});
  if (options.timoshenko == TimoshenkoVariant::linear)
    return linear_torsion ? with(TorsionBar<double>{}, TimoshenkoLinearBeam<double>{})
                          : with(QuadraticTorsionBar<double>{}, TimoshenkoLinearBeam<double>{});
  return linear_torsion ? with(TorsionBar<double>{}, TimoshenkoExactBeam<double>{})
                        : with(QuadraticTorsionBar<double>{}, TimoshenkoExactBeam<double>{});
}

}  // namespace flexarm::models::morita2002
