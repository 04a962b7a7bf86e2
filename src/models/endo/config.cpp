#include "flexarm/models/endo/config.hpp"

#include <cmath>
#include <utility>

#include "flexarm/config/arm_keys.hpp"
#include "flexarm/models/endo/model.hpp"

namespace flexarm::models::endo {

namespace {

using config::non_negative;
using config::positive;

ModelSize size(const ModelSpec& spec) { return config::arm_size(to_arm(dynamic_cast<const Endo&>(spec))); }

std::shared_ptr<const ModelSpec> parse(const config::Section& top)
{
  auto s = std::make_shared<Endo>();
  EndoArm& a = s->arm;

  const config::Section arm =
      top.required("arm", {"length", "mass_per_length", "rotary_inertia_per_length", "youngs_modulus", "shear_modulus",
                           "area", "second_moment_of_area", "shear_coefficient"});
  a.length = config::read_arm_length(arm);
  a.mass_per_length = arm.real("mass_per_length", std::nullopt, positive, "> 0");
  a.rotary_inertia_per_length = arm.real("rotary_inertia_per_length", std::nullopt, positive, "> 0");
  a.youngs_modulus = arm.real("youngs_modulus", std::nullopt, positive, "> 0");
  a.shear_modulus = arm.real("shear_modulus", std::nullopt, positive, "> 0");
  a.area = arm.real("area", std::nullopt, positive, "> 0");
  a.second_moment = arm.real("second_moment_of_area", std::nullopt, positive, "> 0");
  a.shear_coefficient = arm.real("shear_coefficient", std::nullopt, positive, "> 0");
  // The beam's own stiffnesses, as model: arm would take them given directly.
  (void)arm.product({"youngs_modulus", "second_moment_of_area"}, "EI");
  (void)arm.product({"shear_coefficient", "shear_modulus", "area"}, "K = kappa G A");

  const config::Section slider = top.required("slider", {"mass", "drive", "motion"});
  const config::Section motor = top.required("motor", {"inertia", "drive", "motion"});
  const arm::Hub slider_hub = config::read_hub(slider, "mass"), motor_hub = config::read_hub(motor, "inertia");
  a.slider_mass = slider_hub.inertia;
  a.motor_inertia = motor_hub.inertia;
  s->discretization.slider = slider_hub.drive;
  s->discretization.motor = motor_hub.drive;
  a.tip_mass = top.required("tip_body", {"mass"}).real("mass", std::nullopt, non_negative, ">= 0");

  const config::Section contact =
      top.section("contact", config::with_contact_law({"desired_force", "desired_slider_position"}));
  s->desired_force = config::read_force_reference(contact, 100.0).nominal();
  s->desired_slider_position = contact.real("desired_slider_position", 0.1, config::drive, config::drive_range);

  std::vector<std::string> keys{"type", "allow_unproven_gains", "youngs_modulus", "shear_modulus"};
  for (const std::string& k : boundary_gain_keys()) keys.push_back(k);
  const config::Section ctl = top.required("controller", config::with_sampling(keys));
  const std::string type = ctl.choice("type", "", {"boundary", "none"});
  if (type.empty()) ctl.fail("type", "required key is missing (boundary or none)");
  if (type == "none") {
    s->boundary_control = false;
    for (const auto& key : keys)
      if (key != "type" && ctl.has(key)) ctl.fail(key, "controller type none takes no other keys");
  } else {
    for (const auto& [section, drive] :
         {std::pair{&slider, &s->discretization.slider}, std::pair{&motor, &s->discretization.motor}})
      config::require_actuated(*section, *drive,
                               "the boundary controller commands it (slider_force and hub_torque): use drive: "
                               "actuated, or controller.type: none");
    s->gains = read_boundary_gains(ctl, a.slider_mass, a.motor_inertia);
    s->controller_constants.youngs_modulus = ctl.real("youngs_modulus", a.youngs_modulus, positive, "> 0");
    s->controller_constants.shear_modulus = ctl.real("shear_modulus", a.shear_modulus, positive, "> 0");
    // The stiffnesses the controller computes with (its K-hat and EI-hat).
    ctl.derived("youngs_modulus", s->controller_constants.youngs_modulus * a.second_moment,
                "the controller's EI = controller.youngs_modulus x arm.second_moment_of_area");
    ctl.derived("shear_modulus", a.shear_coefficient * s->controller_constants.shear_modulus * a.area,
                "the controller's K = arm.shear_coefficient x controller.shear_modulus x arm.area");
  }

  const config::Section sensors =
      top.section("sensors", config::with_sensor_channels({"cancellation", "force_filter_bandwidth"}, top));
  s->cancellation = config::read_load_sensor(sensors, "cancellation");
  s->force_filter_bandwidth = sensors.real("force_filter_bandwidth", 200.0, positive, "> 0");

  const config::Section disc = top.section("discretization", {"elements", "timoshenko_element", "modes"});
  s->discretization.elements = int(disc.integer("elements", 16, 1, 1000000));
  s->discretization.element = config::read_timoshenko_element(disc);
  // The beam's coordinates besides s and θ; one of them is the contact force's static shape.
  const arm::ArmDofMap dofs = to_arm(*s).dofs();
  const config::ArmReduction r =
      config::read_arm_reduction(top, disc, s->discretization.elements, long(dofs.n_dofs() - dofs.n_hub() - 1));
  s->discretization.modes = r.modes;
  s->discretization.modal_ratio = r.modal_ratio;
  s->discretization.damping = r.damping;
  return s;
}

}  // namespace

std::vector<std::string> boundary_gain_keys()
{
  std::vector<std::string> keys;
  for (int i = 1; i <= 8; ++i) {
    keys.push_back("k" + std::to_string(i));
    keys.push_back("k" + std::to_string(i) + "_tilde");
  }
  return keys;
}

/// k1..k8 (the paper's k_i) or k1_tilde..k8_tilde (k̃_i = M k_i, J k_i), one form for all eight.
BoundaryGains read_boundary_gains(const config::Section& ctl, double slider_mass, double motor_inertia)
{
  std::string suffix;
  BoundaryGains k{};
  bool plain = false, tilde = false;
  for (int i = 1; i <= 8; ++i) {
    plain = plain || ctl.has("k" + std::to_string(i));
    tilde = tilde || ctl.has("k" + std::to_string(i) + "_tilde");
  }
  if (plain && tilde)
    ctl.fail("k1_tilde",
             "give the gains either as k1..k8 (per unit hub mass and inertia) or as k1_tilde..k8_tilde, not both");
  if (!plain && !tilde) ctl.fail("k1", "required gains are missing: k1..k8 (the paper's k_i) or k1_tilde..k8_tilde");
  suffix = tilde ? "_tilde" : "";
  for (int i = 1; i <= 8; ++i) {
    const std::string key = "k" + std::to_string(i) + (tilde ? "_tilde" : "");
    if (!ctl.has(key)) ctl.fail(key, "required key is missing (the boundary controller needs all eight gains)");
    const double value = ctl.real(key, std::nullopt);
    k[std::size_t(i - 1)] = tilde ? value / (i <= 4 ? slider_mass : motor_inertia) : value;
    if (tilde && value != 0.0)
      ctl.derived(key, k[std::size_t(i - 1)],
                  "k" + std::to_string(i) + " = " + ctl.path(key) + " / " +
                      (i <= 4 ? "the slider's mass" : "the motor's inertia"));
  }
  if (!ctl.boolean("allow_unproven_gains", false) && !satisfies_condition_16(k)) {
    const std::string escape = " (Endo et al., Lemma 1: all k_i > 0, k1 k4 > k2 k3, k5 k8 > k6 k7; set "
                               "allow_unproven_gains: true to run anyway)";
    for (int i = 0; i < 8; ++i)
      if (!(k[std::size_t(i)] > 0.0))
        ctl.fail("k" + std::to_string(i + 1) + suffix, "must be > 0 for condition (16)" + escape);
    if (!(k[0] * k[3] > k[1] * k[2]))
      ctl.fail("k4" + suffix, "violates condition (16): k1 k4 > k2 k3 does not hold" + escape);
    ctl.fail("k8" + suffix, "violates condition (16): k5 k8 > k6 k7 does not hold" + escape);
  }
  return k;
}

config::ModelParser config_parser()
{
  return {{"arm", "slider", "motor", "tip_body", "contact", "controller", "sensors", "discretization", "damping"},
          parse,
          size};
}

}  // namespace flexarm::models::endo
