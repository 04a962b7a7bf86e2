#include "flexarm/models/endo/discretization.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <type_traits>

#include "flexarm/assembly/scatter.hpp"
#include "flexarm/error.hpp"
#include "flexarm/fe/hub_coupling.hpp"
#include "flexarm/fe/timoshenko_beam.hpp"

namespace flexarm::models::endo {

using assembly::add_symmetric;
using assembly::from_triplets;
using assembly::ElementDofs;
using assembly::scatter_add;
using assembly::Triplets;
using dae::Part;

namespace {

template <class Beam>
Beam element_of(const EndoArm& arm, double h)
{
  return Beam{h, {arm.bending_stiffness(), arm.shear_stiffness(), arm.mass_per_length, arm.rotary_inertia_per_length}};
}

template <class Beam>
ElementDofs<Beam> element_dofs(const EndoDofMap& dofs, int e)
{
  return {dofs.w(e), dofs.phi(e), dofs.w(e + 1), dofs.phi(e + 1)};
}

/// Where the element's shear strain is read: the linear element's stiffness sees it only at
/// its midpoint; the exact element's is constant.
template <class Beam>
double shear_point(const Beam& beam)
{
  if constexpr (std::is_same_v<Beam, fe::TimoshenkoLinearBeam<double>>) return beam.length / 2;
  else return 0.0;
}

template <class Beam>
dae::Functional on_element(const EndoDiscretization& disc, int e, const typename Beam::Vector& shape, double scale,
                           Part part = Part::q)
{
  const ElementDofs<Beam> d = element_dofs<Beam>(disc.dofs, e);
  dae::Functional f;
  for (int i = 0; i < Beam::n_dofs; ++i)
    if (d[std::size_t(i)] >= 0 && shape(i) != 0.0) f.add(part, d[std::size_t(i)], scale * shape(i));
  return f;
}

template <class Beam>
EndoDiscretization assemble(const EndoArm& arm, const EndoDofMap& dofs, BeamElement kind, const RayleighDamping& damping,
                            const HubDrive& slider, const HubDrive& motor)
{
  const int N = dofs.n_elements;
  const Eigen::Index n = dofs.n_dofs(), s = EndoDofMap::s, th = EndoDofMap::theta;
  const double l = arm.length, h = dofs.element_length(), rho = arm.mass_per_length;
  const double Irho = arm.rotary_inertia_per_length, m = arm.tip_mass;
  const Beam beam = element_of<Beam>(arm, h);
  const typename Beam::Matrix Me = beam.mass(), Ke = beam.stiffness();
  const fe::HubCoupling<Beam> hub(beam, rho, Irho);
  Triplets tm, tk;
  tm.reserve(std::size_t(N) * 24 + 16);
  tk.reserve(std::size_t(N) * 16);
  for (int e = 0; e < N; ++e) {
    const ElementDofs<Beam> d = element_dofs<Beam>(dofs, e);
    scatter_add<Beam>(tm, Me, d);
    scatter_add<Beam>(tk, Ke, d);
    // ρ∫(xθ̇ + ẇ + ṡ)² and I_ρ∫(θ̇ + φ̇)²: the hub's motion couples with every beam dof.
    const typename Beam::Vector by_theta = hub.by_rotation(dofs.node_position(e));
    for (int i = 0; i < Beam::n_dofs; ++i) {
      if (d[std::size_t(i)] < 0) continue;
      if (hub.by_translation(i) != 0.0) add_symmetric(tm, s, d[std::size_t(i)], hub.by_translation(i));
      if (by_theta(i) != 0.0) add_symmetric(tm, th, d[std::size_t(i)], by_theta(i));
    }
  }
  // Rigid motion of beam, hub and tip mass: Mṡ², Jθ̇², ρ∫(xθ̇ + ṡ)², I_ρ l θ̇², m(lθ̇ + ẇ_N + ṡ)².
  const Eigen::Index wN = dofs.w(N);
  add_symmetric(tm, s, s, arm.slider_mass + rho * l + m);
  add_symmetric(tm, s, th, rho * l * l / 2 + m * l);
  add_symmetric(tm, th, th, arm.motor_inertia + rho * l * l * l / 3 + Irho * l + m * l * l);
  add_symmetric(tm, s, wN, m);
  add_symmetric(tm, th, wN, m * l);
  add_symmetric(tm, wN, wN, m);

  EndoDiscretization out;
  out.arm = arm;
  out.dofs = dofs;
  out.element = kind;
  auto& sys = out.system;
  sys.M = from_triplets(n, n, tm);
  sys.K = from_triplets(n, n, tk);
  sys.C = rayleigh_damping(n, tm, tk, th + 1, damping);  // s and θ: not damped
  sys.B = Eigen::MatrixXd::Zero(n, 2);
  sys.B(s, 0) = 1.0;
  sys.B(th, 1) = 1.0;
  sys.actuators = {{"slider_force", "N"}, {"hub_torque", "N·m"}};
  Triplets g;
  g.emplace_back(0, s, 1.0);
  g.emplace_back(0, th, l);
  g.emplace_back(0, wN, 1.0);
  // Locked and prescribed hubs: one row each, q_hub = g(t).
  std::vector<dae::MotionPtr> motions{nullptr};
  Eigen::Index slider_row = -1, motor_row = -1;
  for (const auto& [drive, coordinate, row] :
       {std::tuple{&slider, s, &slider_row}, std::tuple{&motor, th, &motor_row}}) {
    if (drive->drive == Drive::actuated) continue;
    *row = Eigen::Index(motions.size());
    g.emplace_back(*row, coordinate, 1.0);
    motions.push_back(drive->drive == Drive::prescribed ? drive->motion : dae::hold());
  }
  sys.G = from_triplets(Eigen::Index(motions.size()), n, g);
  if (motions.size() > 1) sys.motions = motions;

  auto reading = [&](const char* name, const char* unit, dae::Functional f) {
    sys.readings.push_back({name, unit, std::move(f)});
  };
  const double K = arm.shear_stiffness(), EI = arm.bending_stiffness();
  const typename Beam::Vector shear = beam.shear_shape(shear_point(beam)), curvature = beam.curvature_shape(0.0);
  reading("s", "m", dae::Functional{}.add(Part::q, s, 1.0));
  reading("s_dot", "m/s", dae::Functional{}.add(Part::v, s, 1.0));
  reading("theta", "rad", dae::Functional{}.add(Part::q, th, 1.0));
  reading("theta_dot", "rad/s", dae::Functional{}.add(Part::v, th, 1.0));
  reading("contact_force", "N", dae::Functional{}.add(Part::multiplier, 0, -1.0));
  reading("root_shear", "N", on_element<Beam>(out, 0, shear, K));
  reading("root_shear_rate", "N/s", on_element<Beam>(out, 0, shear, K, Part::v));
  reading("root_moment", "N·m", on_element<Beam>(out, 0, curvature, EI));
  reading("root_moment_rate", "N·m/s", on_element<Beam>(out, 0, curvature, EI, Part::v));
  // The hubs' own balances M s̈ = F_s + Kw'(0), J θ̈ = τ_m + EIφ'(0) (eq. (1)), read backwards.
  reading("root_shear_reaction", "N",
          dae::Functional{}.add(Part::a, s, arm.slider_mass).add(Part::input, 0, -1.0));
  reading("root_moment_reaction", "N·m",
          dae::Functional{}.add(Part::a, th, arm.motor_inertia).add(Part::input, 1, -1.0));
  reading("w_tip", "m", dae::Functional{}.add(Part::q, wN, 1.0));
  reading("rotation_tip", "rad", dae::Functional{}.add(Part::q, dofs.phi(N), 1.0));
  if (slider_row >= 0) reading("slider_force_reaction", "N", dae::Functional{}.add(Part::multiplier, slider_row, 1.0));
  if (motor_row >= 0) reading("hub_torque_reaction", "N·m", dae::Functional{}.add(Part::multiplier, motor_row, 1.0));
  return out;
}

template <class Beam>
dae::Functional field_at(const EndoDiscretization& disc, double x, bool rotation)
{
  const EndoDofMap& dofs = disc.dofs;
  const double h = dofs.element_length();
  const int e = std::clamp(int(std::floor(x / h)), 0, dofs.n_elements - 1);
  const Beam beam = element_of<Beam>(disc.arm, h);
  const double local = x - dofs.node_position(e);
  return on_element<Beam>(disc, e, rotation ? beam.rotation_shape(local) : beam.shape(local), 1.0);
}

dae::Functional field(const EndoDiscretization& disc, double x, bool rotation)
{
  if (!(x >= 0.0 && x <= disc.arm.length)) throw ConfigError("endo: a field station must lie on the arm, 0 <= x <= l");
  if (disc.element == BeamElement::linear) return field_at<fe::TimoshenkoLinearBeam<double>>(disc, x, rotation);
  return field_at<fe::TimoshenkoExactBeam<double>>(disc, x, rotation);
}

}  // namespace

dae::Functional displacement_at(const EndoDiscretization& disc, double x) { return field(disc, x, false); }
dae::Functional rotation_at(const EndoDiscretization& disc, double x) { return field(disc, x, true); }

EndoDiscretization assemble_endo(const EndoArm& arm, const EndoDiscretizationOptions& options)
{
  if (options.elements < 1) throw ConfigError("assemble_endo: need at least 1 element");
  if (!(options.damping.alpha >= 0.0 && options.damping.beta >= 0.0))
    throw ConfigError("assemble_endo: Rayleigh damping coefficients must be >= 0");
  for (const HubDrive* d : {&options.slider, &options.motor})
    if (d->drive == Drive::prescribed && !d->motion) throw ConfigError("assemble_endo: a prescribed hub needs its motion");
  const EndoDofMap dofs{options.elements, arm.length};
  if (options.element == BeamElement::linear)
    return assemble<fe::TimoshenkoLinearBeam<double>>(arm, dofs, options.element, options.damping, options.slider,
                                                      options.motor);
  return assemble<fe::TimoshenkoExactBeam<double>>(arm, dofs, options.element, options.damping, options.slider,
                                                   options.motor);
}

}  // namespace flexarm::models::endo
