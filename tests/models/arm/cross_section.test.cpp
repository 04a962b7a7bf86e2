// Section constants from geometry and material (models/arm/cross_section.hpp) against values
// derived by hand and against the tables they come from, and `model: arm`'s arm.section form:
// what it derives, and what it refuses.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"
#include "flexarm/math_constants.hpp"
#include "flexarm/models/arm/cross_section.hpp"

using namespace flexarm::models::arm;
using Catch::Matchers::Contains;

namespace {

using flexarm::pi;

/// St-Venant's series for β summed term by term (tanh and all), to 10⁵ terms: the same
/// series as rectangle_torsion_factor's, without its ζ(5) rearrangement.
double beta_by_direct_sum(double r)
{
  double sum = 0.0;
  for (int n = 99999; n >= 1; n -= 2) sum += std::tanh(n * pi * r / 2.0) / std::pow(double(n), 5);
  return 1.0 / 3.0 - 64.0 / std::pow(pi, 5) / r * sum;
}

std::map<std::string, double> derived(const std::string& config, const std::vector<std::string>& sets = {})
{
  std::map<std::string, double> out;
  const flexarm::config::Scenario sc = flexarm::config::load_scenario(config, sets);
  for (const auto& d : sc.spec->derived) out[d.key] = d.value;
  return out;
}

const std::string strip = std::string(FLEXARM_DATA_DIR) + "/arm/aluminium_strip.yaml";

}  // namespace

TEST_CASE("A rectangle's torsion factor is St-Venant's series: the tables' values", "[cross_section]")
{
  // Timoshenko & Goodier's table (and Roark's): β(1) = 0.1406, β(2) = 0.229, β(10) = 0.312, β(∞) = 1/3.
  CHECK(rectangle_torsion_factor(1.0) == Approx(0.1406).margin(5e-5));
  CHECK(rectangle_torsion_factor(2.0) == Approx(0.229).margin(5e-4));
  CHECK(rectangle_torsion_factor(3.0) == Approx(0.263).margin(5e-4));
  CHECK(rectangle_torsion_factor(10.0) == Approx(0.312).margin(5e-4));
  CHECK(rectangle_torsion_factor(1e13) == Approx(1.0 / 3.0).epsilon(1e-12));
  // For large r, β = 1/3 − (64/π⁵)(31/32)ζ(5)/r = 1/3 − 0.2100830/r (the "0.21" of the closed forms).
  CHECK((1.0 / 3.0 - rectangle_torsion_factor(1e4)) * 1e4 == Approx(0.21008296).epsilon(1e-7));
  for (double r : {1.0, 1.3, 2.0, 5.0, 10.0, 100.0}) {
    INFO("a/b = " << r);
    CHECK(rectangle_torsion_factor(r) == Approx(beta_by_direct_sum(r)).epsilon(1e-14));
  }
}

