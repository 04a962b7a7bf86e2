#include "flexarm/models/arm/config.hpp"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "flexarm/config/arm_keys.hpp"
#include "flexarm/models/arm/cross_section.hpp"
#include "flexarm/models/arm/model.hpp"
#include "flexarm/models/endo/config.hpp"
#include "flexarm/models/morita2002/config.hpp"

namespace flexarm::models::arm {

namespace {

using config::non_negative;
using config::positive;

/// A stiffness given directly (`direct`) or as the product of its factors, not both.
double stiffness(const config::Section& arm, const char* direct, const std::vector<std::string>& factors,
                 const char* what)
{
  bool any_factor = false;
  for (const auto& f : factors) any_factor = any_factor || arm.has(f);
  if (arm.has(direct) && any_factor)
    arm.fail(direct, std::string("give ") + what + " either as " + direct + " or by its factors, not both");
  if (arm.has(direct) || !any_factor) {
    if (!arm.has(direct)) arm.fail(direct, std::string("required key is missing (") + what + ")");
    return arm.real(direct, std::nullopt, positive, "> 0");
  }
  return arm.product(factors, std::string(what) + " (" + arm.path(direct) + ")");
}

/// The beam's (and torsion's) constants from arm.section and the material keys arm.density,
/// arm.youngs_modulus, arm.shear_modulus (docs/config.md, "An arm from geometry and material"),
/// each recorded in `out`; a constant also given directly is refused, naming both keys.
void from_section(const config::Section& arm, ArmDescription& a, std::vector<DerivedQuantity>& out)
{
  const bool timoshenko = a.beam.theory == BeamTheory::timoshenko;
  const std::string section_at = arm.reader().location(arm.node("section"), arm.path("section"));
  struct Direct {
    const char* key;
    const char* from;  // the material key besides the section
  };
  const bool torsion = arm.boolean("torsion", false);
  for (const Direct& d : {Direct{"mass_per_length", "density"},
                          {"area", ""},
                          {"second_moment_of_area", ""},
                          {"bending_stiffness", "youngs_modulus"},
                          {"shear_coefficient", "shear_modulus"},
                          {"shear_stiffness", "shear_modulus"},
                          {"rotary_inertia_per_length", "density"},
                          {"torsional_stiffness", "shear_modulus"},
                          {"torsional_inertia_per_length", "density"}})
    if (arm.has(d.key))
      arm.fail(d.key, std::string("is derived from the section (") + section_at +
                          (*d.from ? std::string(", with ") + arm.path(d.from) : std::string()) +
                          "): give the arm by its section and material or by its constants, not both");
  for (const char* key : {"density", "youngs_modulus", "shear_modulus"})
    if (!arm.has(key)) arm.fail(key, "required key is missing (with arm.section, the material)");
  const double density = arm.real("density", std::nullopt, config::positive, "> 0");
  const double E = arm.real("youngs_modulus", std::nullopt, config::positive, "> 0");
  const double G = arm.real("shear_modulus", std::nullopt, config::positive, "> 0");
  const double nu = poisson_ratio(E, G);
  if (!(nu > -1.0 && nu <= 0.5))
    arm.fail("shear_modulus", "Poisson's ratio nu = E/(2G) - 1 = " + formatted("%g", nu) + " (E from " +
                                  arm.reader().location(arm.node("youngs_modulus"), arm.path("youngs_modulus")) +
                                  ") lies outside (-1, 0.5]: an isotropic material has G >= E/3 (both in Pa)");

  CrossSection cs;
  const config::Section sec = arm.section("section", {"rectangle", "tube"});
  if (sec.has("rectangle") == sec.has("tube"))
    sec.fail(sec.has("tube") ? "tube" : "rectangle",
             "give one shape: rectangle: {width, thickness} or tube: {outer_diameter, inner_diameter}");
  if (sec.has("rectangle")) {
    const config::Section r = sec.section("rectangle", {"width", "thickness"});
    cs.width = r.real("width", std::nullopt, config::positive, "> 0");
    cs.thickness = r.real("thickness", std::nullopt, config::positive, "> 0");
  } else {
    const config::Section t = sec.section("tube", {"outer_diameter", "inner_diameter"});
    cs.shape = CrossSection::Shape::tube;
    cs.outer_diameter = t.real("outer_diameter", std::nullopt, config::positive, "> 0");
    cs.inner_diameter = t.real("inner_diameter", 0.0, config::non_negative, ">= 0 (0: a solid round bar)");
    if (cs.inner_diameter >= cs.outer_diameter)
      t.fail("inner_diameter", "must be less than " +
                                   t.reader().location(t.node("outer_diameter"), t.path("outer_diameter")) + " = " +
                                   formatted("%g", cs.outer_diameter) + " m");
  }
  const bool rectangle = cs.shape == CrossSection::Shape::rectangle;
  const SectionConstants c = section_constants(cs, nu);
  const std::string A = rectangle ? "A = w t" : "A = pi (D^2 - d^2)/4";
  const std::string I = rectangle ? "I = w t^3/12" : "I = pi (D^4 - d^4)/64";
  const std::string Ip = rectangle ? "I_p = w t (w^2 + t^2)/12" : "I_p = pi (D^4 - d^4)/32";
  const std::string J = rectangle
                            ? "J = beta(a/b) a b^3 (a, b: the longer and the shorter side), beta = " +
                                  formatted("%g", c.torsion_constant / (std::fmax(cs.width, cs.thickness) *
                                                                        std::pow(std::fmin(cs.width, cs.thickness), 3)))
                            : "J = I_p";
  const std::string kappa = rectangle
                                ? "kappa = 10(1 + nu)/(12 + 11 nu)"
                                : "kappa = 6(1 + nu)(1 + m^2)^2/((7 + 6 nu)(1 + m^2)^2 + (20 + 12 nu) m^2), m = d/D";
  // Each constant is checked as if given directly (finite, a normal number) where the model uses it.
  auto derive = [&](const char* key, double value, const char* unit, const std::string& formula, const char* unused) {
    if (!*unused) arm.derived("section", value, arm.path(key) + " = " + formula);
    out.push_back({arm.path(key), value, unit, formula, unused});
    return value;
  };
  out.push_back({"nu", nu, "", "Poisson's ratio E/(2G) - 1", ""});
  a.beam.mass_per_length = derive("mass_per_length", density * c.area, "kg/m",
                                  "density A, " + A + " = " + formatted("%g", c.area) + " m^2", "");
  a.beam.bending_stiffness = derive("bending_stiffness", E * c.second_moment, "N m^2",
                                    "E I, " + I + " = " + formatted("%g", c.second_moment) + " m^4", "");
  const char* euler_bernoulli = timoshenko ? "" : "the beam is Euler-Bernoulli (discretization.beam)";
  const double shear = derive("shear_stiffness", c.shear_coefficient * G * c.area, "N",
                              "kappa G A, " + kappa + " = " + formatted("%g", c.shear_coefficient) + " (Cowper)",
                              euler_bernoulli);
  const double rotary =
      derive("rotary_inertia_per_length", density * c.second_moment, "kg m", "density I", euler_bernoulli);
  const char* no_torsion = torsion ? "" : "torsion is off (arm.torsion)";
  const double GJ = derive("torsional_stiffness", G * c.torsion_constant, "N m^2",
                           "G J, " + J + ", J = " + formatted("%g", c.torsion_constant) + " m^4", no_torsion);
  const double rk2 = derive("torsional_inertia_per_length", density * c.polar_moment, "kg m",
                            "density I_p, " + Ip + " = " + formatted("%g", c.polar_moment) + " m^4", no_torsion);
  if (timoshenko) {
    a.beam.shear_stiffness = shear;
    a.beam.rotary_inertia_per_length = rotary;
  }
  a.torsion = {torsion, GJ, rk2};
}

ModelSize size(const ModelSpec& spec) { return config::arm_size(dynamic_cast<const ArmModel&>(spec)); }

std::shared_ptr<const ModelSpec> parse(const config::Section& top)
{
  auto spec = std::make_shared<ArmModel>();
  ArmDescription& a = spec->arm;
  a.deflection = Deflection::along_rotation;

  const config::Section arm =
      top.required("arm", {"length", "mass_per_length", "bending_stiffness", "youngs_modulus", "second_moment_of_area",
                           "shear_stiffness", "shear_modulus", "area", "shear_coefficient", "rotary_inertia_per_length",
                           "torsional_stiffness", "torsional_inertia_per_length", "section", "density", "torsion"});
  const config::Section disc =
      top.section("discretization", {"elements", "beam", "timoshenko_element", "torsion_element", "modes"});
  a.beam.length = config::read_arm_length(arm);
  // The beam by its constants, or by its section and material (from_section).
  const bool by_section = arm.has("section");
  if (!by_section) {
    for (const char* key : {"density", "torsion"})
      if (arm.has(key)) arm.fail(key, "belongs to arm.section (an arm given by its section and material)");
    a.beam.mass_per_length = arm.real("mass_per_length", std::nullopt, positive, "> 0");
    a.beam.bending_stiffness = stiffness(arm, "bending_stiffness", {"youngs_modulus", "second_moment_of_area"}, "EI");
  }
  // (With a section, from_section refuses the Timoshenko beam's constants; shear_modulus is the material's.)
  const std::vector<std::string> timoshenko_keys =
      by_section ? std::vector<std::string>{}
                 : std::vector<std::string>{"shear_stiffness", "shear_modulus", "area", "shear_coefficient",
                                            "rotary_inertia_per_length"};
  a.beam.theory = config::read_beam_theory(arm, disc, timoshenko_keys, spec->discretization.timoshenko);
  if (by_section) from_section(arm, a, spec->derived);
  if (a.beam.theory == BeamTheory::timoshenko && !by_section) {
    a.beam.shear_stiffness =
        stiffness(arm, "shear_stiffness", {"shear_coefficient", "shear_modulus", "area"}, "kappa G A");
    a.beam.rotary_inertia_per_length = arm.real("rotary_inertia_per_length", 0.0, non_negative, ">= 0");
  }
  // Torsion: on when its stiffness is given (with a section: arm.torsion: true).
  if (!by_section) {
    a.torsion.present = arm.has("torsional_stiffness");
    if (a.torsion.present) {
      a.torsion.stiffness = arm.real("torsional_stiffness", std::nullopt, positive, "> 0");
      if (!arm.has("torsional_inertia_per_length"))
        arm.fail("torsional_inertia_per_length", "required key is missing (with torsional_stiffness)");
      a.torsion.inertia_per_length = arm.real("torsional_inertia_per_length", std::nullopt, positive, "> 0");
    } else if (arm.has("torsional_inertia_per_length")) {
      arm.fail("torsional_inertia_per_length", "belongs to torsion: give arm.torsional_stiffness too, or remove it");
    }
  }
  if (a.torsion.present) spec->discretization.torsion = config::read_torsion_element(disc);
  else if (disc.has("torsion_element"))
    disc.fail("torsion_element", by_section ? "belongs to torsion: set arm.torsion: true"
                                            : "belongs to torsion: give arm.torsional_stiffness");

  const std::vector<std::string> hub_keys{"inertia", "mass", "drive", "motion"};
  if (top.has("slider")) a.slider = config::read_hub(top.section("slider", {"mass", "drive", "motion"}), "mass");
  if (top.has("motor")) a.motor = config::read_hub(top.section("motor", {"inertia", "drive", "motion"}), "inertia");

  const config::Section tip = top.section("tip_body", {"mass", "inertia_x", "com_offset", "contact_offset"});
  a.tip.mass = tip.real("mass", 0.0, non_negative, ">= 0");
  a.tip.inertia_x = tip.real("inertia_x", 0.0, non_negative, ">= 0");
  a.tip.com_offset = tip.real("com_offset", 0.0);
  a.tip.contact_offset = tip.real("contact_offset", 0.0);
  if (!a.torsion.present)
    for (const char* key : {"inertia_x", "com_offset", "contact_offset"})
      if (tip.has(key) && tip.real(key, 0.0) != 0.0)
        tip.fail(key, std::string("turns the tip body about the beam's axis: needs torsion (") +
                          (by_section ? "arm.torsion: true" : "arm.torsional_stiffness") + ")");

  // The controller and what it needs of the arm.
  std::vector<std::string> keys{"type", "allow_unproven_gains", "kp", "kd", "ks"};
  for (const std::string& k : endo::boundary_gain_keys()) keys.push_back(k);
  const config::Section ctl = top.required("controller", config::with_sampling(keys));
  const std::string type = ctl.choice("type", "", {"none", "pd", "pds", "boundary"});
  if (type.empty()) ctl.fail("type", "required key is missing (none, pd, pds or boundary)");
  auto refuse_keys = [&](auto belongs) {
    for (const auto& key : keys)
      if (key != "type" && key != "allow_unproven_gains" && !belongs(key) && ctl.has(key))
        ctl.fail(key, "does not belong to controller type " + type);
  };
  auto hub_must_be_actuated = [&](const char* name, const Hub& hub, const char* actuator) {
    const std::string commands = "controller " + type + " commands ";
    config::require_actuated(top.required(name, hub_keys, commands + actuator), hub.drive,
                             commands + "it (" + actuator + "): use drive: actuated");
  };
  const std::vector<std::string> contact_keys{"desired_force", "desired_slider_position"};
  const config::Section contact = type == "none" ? top.section("contact", config::with_contact_law(contact_keys))
                                                 : top.required("contact", config::with_contact_law(contact_keys),
                                                                "contact.desired_force, the force to hold");
  const config::Section sensors = top.section(
      "sensors",
      config::with_sensor_channels({"root_moment", "gauge_position", "cancellation", "force_filter_bandwidth"}, top));
  spec->force_filter_bandwidth = sensors.real("force_filter_bandwidth", 200.0, positive, "> 0");
  if (type == "none") {
    spec->control = Control::none;
    refuse_keys([](const std::string&) { return false; });
    for (const auto& key : contact_keys)
      if (contact.has(key)) contact.fail(key, "belongs to a controller (controller.type is none)");
  } else {
    if (!contact.has("desired_force")) contact.fail("desired_force", "required key is missing (the force to hold) [N]");
    spec->desired_force = config::read_force_reference(contact, std::nullopt).nominal();
  }
  if (type == "pd" || type == "pds") {
    spec->control = Control::pds;
    refuse_keys([](const std::string& k) { return k == "kp" || k == "kd" || k == "ks"; });
    hub_must_be_actuated("motor", a.motor, "hub_torque");
    if (a.slider.present && a.slider.drive.drive != Drive::locked)
      top.section("slider", hub_keys)
          .fail("drive", "controller " + type +
                             " commands the motor only: the slider must be locked (drive: locked) "
                             "or left out");
    if (contact.has("desired_slider_position"))
      contact.fail("desired_slider_position", "belongs to controller type boundary");
    spec->pds_gains = morita2002::read_pds_gains(ctl, type == "pd");
    spec->sensor = config::read_load_sensor(sensors, "root_moment");
  } else if (sensors.has("root_moment")) {
    sensors.fail("root_moment", "belongs to controller type pd or pds");
  }
  if (type == "boundary") {
    spec->control = Control::boundary;
    refuse_keys([](const std::string& k) { return k.size() >= 2 && k[0] == 'k' && k[1] >= '1' && k[1] <= '8'; });
    hub_must_be_actuated("slider", a.slider, "slider_force");
    hub_must_be_actuated("motor", a.motor, "hub_torque");
    if (!contact.has("desired_slider_position"))
      contact.fail("desired_slider_position",
                   "required key is missing (s_d, where the slider should come to rest) [m]");
    spec->desired_slider_position =
        contact.real("desired_slider_position", std::nullopt, config::drive, config::drive_range);
    spec->boundary_gains = endo::read_boundary_gains(ctl, a.slider.inertia, a.motor.inertia);
    spec->sensor = config::read_load_sensor(sensors, "cancellation");
  } else if (sensors.has("cancellation")) {
    sensors.fail("cancellation", "belongs to controller type boundary");
  }
  if (sensors.has("gauge_position")) {
    spec->discretization.gauge_position = sensors.real("gauge_position", std::nullopt);
    if (*spec->discretization.gauge_position < 0 || *spec->discretization.gauge_position > a.beam.length)
      sensors.fail("gauge_position", "must lie on the arm, 0 <= r_g <= arm.length");
  } else if (spec->control == Control::pds && spec->sensor == LoadSensor::strain_gauge) {
    spec->discretization.gauge_position = 0.0;  // the strain at the root
  }

  spec->discretization.elements = int(disc.integer("elements", 16, 1, 1000000));
  const ArmDofMap dofs = spec->dofs();
  // The beam's coordinates besides the hubs'; one of them is the contact force's static shape.
  const config::ArmReduction r =
      config::read_arm_reduction(top, disc, spec->discretization.elements, long(dofs.n_dofs() - dofs.n_hub() - 1));
  spec->modes = r.modes;
  spec->modal_ratio = r.modal_ratio;
  spec->discretization.damping = r.damping;
  return spec;
}

}  // namespace

config::ModelParser config_parser()
{
  return {{"arm", "slider", "motor", "tip_body", "contact", "controller", "sensors", "discretization", "damping"},
          parse,
          size};
}

}  // namespace flexarm::models::arm
