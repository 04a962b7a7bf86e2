#include "flexarm/models/morita2002/config.hpp"

#include "flexarm/config/arm_keys.hpp"
#include "flexarm/models/morita2002/model.hpp"

namespace flexarm::models::morita2002 {

namespace {

ModelSize size(const ModelSpec& spec) { return config::arm_size(to_arm(dynamic_cast<const Morita2002&>(spec))); }

std::shared_ptr<const ModelSpec> parse(const config::Section& top)
{
  using config::non_negative;
  using config::positive;
  auto s = std::make_shared<Morita2002>();

  const config::Section arm =
      top.required("arm", {"length", "mass_per_length", "torsional_inertia_per_length", "bending_stiffness",
                           "torsional_stiffness", "shear_stiffness", "rotary_inertia_per_length"});
  s->arm.length = config::read_arm_length(arm);
  s->arm.mass_per_length = arm.real("mass_per_length", std::nullopt, positive, "> 0");
  s->arm.torsional_inertia_per_length = arm.real("torsional_inertia_per_length", std::nullopt, positive, "> 0");
  s->arm.bending_stiffness = arm.real("bending_stiffness", std::nullopt, positive, "> 0");
  s->arm.torsional_stiffness = arm.real("torsional_stiffness", std::nullopt, positive, "> 0");

  s->arm.motor_inertia = top.required("motor", {"inertia"}).real("inertia", std::nullopt, positive, "> 0");

  const config::Section tip = top.required("tip_body", {"mass", "inertia_x", "com_offset", "contact_offset"});
  s->arm.tip.mass = tip.real("mass", std::nullopt, positive, "> 0");
  s->arm.tip.inertia_x = tip.real("inertia_x", std::nullopt, non_negative, ">= 0");
  s->arm.tip.com_offset = tip.real("com_offset", std::nullopt);
  s->arm.tip.contact_offset = tip.real("contact_offset", std::nullopt);

  const config::Section contact = top.section("contact", config::with_contact_law({"desired_force"}));
  s->desired_force = config::read_force_reference(contact, 2.0).nominal();

  const config::Section ctl =
      top.required("controller", config::with_sampling({"type", "kp", "kd", "ks", "allow_unproven_gains"}));
  const std::string type = ctl.choice("type", "", {"pd", "pds"});
  if (type.empty()) ctl.fail("type", "required key is missing (pd or pds)");
  s->gains = read_pds_gains(ctl, type == "pd");

  const config::Section sensors = top.section(
      "sensors", config::with_sensor_channels({"root_moment", "gauge_position", "force_filter_bandwidth"}, top));
  s->root_moment = config::read_load_sensor(sensors, "root_moment");
  s->sensors.gauge_position = sensors.real("gauge_position", 0.0);
  s->force_filter_bandwidth = sensors.real("force_filter_bandwidth", 200.0, positive, "> 0");
  if (s->sensors.gauge_position < 0 || s->sensors.gauge_position > s->arm.length)
    sensors.fail("gauge_position", "must lie on the arm, 0 <= r_g <= arm.length");

  const config::Section disc =
      top.section("discretization", {"elements", "torsion_element", "modes", "beam", "timoshenko_element"});
  s->discretization.beam = config::read_beam_theory(arm, disc, {"shear_stiffness", "rotary_inertia_per_length"},
                                                    s->discretization.timoshenko);
  if (s->discretization.beam == BeamTheory::timoshenko) {
    if (!arm.has("shear_stiffness"))
      arm.fail("shear_stiffness", "required key is missing (kappa G A, for beam: timoshenko)");
    s->arm.shear_stiffness = arm.real("shear_stiffness", std::nullopt, positive, "> 0");
    s->arm.rotary_inertia_per_length = arm.real("rotary_inertia_per_length", 0.0, non_negative, ">= 0");
  }
  s->discretization.elements = int(disc.integer("elements", 16, 1, 1000000));
  s->discretization.torsion = config::read_torsion_element(disc);
  // At most as many modes as the arm has coordinates besides θ.
  const arm::ArmDofMap dofs = to_arm(*s).dofs();
  const config::ArmReduction r =
      config::read_arm_reduction(top, disc, s->discretization.elements, long(dofs.n_dofs() - dofs.n_hub()));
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