TEST_CASE("Section constants of a rectangle and of a tube, by hand", "[cross_section]")
{
  // A 20 mm x 2 mm strip (width w across the plane of motion, thickness t in it); ν = 0.3.
  CrossSection s;
  s.width = 0.02;
  s.thickness = 0.002;
  const SectionConstants r = section_constants(s, 0.3);
  CHECK(r.area == Approx(4e-5).epsilon(1e-15));                      // w t
  CHECK(r.second_moment == Approx(1.3333333333e-11).epsilon(1e-9));  // w t³/12 = 0.02 · 8e-9 / 12
  CHECK(r.polar_moment == Approx(1.3466666667e-9).epsilon(1e-9));    // w t (w² + t²)/12 = 4e-5 · 4.04e-4 / 12
  // J = β(10) a b³ = 0.3123250 · 0.02 · 8e-9 (β(10) = 1/3 − 0.21008296/10 to 1e-13)
  CHECK(r.torsion_constant == Approx((1.0 / 3.0 - 0.021008296) * 1.6e-10).epsilon(1e-6));
  CHECK(r.shear_coefficient == Approx(13.0 / 15.3).epsilon(1e-15));  // 10(1 + ν)/(12 + 11ν)
  // The same strip turned on its edge bends about its strong axis; J is the same.
  std::swap(s.width, s.thickness);
  CHECK(section_constants(s, 0.3).second_moment == Approx(1.3333333333e-9).epsilon(1e-9));
  CHECK(section_constants(s, 0.3).torsion_constant == Approx(r.torsion_constant).epsilon(1e-15));
  // A square: J = 0.140577 a⁴ (β(1) of the series), I = a⁴/12.
  s.width = s.thickness = 0.01;
  CHECK(section_constants(s, 0.3).torsion_constant == Approx(0.1405770 * 1e-8).epsilon(1e-6));

  // A steel tube, D = 20 mm, d = 16 mm, ν = 0.3125 (E = 210 GPa, G = 80 GPa).
  CrossSection t;
  t.shape = CrossSection::Shape::tube;
  t.outer_diameter = 0.02;
  t.inner_diameter = 0.016;
  const double nu = poisson_ratio(210e9, 80e9);
  CHECK(nu == Approx(0.3125).epsilon(1e-15));
  const SectionConstants c = section_constants(t, nu);
  CHECK(c.area == Approx(pi / 4 * 1.44e-4).epsilon(1e-14));                 // π(D² − d²)/4
  CHECK(c.second_moment == Approx(pi / 64 * 9.4464e-8).epsilon(1e-14));     // π(D⁴ − d⁴)/64
  CHECK(c.torsion_constant == Approx(pi / 32 * 9.4464e-8).epsilon(1e-14));  // = I_p
  CHECK(c.polar_moment == Approx(c.torsion_constant).epsilon(1e-15));
  // Cowper, m = 0.8: 6 · 1.3125 · 2.6896 / (8.875 · 2.6896 + 23.75 · 0.64) = 21.18060 / 39.07020
  CHECK(c.shear_coefficient == Approx(21.18060 / 39.07020).epsilon(1e-6));
  // Solid (d = 0): 6(1 + ν)/(7 + 6ν); thin-walled (d → D): 2(1 + ν)/(4 + 3ν).
  t.inner_diameter = 0.0;
  CHECK(section_constants(t, 0.3).shear_coefficient == Approx(7.8 / 8.8).epsilon(1e-15));
  CHECK(section_constants(t, 0.3).torsion_constant == Approx(pi * 1.6e-7 / 32).epsilon(1e-14));
  t.inner_diameter = 0.02 * (1 - 1e-9);
  CHECK(section_constants(t, 0.3).shear_coefficient == Approx(2.6 / 4.9).epsilon(1e-8));
}

TEST_CASE("arm.section: the aluminium strip's constants, derived by hand", "[cross_section][config]")
{
  // data/arm/aluminium_strip.yaml: 0.5 m of 20 mm x 2 mm aluminium, density 2700 kg/m³,
  // E = 70 GPa, G = 26 GPa, so ν = 70/52 − 1 = 0.346154.
  auto d = derived(strip);
  CHECK(d.at("nu") == Approx(70.0 / 52.0 - 1.0).epsilon(1e-15));
  CHECK(d.at("arm.mass_per_length") == Approx(0.108).epsilon(1e-14));                          // 2700 · 4e-5
  CHECK(d.at("arm.bending_stiffness") == Approx(0.9333333333).epsilon(1e-9));                  // 70e9 · 1.33333e-11
  CHECK(d.at("arm.torsional_stiffness") == Approx(26e9 * 0.3123250 * 1.6e-10).epsilon(1e-6));  // G β(10) a b³ = 1.29927
  CHECK(d.at("arm.torsional_inertia_per_length") == Approx(2700 * 1.3466666667e-9).epsilon(1e-9));  // 3.636e-6
  // κ = 10 · 1.346154/(12 + 11 · 0.346154) = 0.851582; κGA = 0.851582 · 26e9 · 4e-5 = 885 645 N
  const double nu = 70.0 / 52.0 - 1.0, kappa = 10 * (1 + nu) / (12 + 11 * nu);
  CHECK(kappa == Approx(0.851582).epsilon(1e-6));
  CHECK(d.at("arm.shear_stiffness") == Approx(kappa * 26e9 * 4e-5).epsilon(1e-14));
  CHECK(d.at("arm.rotary_inertia_per_length") == Approx(3.6e-8).epsilon(1e-9));  // 2700 · 1.33333e-11
  // A tube of the same material, by --set.
  d = derived(strip, {"arm.section={tube: {outer_diameter: 0.02, inner_diameter: 0.016}}"});
  CHECK(d.at("arm.mass_per_length") == Approx(2700 * pi / 4 * 1.44e-4).epsilon(1e-14));
  CHECK(d.at("arm.bending_stiffness") == Approx(70e9 * pi / 64 * 9.4464e-8).epsilon(1e-14));
}

