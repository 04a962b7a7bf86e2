#include "flexarm/models/morita2002/config.hpp"

#include "flexarm/config/arm_keys.hpp"
#include "flexarm/models/morita2002/model.hpp"

namespace flexarm::models::morita2002 {

namespace {

arm::ArmDofMap dof_map(const Morita2002& s)
{
  return {s.discretization.elements, 1.0, false, true, true, s.discretization.torsion};
}

ModelSize size(const ModelSpec& spec)
{
  const auto& s = dynamic_cast<const Morita2002&>(spec);
  const arm::HubDrive motor;  // actuated
  return config::arm_size(dof_map(s), s.discretization.modes, nullptr, &motor);
}

std::shared_ptr<const ModelSpec> parse(const config::Section& top)
{
  using config::non_negative;
  using config::positive;
  auto s = std::make_shared<Morita2002>();

  const config::Section arm =
      top.section("arm", {"length", "mass_per_length", "torsional_inertia_per_length", "bending_stiffness",
                          "torsional_stiffness", "shear_stiffness", "rotary_inertia_per_length"});
  if (!top.has("arm")) top.fail("arm", "required section is missing");
  s->arm.length = arm.real("length", std::nullopt, positive, "> 0");
  // Element matrices scale like powers of L/N up to the fourth: outside this range they
  // overflow or underflow and the static system becomes singular in floating point.
  if (s->arm.length < 1e-6 || s->arm.length > 1e6)
    arm.fail("length", "must lie in [1e-6, 1e6] m (a flexible arm; the element matrices of a much shorter or "
                       "longer one are not representable in floating point)");
  s->arm.mass_per_length = arm.real("mass_per_length", std::nullopt, positive, "> 0");
  s->arm.torsional_inertia_per_length = arm.real("torsional_inertia_per_length", std::nullopt, positive, "> 0");
  s->arm.bending_stiffness = arm.real("bending_stiffness", std::nullopt, positive, "> 0");
  s->arm.torsional_stiffness = arm.real("torsional_stiffness", std::nullopt, positive, "> 0");

  if (!top.has("motor")) top.fail("motor", "required section is missing");
  const config::Section motor = top.section("motor", {"inertia"});
  s->arm.motor_inertia = motor.real("inertia", std::nullopt, positive, "> 0");

  if (!top.has("tip_body")) top.fail("tip_body", "required section is missing");
  const config::Section tip = top.section("tip_body", {"mass", "inertia_x", "com_offset", "contact_offset"});
  s->arm.tip.mass = tip.real("mass", std::nullopt, positive, "> 0");
  s->arm.tip.inertia_x = tip.real("inertia_x", std::nullopt, non_negative, ">= 0");
  s->arm.tip.com_offset = tip.real("com_offset", std::nullopt);
  s->arm.tip.contact_offset = tip.real("contact_offset", std::nullopt);

  const config::Section contact = top.section("contact", {"desired_force"});
  s->desired_force = contact.real("desired_force", 2.0, config::drive, config::drive_range);

  if (!top.has("controller")) top.fail("controller", "required section is missing");
  const config::Section ctl = top.section("controller", {"type", "kp", "kd", "ks", "allow_unproven_gains"});
  const std::string type = ctl.choice("type", "", {"pd", "pds"});
  if (type.empty()) ctl.fail("type", "required key is missing (pd or pds)");
  s->gains = read_pds_gains(ctl, type == "pd");

  const config::Section sensors = top.section("sensors", {"root_moment", "gauge_position", "force_filter_bandwidth"});
  s->root_moment = sensors.choice("root_moment", "consistent_reaction", {"consistent_reaction", "strain_gauge"}) ==
                           "strain_gauge"
                       ? RootMomentSensor::strain_gauge
                       : RootMomentSensor::consistent_reaction;
  s->sensors.gauge_position = sensors.real("gauge_position", 0.0);
  s->force_filter_bandwidth = sensors.real("force_filter_bandwidth", 200.0, positive, "> 0");
  if (s->sensors.gauge_position < 0 || s->sensors.gauge_position > s->arm.length)
    sensors.fail("gauge_position", "must lie on the arm, 0 <= r_g <= arm.length");

  const config::Section disc =
      top.section("discretization", {"elements", "torsion_element", "modes", "beam", "timoshenko_element"});
  s->discretization.beam = disc.choice("beam", "euler_bernoulli", {"euler_bernoulli", "timoshenko"}) == "timoshenko"
                               ? BeamTheory::timoshenko
                               : BeamTheory::euler_bernoulli;
  if (s->discretization.beam == BeamTheory::timoshenko) {
    if (!arm.has("shear_stiffness"))
      arm.fail("shear_stiffness", "required key is missing (kappa G A, for beam: timoshenko)");
    s->arm.shear_stiffness = arm.real("shear_stiffness", std::nullopt, positive, "> 0");
    s->arm.rotary_inertia_per_length = arm.real("rotary_inertia_per_length", 0.0, non_negative, ">= 0");
    s->discretization.timoshenko = disc.choice("timoshenko_element", "exact", {"exact", "linear"}) == "linear"
                                       ? TimoshenkoVariant::linear
                                       : TimoshenkoVariant::exact;
  } else {
    for (const char* key : {"shear_stiffness", "rotary_inertia_per_length"})
      if (arm.has(key)) arm.fail(key, "belongs to a Timoshenko beam: set discretization.beam: timoshenko or remove it");
    if (disc.has("timoshenko_element"))
      disc.fail("timoshenko_element", "belongs to a Timoshenko beam: set discretization.beam: timoshenko or remove it");
  }
  s->discretization.elements = int(disc.integer("elements", 16, 1, 1000000));
  s->discretization.torsion = disc.choice("torsion_element", "quadratic", {"quadratic", "linear"}) == "linear"
                                  ? TorsionElement::linear
                                  : TorsionElement::quadratic;
  // The arm's coordinates besides θ; one of them is the contact force's static shape.
  const config::ArmReduction r =
      config::read_arm_reduction(top, disc, s->discretization.elements, long(dof_map(*s).n_dofs() - 1));
  s->discretization.modes = r.modes;
  s->discretization.modal_ratio = r.modal_ratio;
  s->discretization.damping = r.damping;
  return s;
}

}  // namespace

PdsGains read_pds_gains(const config::Section& ctl, bool pd)
{
  PdsGains g;
  g.kp = ctl.real("kp", std::nullopt);
  g.kd = ctl.real("kd", std::nullopt);
  g.ks = ctl.real("ks", pd ? std::optional<double>(0.0) : std::nullopt);
  if (pd && g.ks != 0.0) ctl.fail("ks", "a pd controller has no strain feedback: remove ks or use type: pds");
  // The Lyapunov proof's conditions: k₂ = 1 + K_s > 0, k₃ = K_p > 0, k₄ = K_d > 0.
  if (!ctl.boolean("allow_unproven_gains", false)) {
    const char* escape = " for the Lyapunov proof (set allow_unproven_gains: true to run anyway)";
    if (!(g.kp > 0)) ctl.fail("kp", std::string("must be > 0") + escape);
    if (!(g.kd > 0)) ctl.fail("kd", std::string("must be > 0") + escape);
    if (!(1.0 + g.ks > 0)) ctl.fail("ks", std::string("must be > -1 (k2 = 1 + ks > 0)") + escape);
  }
  return g;
}

config::ModelParser config_parser()
{
  return {{"arm", "motor", "tip_body", "contact", "controller", "sensors", "discretization", "damping"}, parse, size};
}

}  // namespace flexarm::models::morita2002
