#include "flexarm/models/arm/discretization.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <type_traits>

#include "flexarm/assembly/scatter.hpp"
#include "flexarm/error.hpp"
#include "flexarm/fe/hermite_beam.hpp"
#include "flexarm/fe/hub_coupling.hpp"
#include "flexarm/fe/quadratic_torsion_bar.hpp"
#include "flexarm/fe/timoshenko_beam.hpp"
#include "flexarm/fe/torsion_bar.hpp"

namespace flexarm::models::arm {

using assembly::add_symmetric;
using assembly::ElementDofs;
using assembly::from_triplets;
using assembly::scatter_add;
using assembly::Triplets;
using dae::Part;

namespace {

/// The torsion element's place when the arm has no torsion.
struct NoTorsion {};

/// An element type, passed to a generic lambda.
template <class Element>
struct Tag {
  using type = Element;
};

/// Calls f(Tag<E>{}) with the bending element E of the beam theory and Timoshenko variant:
/// the one place that maps the options to a beam element type.
template <class F>
decltype(auto) with_beam_element(BeamTheory theory, TimoshenkoVariant variant, F&& f)
{
  if (theory == BeamTheory::euler_bernoulli) return f(Tag<fe::HermiteBeam<double>>{});
  if (variant == TimoshenkoVariant::linear) return f(Tag<fe::TimoshenkoLinearBeam<double>>{});
  return f(Tag<fe::TimoshenkoExactBeam<double>>{});
}

/// Calls f(Tag<E>{}) with the torsion element E of `element`: the one place for torsion.
template <class F>
decltype(auto) with_torsion_element(TorsionElement element, F&& f)
{
  if (element == TorsionElement::linear) return f(Tag<fe::TorsionBar<double>>{});
  return f(Tag<fe::QuadraticTorsionBar<double>>{});
}

fe::BeamSection<double> section_of(const arm::Beam& b)
{
  return {b.bending_stiffness, b.shear_stiffness, b.mass_per_length, b.rotary_inertia_per_length};
}
fe::TorsionSection<double> section_of(const Torsion& t) { return {t.stiffness, t.inertia_per_length}; }

/// The dofs of bending element e: (w, slope) at its two nodes.
template <class Beam>
ElementDofs<Beam> bending_dofs(const ArmDofMap& dofs, int e)
{
  static_assert(fe::is_beam_element_v<Beam> && Beam::n_nodes == 2,
                "the arm's dof map holds (w, slope) at two nodes per bending element");
  return {dofs.w(e), dofs.slope(e), dofs.w(e + 1), dofs.slope(e + 1)};
}

/// The dofs of torsion element e: the twist at its nodes (and its midpoint, on a three-node bar).
template <class Bar>
ElementDofs<Bar> torsion_dofs(const ArmDofMap& dofs, int e)
{
  static_assert(fe::is_torsion_element_v<Bar> && (Bar::n_nodes == 2 || Bar::n_nodes == 3),
                "the arm's dof map holds the twist at the two nodes and, optionally, the midpoint");
  if constexpr (Bar::n_nodes == 2) return {dofs.twist(e), dofs.twist(e + 1)};
  else return {dofs.twist(e), dofs.twist_mid(e), dofs.twist(e + 1)};
}

template <class Element, class Dofs>
dae::Functional on_dofs(const Dofs& d, const typename Element::Vector& shape, Part part = Part::q)
{
  dae::Functional f;
  for (int i = 0; i < Element::n_dofs; ++i)
    if (d[std::size_t(i)] >= 0 && shape(i) != 0.0) f.add(part, d[std::size_t(i)], shape(i));
  return f;
}

/// The hubs' places in the DAE: their actuators' columns of B and their drives' rows of G
/// (-1: none).
struct HubSlots {
  Eigen::Index slider_input = -1, motor_input = -1;
  Eigen::Index slider_row = -1, motor_row = -1;
};

/// The elements' mass and stiffness, with the hubs' coupling to every bending dof:
/// ∫ρ(xθ̇ + ṡ + σẇ)² and ∫ρI(θ̇ + σψ̇)².
template <class Beam, class Bar>
void element_triplets(const ArmDescription& arm, const ArmDofMap& dofs, Triplets& tm, Triplets& tk)
{
  constexpr bool twisting = !std::is_same_v<Bar, NoTorsion>;
  const int N = dofs.n_elements;
  const Eigen::Index s = dofs.s(), th = dofs.theta();
  const double h = dofs.element_length(), sigma = arm.sign();
  const Beam beam{h, section_of(arm.beam)};
  const typename Beam::Matrix Mb = beam.mass(), Kb = beam.stiffness();
  const fe::HubCoupling<Beam> hub(beam);
  tm.reserve(std::size_t(N) * 36 + 24);
  tk.reserve(std::size_t(N) * 25);
  for (int e = 0; e < N; ++e) {
    const ElementDofs<Beam> d = bending_dofs<Beam>(dofs, e);
    scatter_add<Beam>(tm, Mb, d);
    scatter_add<Beam>(tk, Kb, d);
    if constexpr (twisting) {
      const Bar bar{h, section_of(arm.torsion)};
      const ElementDofs<Bar> td = torsion_dofs<Bar>(dofs, e);
      scatter_add<Bar>(tm, bar.mass(), td);
      scatter_add<Bar>(tk, bar.stiffness(), td);
    }
    const typename Beam::Vector by_theta = hub.by_rotation(dofs.node_position(e));
    for (int i = 0; i < Beam::n_dofs; ++i) {
      const Eigen::Index k = d[std::size_t(i)];
      if (k < 0) continue;
      if (s >= 0 && hub.by_translation(i) != 0.0) add_symmetric(tm, s, k, sigma * hub.by_translation(i));
      if (th >= 0 && by_theta(i) != 0.0) add_symmetric(tm, th, k, sigma * by_theta(i));
    }
  }
}

/// Rigid motion of hubs, beam and tip: Mṡ², Jθ̇², ρ∫(xθ̇ + ṡ)², ρI l θ̇², and the tip's
/// m(lθ̇ + ṡ + σ(ẇ_E + e_zφ̇_E))² + J_xφ̇_E².
void rigid_mass_triplets(const ArmDescription& arm, const ArmDofMap& dofs, double rotary_inertia, Triplets& tm)
{
  const Eigen::Index s = dofs.s(), th = dofs.theta(), wE = dofs.w(dofs.n_elements), pE = dofs.twist(dofs.n_elements);
  const double l = arm.beam.length, rho = arm.beam.mass_per_length, sigma = arm.sign();
  const double m = arm.tip.mass, ez = arm.tip.com_offset;
  if (s >= 0) add_symmetric(tm, s, s, arm.slider.inertia + rho * l + m);
  if (s >= 0 && th >= 0) add_symmetric(tm, s, th, rho * l * l / 2 + m * l);
  if (th >= 0) add_symmetric(tm, th, th, arm.motor.inertia + rho * l * l * l / 3 + rotary_inertia * l + m * l * l);
  for (const auto& [hub_dof, arm_length] : {std::pair{s, 1.0}, std::pair{th, l}}) {
    if (hub_dof < 0) continue;
    add_symmetric(tm, hub_dof, wE, sigma * m * arm_length);
    if (pE >= 0) add_symmetric(tm, hub_dof, pE, sigma * m * arm_length * ez);
  }
  add_symmetric(tm, wE, wE, m);
  if (pE >= 0) {
    add_symmetric(tm, wE, pE, m * ez);
    add_symmetric(tm, pE, pE, m * ez * ez + arm.tip.inertia_x);
  }
}

/// Every hub has its actuator, slider first; on a locked or prescribed hub its force goes into
/// the drive's reaction (a controller may still command it).
void add_actuators(const ArmDofMap& dofs, dae::MechanicalSystem& sys, HubSlots& slots)
{
  const Eigen::Index s = dofs.s(), th = dofs.theta();
  sys.B = Eigen::MatrixXd::Zero(dofs.n_dofs(), Eigen::Index(s >= 0) + Eigen::Index(th >= 0));
  if (s >= 0) {
    slots.slider_input = Eigen::Index(sys.actuators.size());
    sys.B(s, slots.slider_input) = 1.0;
    sys.actuators.push_back({"slider_force", "N"});
  }
  if (th >= 0) {
    slots.motor_input = Eigen::Index(sys.actuators.size());
    sys.B(th, slots.motor_input) = 1.0;
    sys.actuators.push_back({"hub_torque", "N·m"});
  }
}

/// Row 0: the tip on the surface (its multiplier is minus the contact force); then one row
/// q_hub = g(t) for each locked or prescribed hub.
void add_constraints(const ArmDescription& arm, const ArmDofMap& dofs, dae::MechanicalSystem& sys, HubSlots& slots)
{
  const Eigen::Index s = dofs.s(), th = dofs.theta(), wE = dofs.w(dofs.n_elements), pE = dofs.twist(dofs.n_elements);
  const double sigma = arm.sign();
  Triplets g;
  if (s >= 0) g.emplace_back(0, s, 1.0);
  if (th >= 0) g.emplace_back(0, th, arm.beam.length);
  g.emplace_back(0, wE, sigma);
  if (pE >= 0 && arm.tip.contact_offset != 0.0) g.emplace_back(0, pE, sigma * arm.tip.contact_offset);
  std::vector<dae::MotionPtr> motions{nullptr};
  for (const auto& [hub_of, coordinate, row] :
       {std::tuple{&arm.slider, s, &slots.slider_row}, std::tuple{&arm.motor, th, &slots.motor_row}}) {
    if (coordinate < 0 || hub_of->drive.drive == Drive::actuated) continue;
    *row = Eigen::Index(motions.size());
    g.emplace_back(*row, coordinate, 1.0);
    motions.push_back(hub_of->drive.drive == Drive::prescribed ? hub_of->drive.motion : dae::hold());
  }
  sys.G = from_triplets(Eigen::Index(motions.size()), dofs.n_dofs(), g);
  if (motions.size() > 1) sys.motions = motions;
  sys.contact_row = 0;
  // The hub coordinates are absolute and the beam's relative to the hub, so a unit hub
  // coordinate alone moves the arm rigidly: the motor where it is free, else the slider.
  if (th >= 0 && arm.motor.drive.drive == Drive::actuated) sys.approach_coordinate = th;
  else if (s >= 0 && arm.slider.drive.drive == Drive::actuated) sys.approach_coordinate = s;
}

/// The readings, in the order of the header's list.
template <class Beam, class Bar>
void add_readings(ArmDiscretization& out, const HubSlots& slots)
{
  const ArmDescription& arm = out.arm;
  const ArmDofMap& dofs = out.dofs;
  const ArmDiscretizationOptions& options = out.options;
  auto& sys = out.system;
  const Eigen::Index s = dofs.s(), th = dofs.theta(), wE = dofs.w(dofs.n_elements), pE = dofs.twist(dofs.n_elements);
  const double h = dofs.element_length(), sigma = arm.sign();
  auto reading = [&](const char* name, const char* unit, dae::Functional f) {
    sys.readings.push_back({name, unit, std::move(f)});
  };
  const Beam beam{h, section_of(arm.beam)};
  const ElementDofs<Beam> root = bending_dofs<Beam>(dofs, 0);
  const typename Beam::Vector shear = beam.shear_force_shape(0.0), moment = beam.moment_shape(0.0);
  if (s >= 0) {
    reading("s", "m", dae::Functional{}.add(Part::q, s, 1.0));
    reading("s_dot", "m/s", dae::Functional{}.add(Part::v, s, 1.0));
  }
  if (th >= 0) {
    reading("theta", "rad", dae::Functional{}.add(Part::q, th, 1.0));
    reading("theta_dot", "rad/s", dae::Functional{}.add(Part::v, th, 1.0));
  }
  reading("contact_force", "N", dae::Functional{}.add(Part::multiplier, 0, -1.0));
  if (options.root_strain_readings) {
    reading("root_shear", "N", on_dofs<Beam>(root, shear));
    reading("root_shear_rate", "N/s", on_dofs<Beam>(root, shear, Part::v));
    reading("root_moment", "N·m", on_dofs<Beam>(root, moment));
    reading("root_moment_rate", "N·m/s", on_dofs<Beam>(root, moment, Part::v));
  }
  if (options.gauge_position) reading("root_moment_gauge", "N·m", bending_moment_at(out, *options.gauge_position));
  // The hubs' own balances M s̈ = F_s + μ_s + σ·(shear), J θ̈ = τ + μ_θ + σ·(moment), read
  // backwards (μ: a locked or prescribed drive's multiplier).
  if (s >= 0) {
    dae::Functional f;
    f.add(Part::a, s, sigma * arm.slider.inertia);
    f.add(Part::input, slots.slider_input, -sigma);
    if (slots.slider_row >= 0) f.add(Part::multiplier, slots.slider_row, -sigma);  // the drive's force
    reading("root_shear_reaction", "N", std::move(f));
  }
  if (th >= 0) {
    dae::Functional f;
    f.add(Part::input, slots.motor_input, -sigma);
    f.add(Part::a, th, sigma * arm.motor.inertia);
    if (slots.motor_row >= 0) f.add(Part::multiplier, slots.motor_row, -sigma);  // the drive's torque
    reading("root_moment_reaction", "N·m", std::move(f));
  }
  if constexpr (!std::is_same_v<Bar, NoTorsion>) {
    const Bar bar{h, section_of(arm.torsion)};
    reading("torsion_moment", "N·m", on_dofs<Bar>(torsion_dofs<Bar>(dofs, 0), bar.torque_shape(0.0)));
  }
  reading("w_tip", "m", dae::Functional{}.add(Part::q, wE, 1.0));
  reading("rotation_tip", "rad", dae::Functional{}.add(Part::q, dofs.slope(dofs.n_elements), 1.0));
  if (pE >= 0) reading("phi_tip", "rad", dae::Functional{}.add(Part::q, pE, 1.0));
  if (slots.slider_row >= 0)
    reading("slider_force_reaction", "N", dae::Functional{}.add(Part::multiplier, slots.slider_row, 1.0));
  if (slots.motor_row >= 0)
    reading("hub_torque_reaction", "N·m", dae::Functional{}.add(Part::multiplier, slots.motor_row, 1.0));
}

template <class Beam, class Bar>
ArmDiscretization assemble(const ArmDescription& arm, const ArmDofMap& dofs, const ArmDiscretizationOptions& options)
{
  const Eigen::Index n = dofs.n_dofs();
  Triplets tm, tk;
  element_triplets<Beam, Bar>(arm, dofs, tm, tk);
  rigid_mass_triplets(arm, dofs, Beam{dofs.element_length(), section_of(arm.beam)}.rotary_inertia(), tm);

  ArmDiscretization out;
  out.arm = arm;
  out.dofs = dofs;
  out.options = options;
  auto& sys = out.system;
  sys.M = from_triplets(n, n, tm);
  sys.K = from_triplets(n, n, tk);
  sys.C = rayleigh_damping(n, tm, tk, dofs.n_hub(), options.damping);  // hubs: not damped
  HubSlots slots;
  add_actuators(dofs, sys, slots);
  add_constraints(arm, dofs, sys, slots);
  add_readings<Beam, Bar>(out, slots);
  return out;
}

enum class Field { displacement, rotation, moment };

template <class Beam>
dae::Functional bending_field(const ArmDiscretization& disc, double x, Field field)
{
  const ArmDofMap& dofs = disc.dofs;
  const double h = dofs.element_length();
  const Beam beam{h, section_of(disc.arm.beam)};
  const int e = std::clamp(int(std::floor(x / h)), 0, dofs.n_elements - 1);
  const double local = x - dofs.node_position(e);
  const typename Beam::Vector shape = field == Field::displacement ? beam.shape(local)
                                      : field == Field::rotation   ? beam.rotation_shape(local)
                                                                   : beam.moment_shape(local);
  return on_dofs<Beam>(bending_dofs<Beam>(dofs, e), shape);
}

void check_station(const ArmDiscretization& disc, double x)
{
  if (!(x >= 0.0 && x <= disc.arm.beam.length))
    throw ConfigError("arm: a field station must lie on the arm, 0 <= x <= l");
}

dae::Functional bending(const ArmDiscretization& disc, double x, Field field)
{
  check_station(disc, x);
  return with_beam_element(disc.arm.beam.theory, disc.options.timoshenko,
                           [&](auto beam) { return bending_field<typename decltype(beam)::type>(disc, x, field); });
}

template <class Bar>
dae::Functional twist_on(const ArmDiscretization& disc, double x)
{
  const ArmDofMap& dofs = disc.dofs;
  const double h = dofs.element_length();
  const Bar bar{h, section_of(disc.arm.torsion)};
  const int e = std::clamp(int(std::floor(x / h)), 0, dofs.n_elements - 1);
  return on_dofs<Bar>(torsion_dofs<Bar>(dofs, e), bar.shape(x - dofs.node_position(e)));
}

}  // namespace

dae::Functional displacement_at(const ArmDiscretization& disc, double x)
{
  return bending(disc, x, Field::displacement);
}
dae::Functional rotation_at(const ArmDiscretization& disc, double x) { return bending(disc, x, Field::rotation); }
dae::Functional bending_moment_at(const ArmDiscretization& disc, double x) { return bending(disc, x, Field::moment); }

dae::Functional twist_at(const ArmDiscretization& disc, double x)
{
  check_station(disc, x);
  if (!disc.dofs.torsion) throw ConfigError("arm: this arm has no torsion");
  return with_torsion_element(disc.dofs.torsion_element,
                              [&](auto bar) { return twist_on<typename decltype(bar)::type>(disc, x); });
}

std::string describe_drives(const ArmDescription& a, bool controlled)
{
  auto one = [controlled](const char* hub, const char* q, const Hub& h) {
    if (!h.present) return std::string("no ") + hub;
    if (h.drive.drive == Drive::actuated) return std::string(hub) + (controlled ? " actuated" : " unactuated");
    if (h.drive.drive == Drive::locked) return std::string(hub) + " locked";
    return std::string(hub) + " " + q + "(t) = " + h.drive.motion->describe();
  };
  return one("slider", "s", a.slider) + ", " + one("motor", "θ", a.motor);
}

std::vector<Eigen::Index> hub_coordinates(const ArmDofMap& dofs)
{
  std::vector<Eigen::Index> hub;
  if (dofs.s() >= 0) hub.push_back(dofs.s());
  if (dofs.theta() >= 0) hub.push_back(dofs.theta());
  return hub;
}

std::vector<std::string> hub_names(const ArmDofMap& dofs)
{
  std::vector<std::string> names;
  if (dofs.s() >= 0) names.emplace_back("slider");
  if (dofs.theta() >= 0) names.emplace_back("motor");
  return names;
}

std::shared_ptr<const analysis::FeMesh> fe_mesh(const ArmDiscretization& disc, const ModalArm* reduced)
{
  auto mesh = std::make_shared<analysis::FeMesh>();
  mesh->elements = disc.options.elements;
  mesh->growth = disc.arm.beam.theory == BeamTheory::euler_bernoulli ? 4 : 2;
  if (reduced) {
    mesh->K = disc.system.K;
    mesh->M = disc.system.M;
    mesh->basis = reduced->basis;
  }
  return mesh;
}

ArmDofMap dof_map(const ArmDescription& arm, const ArmDiscretizationOptions& options)
{
  return {options.elements,  arm.beam.length,     arm.slider.present,
          arm.motor.present, arm.torsion.present, options.torsion};
}

ArmDiscretization assemble_arm(const ArmDescription& arm, const ArmDiscretizationOptions& options)
{
  if (options.elements < 1) throw ConfigError("assemble_arm: need at least 1 element");
  if (options.gauge_position && !(*options.gauge_position >= 0.0 && *options.gauge_position <= arm.beam.length))
    throw ConfigError("assemble_arm: the strain gauge must lie on the arm, 0 <= r_g <= l");
  if (!(options.damping.alpha >= 0.0 && options.damping.beta >= 0.0))
    throw ConfigError("assemble_arm: Rayleigh damping coefficients must be >= 0");
  const bool timoshenko = arm.beam.theory == BeamTheory::timoshenko;
  if (timoshenko && !(arm.beam.shear_stiffness > 0.0 && arm.beam.rotary_inertia_per_length >= 0.0))
    throw ConfigError("assemble_arm: a Timoshenko beam needs shear_stiffness > 0 and rotary_inertia_per_length >= 0");
  for (const Hub* hub : {&arm.slider, &arm.motor})
    if (hub->present && hub->drive.drive == Drive::prescribed && !hub->drive.motion)
      throw ConfigError("assemble_arm: a prescribed hub needs its motion");
  if (!arm.torsion.present && (arm.tip.inertia_x != 0.0 || arm.tip.com_offset != 0.0 || arm.tip.contact_offset != 0.0))
    throw ConfigError("assemble_arm: a tip body with offsets or J_x needs torsion (nothing else turns it)");
  const ArmDofMap dofs = dof_map(arm, options);
  return with_beam_element(arm.beam.theory, options.timoshenko, [&](auto beam) {
    using BeamElement = typename decltype(beam)::type;
    if (!arm.torsion.present) return assemble<BeamElement, NoTorsion>(arm, dofs, options);
    return with_torsion_element(options.torsion, [&](auto bar) {
      return assemble<BeamElement, typename decltype(bar)::type>(arm, dofs, options);
    });
  });
}

}  // namespace flexarm::models::arm