TEST_CASE("arm.section refuses a constant given twice, a degenerate section and an impossible material",
          "[cross_section][config]")
{
  using flexarm::config::load_scenario;
  // Both forms for one constant: the message names both keys.
  CHECK_THROWS_WITH(load_scenario(strip, {"arm.bending_stiffness=1"}),
                    Contains("--set arm.bending_stiffness: is derived from the section") && Contains("arm.section") &&
                        Contains("arm.youngs_modulus"));
  CHECK_THROWS_WITH(load_scenario(strip, {"arm.mass_per_length=0.1"}),
                    Contains("arm.section") && Contains("arm.density"));
  CHECK_THROWS_WITH(load_scenario(strip, {"arm.torsional_stiffness=1"}), Contains("not both"));
  // ν = 70/(2 · 10) − 1 = 2.5 (G in the wrong unit, or a typo).
  CHECK_THROWS_WITH(load_scenario(strip, {"arm.shear_modulus=10e9"}),
                    Contains("--set arm.shear_modulus: Poisson's ratio nu = E/(2G) - 1 = 2.5") &&
                        Contains("arm.youngs_modulus"));
  CHECK_NOTHROW(load_scenario(strip, {"arm.shear_modulus=23.3334e9"}));  // ν = 0.49999
  CHECK_THROWS_WITH(load_scenario(strip, {"arm.section.rectangle.thickness=0"}), Contains("must be > 0"));
  CHECK_THROWS_WITH(load_scenario(strip, {"arm.section={tube: {outer_diameter: 0.02, inner_diameter: 0.02}}"}),
                    Contains("inner_diameter: must be less than") && Contains("outer_diameter"));
  CHECK_THROWS_WITH(load_scenario(strip, {"arm.section={tube: {outer_diameter: -1}}"}), Contains("must be > 0"));
  CHECK_THROWS_WITH(load_scenario(strip, {"arm.section.tube={outer_diameter: 0.02}"}), Contains("give one shape"));
  CHECK_THROWS_WITH(load_scenario(strip, {"arm.section={}"}), Contains("give one shape"));
  CHECK_THROWS_WITH(load_scenario(strip, {"arm.section.rectangle.length=1"}), Contains("unknown key"));
  // Torsion's element needs torsion.
  CHECK_THROWS_WITH(load_scenario(strip, {"discretization.torsion_element=linear"}), Contains("arm.torsion: true"));
  CHECK_NOTHROW(load_scenario(strip, {"arm.torsion=true", "discretization.torsion_element=linear"}));
  // The material keys belong to the section form, and the section form needs them.
  const std::string direct = std::string(FLEXARM_DATA_DIR) + "/arm/morita_pds_step.yaml";
  CHECK_THROWS_WITH(load_scenario(direct, {"arm.density=2700"}), Contains("arm.density: belongs to arm.section"));
  CHECK_THROWS_WITH(load_scenario(direct, {"arm.torsion=true"}), Contains("belongs to arm.section"));
}
