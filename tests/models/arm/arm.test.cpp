// The one arm builder (models/arm): every combination of hubs, beam theory and torsion gets
// the kinetic energy of its rigid motions and the statics of a tip load exactly, and the two
// papers' configs written as `model: arm` reproduce their presets.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "../../support/trace.hpp"
#include "flexarm/analysis/statics.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/models/arm/discretization.hpp"
#include "flexarm/models/endo/model.hpp"
#include "flexarm/models/morita2002/model.hpp"

using namespace flexarm;
using namespace flexarm::models::arm;

namespace {

/// An arm with every part: Morita's beam numbers, Endo-like shear stiffness, a tip body.
ArmDescription full_arm(bool slider, bool motor, BeamTheory theory, bool torsion, Deflection deflection)
{
  ArmDescription a;
  a.slider = {slider, 5.0, {}};
  a.motor = {motor, 0.137, {}};
  a.beam = {theory,
            0.85,
            0.307,
            5.43,
            theory == BeamTheory::timoshenko ? 2.0e4 : 0.0,
            theory == BeamTheory::timoshenko ? 1.0e-3 : 0.0};
  a.torsion = {torsion, 7.61, 4.11e-5};
  a.tip = {1.34, torsion ? 4.5e-3 : 0.0, torsion ? -0.05 : 0.0, torsion ? 0.13 : 0.0};
  a.deflection = deflection;
  return a;
}

struct Case {
  bool slider, motor, torsion;
  BeamTheory theory;
  models::TimoshenkoVariant variant;
  Deflection deflection;
  [[nodiscard]] std::string name() const
  {
    return std::string(slider ? "slider " : "") + (motor ? "motor " : "") +
           (theory == BeamTheory::euler_bernoulli         ? "EB"
            : variant == models::TimoshenkoVariant::exact ? "T-exact"
                                                          : "T-linear") +
           (torsion ? " torsion" : "") + (deflection == Deflection::along_rotation ? " sigma=+1" : " sigma=-1");
  }
};

std::vector<Case> all_cases()
{
  std::vector<Case> cases;
  for (bool slider : {false, true})
    for (bool motor : {false, true})
      for (bool torsion : {false, true})
        for (auto [theory, variant] : {std::pair{BeamTheory::euler_bernoulli, models::TimoshenkoVariant::exact},
                                       std::pair{BeamTheory::timoshenko, models::TimoshenkoVariant::exact},
                                       std::pair{BeamTheory::timoshenko, models::TimoshenkoVariant::linear}})
          for (Deflection d : {Deflection::along_rotation, Deflection::against_rotation})
            cases.push_back({slider, motor, torsion, theory, variant, d});
  return cases;
}

ArmDiscretization build(const Case& c, int N)
{
  ArmDiscretizationOptions o;
  o.elements = N;
  o.timoshenko = c.variant;
  return assemble_arm(full_arm(c.slider, c.motor, c.theory, c.torsion, c.deflection), o);
}

}  // namespace

TEST_CASE("arm: the mass matrix is the kinetic energy of the hubs, beam and tip for every arm", "[models][arm]")
{
  // Beam velocity fields the elements represent exactly, with the clamp: w = x², ψ = 2x (pure
  // bending: in the Hermite and the exact Timoshenko element's span), or w = x, ψ = 0 (the
  // linear Timoshenko element's); twist φ = x. Against the integrals of
  //   2T = Mṡ² + Jθ̇² + ∫ρ(xθ̇ + ṡ + σẇ)² + ∫ρI(θ̇ + σψ̇)² + ∫ρκ²φ̇² + m(lθ̇ + ṡ + σ(ẇ_E + e_zφ̇_E))² + J_xφ̇_E²,
  // term by term: every σ-signed coupling of the builder.
  for (const Case& c : all_cases()) {
    INFO(c.name());
    const int N = 5;
    const ArmDiscretization d = build(c, N);
    const ArmDofMap& q = d.dofs;
    const ArmDescription& a = d.arm;
    const double sigma = a.sign(), l = a.beam.length, rho = a.beam.mass_per_length, m = a.tip.mass;
    const double rhoI = c.theory == BeamTheory::timoshenko ? a.beam.rotary_inertia_per_length : 0.0;
    REQUIRE(q.n_dofs() == q.n_hub() + Eigen::Index(N) * (2 + (c.torsion ? 2 : 0)));
    const Eigen::MatrixXd M(d.system.M);
    CHECK((M - M.transpose()).norm() <= 1e-15 * M.norm());
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues()(0) > 0.0);

    const bool quadratic = c.variant != models::TimoshenkoVariant::linear || c.theory == BeamTheory::euler_bernoulli;
    Eigen::VectorXd bend = Eigen::VectorXd::Zero(q.n_dofs()), twist = bend;
    for (int i = 1; i <= N; ++i) {
      const double x = q.node_position(i);
      bend[q.w(i)] = quadratic ? x * x : x;
      bend[q.slope(i)] = quadratic ? 2 * x : 0.0;
      if (const Eigen::Index k = q.twist(i); k >= 0) twist[k] = x;  // −1 without torsion
      if (const Eigen::Index k = q.twist_mid(i - 1); k >= 0) twist[k] = x - q.element_length() / 2;
    }
    // ∫f, ∫x f, ∫f², ∫ψ, ∫ψ² and f(l) of the bending field.
    const double f_int = quadratic ? l * l * l / 3 : l * l / 2, xf_int = quadratic ? l * l * l * l / 4 : l * l * l / 3;
    const double ff_int = quadratic ? std::pow(l, 5) / 5 : l * l * l / 3, fl = quadratic ? l * l : l;
    const double psi_int = quadratic ? l * l : 0.0, psipsi_int = quadratic ? 4 * l * l * l / 3 : 0.0;
    const double tol = 1e-12;
    CHECK(bend.dot(M * bend) == Approx(rho * ff_int + rhoI * psipsi_int + m * fl * fl).epsilon(tol));
    if (c.slider) {
      CHECK(M(q.s(), q.s()) == Approx(a.slider.inertia + rho * l + m).epsilon(tol));
      CHECK(M.row(q.s()).dot(bend) == Approx(sigma * (rho * f_int + m * fl)).epsilon(tol));
    }
    if (c.motor) {
      CHECK(M(q.theta(), q.theta()) ==
            Approx(a.motor.inertia + rho * l * l * l / 3 + rhoI * l + m * l * l).epsilon(tol));
      CHECK(M.row(q.theta()).dot(bend) == Approx(sigma * (rho * xf_int + rhoI * psi_int + m * l * fl)).epsilon(tol));
    }
    if (c.slider && c.motor) CHECK(M(q.s(), q.theta()) == Approx(rho * l * l / 2 + m * l).epsilon(tol));
    if (c.torsion) {
      const double ez = a.tip.com_offset;
      CHECK(
          twist.dot(M * twist) ==
          Approx(a.torsion.inertia_per_length * l * l * l / 3 + (m * ez * ez + a.tip.inertia_x) * l * l).epsilon(tol));
      CHECK(bend.dot(M * twist) == Approx(m * fl * ez * l).epsilon(tol));
      if (c.slider) CHECK(M.row(q.s()).dot(twist) == Approx(sigma * m * ez * l).epsilon(tol));
      if (c.motor) CHECK(M.row(q.theta()).dot(twist) == Approx(sigma * m * l * ez * l).epsilon(tol));
    }
    // The contact row: lθ + s + σ(w_E + l_zφ_E).
    const Eigen::MatrixXd G(d.system.G);
    CHECK(G.row(0).dot(bend) == Approx(sigma * fl).epsilon(tol));
    if (c.torsion) CHECK(G.row(0).dot(twist) == Approx(sigma * a.tip.contact_offset * l).epsilon(tol));
  }
}

TEST_CASE("arm: a tip load's statics give root shear σλ and root moment σλl for every arm", "[models][arm]")
{
  // A point force λ at the tip, the beam clamped to its hubs: the shear force is λ all along
  // and the bending moment at the root λl, whatever the beam theory (statically determinate);
  // the Hermite and exact Timoshenko elements read both exactly at the root; the consistent
  // reactions are exact on every element (the hub's own balance).
  const double lambda = -3.0;
  for (const Case& c : all_cases()) {
    if (!c.motor && !c.slider) continue;  // nothing can balance the load
    INFO(c.name());
    const ArmDiscretization d = build(c, 4);
    const dae::MechanicalSystem& S = d.system;
    std::vector<Eigen::Index> free;
    std::vector<analysis::HeldCoordinate> held;
    for (Eigen::Index a = 0; a < S.n_actuators(); ++a) free.push_back(a);
    if (c.slider && c.motor) held.push_back({d.dofs.s(), 0.0});
    const Eigen::VectorXd l = Eigen::VectorXd::Constant(1, lambda);
    const analysis::StaticSolution st = analysis::static_solve(S, l, free, held);
    const double sigma = d.arm.sign(), length = d.arm.beam.length;
    auto read = [&](const char* name) { return st.read(S.reading(name).functional, l); };
    CHECK(read("contact_force") == Approx(-lambda));
    CHECK(read("root_shear") == Approx(sigma * lambda).epsilon(1e-9));
    if (c.motor) {
      // The linear Timoshenko element's curvature is constant: its root reading is the moment
      // at the first element's midpoint, λ(l − h/2) (O(h)); the others read λl exactly.
      const double arm_of_moment = c.variant == models::TimoshenkoVariant::linear && c.theory == BeamTheory::timoshenko
                                       ? length - d.dofs.element_length() / 2
                                       : length;
      CHECK(read("root_moment") == Approx(sigma * lambda * arm_of_moment).epsilon(1e-9));
      CHECK(read("root_moment_reaction") == Approx(sigma * lambda * length).epsilon(1e-9));
    }
    if (c.slider) CHECK(read("root_shear_reaction") == Approx(sigma * lambda).epsilon(1e-9));
    if (c.torsion) CHECK(read("torsion_moment") == Approx(sigma * lambda * d.arm.tip.contact_offset).epsilon(1e-9));
  }
}

TEST_CASE("arm: Morita's and Endo's configs as model: arm reproduce model: morita2002 and model: endo", "[models][arm]")
{
  // Same builder, so the same matrices up to the sign of w (Morita counts it against θ: every
  // beam coordinate flips), and the same traces: θ, s, the contact force and the commands to
  // round-off; w_tip, phi_tip and the moments with the opposite sign on Morita's arm.
  const std::string data = FLEXARM_DATA_DIR;
  const std::vector<std::string> short_run{"solver.t_end=0.5"};
  {
    const auto preset = config::load_scenario(data + "/morita2002/pds_step.yaml", short_run);
    const auto general = config::load_scenario(data + "/arm/morita_pds_step.yaml", short_run);
    const auto a = test_support::run(preset.spec->build(), preset.simulation);
    const auto b = test_support::run(general.spec->build(), general.simulation);
    REQUIRE(a.rows.size() == b.rows.size());
    for (const auto& [p, g, sign] :
         {std::tuple{"theta", "theta", 1.0}, std::tuple{"contact_force", "contact_force", 1.0},
          std::tuple{"tau", "tau_m", 1.0}, std::tuple{"w_tip", "w_tip", -1.0}, std::tuple{"phi_tip", "phi_tip", -1.0},
          std::tuple{"root_moment_reaction", "root_moment_reaction", -1.0}}) {
      INFO(p);
      double worst = 0.0, scale = 0.0;
      for (std::size_t k = 0; k < a.rows.size(); ++k) {
        worst = std::max(worst, std::abs(a.rows[k][a.col(p)] - sign * b.rows[k][b.col(g)]));
        scale = std::max(scale, std::abs(a.rows[k][a.col(p)]));
      }
      CHECK(worst <= 1e-11 * scale);
    }
  }
  {
    const auto preset = config::load_scenario(data + "/endo/step.yaml", short_run);
    const auto general = config::load_scenario(data + "/arm/endo_step.yaml", short_run);
    const auto a = test_support::run(preset.spec->build(), preset.simulation);
    const auto b = test_support::run(general.spec->build(), general.simulation);
    REQUIRE(a.rows.size() == b.rows.size());
    for (const char* column : {"s", "theta", "F_s", "tau_m", "contact_force", "root_shear", "root_moment", "w_tip"}) {
      INFO(column);
      double scale = 0.0;
      for (const auto& r : a.rows) scale = std::max(scale, std::abs(r[a.col(column)]));
      CHECK(test_support::max_difference(a, b, column) <= 1e-11 * scale);
    }
  }
}

TEST_CASE("arm: a preset builds what its to_arm() translation builds, with its own column names", "[models][arm]")
{
  // The preset's decoration renames, adds and drops columns but changes nothing else: the
  // arm model it translates to runs to the same bits in every column the two share.
  const std::string data = FLEXARM_DATA_DIR;
  const std::vector<std::string> short_run{"solver.t_end=0.05"};
  struct Case {
    std::string config;
    std::vector<std::pair<std::string, std::string>> columns;  // preset's, arm model's
  };
  for (const Case& c : {Case{"/morita2002/pds_step.yaml",
                             {{"theta", "theta"},
                              {"tau", "tau_m"},
                              {"contact_force", "contact_force"},
                              {"root_moment", "root_moment_reaction"},
                              {"root_moment_gauge", "root_moment_gauge"},
                              {"w_tip", "w_tip"},
                              {"phi_tip", "phi_tip"}}},
                        Case{"/endo/step_E105.yaml",
                             {{"s", "s"}, {"F_s", "F_s"}, {"tau_m", "tau_m"}, {"root_moment", "root_moment"}}}}) {
    INFO(c.config);
    const auto scenario = config::load_scenario(data + c.config, short_run);
    const models::ModelSpec& spec = *scenario.spec;
    const auto* morita = dynamic_cast<const models::morita2002::Morita2002*>(&spec);
    const auto* endo = dynamic_cast<const models::endo::Endo*>(&spec);
    REQUIRE((morita || endo));
    const ArmModel translated = morita ? models::morita2002::to_arm(*morita) : models::endo::to_arm(*endo);
    const models::BuiltModel preset = spec.build(), general = translated.build();
    CHECK(general.name == "arm");
    REQUIRE(general.system.n_dofs() == preset.system.n_dofs());
    CHECK((Eigen::MatrixXd(preset.system.M) - Eigen::MatrixXd(general.system.M)).norm() == 0.0);
    CHECK((preset.q_static - general.q_static).norm() == 0.0);
    const auto a = test_support::run(preset, scenario.simulation);
    const auto b = test_support::run(general, scenario.simulation);
    REQUIRE(a.rows.size() == b.rows.size());
    for (const auto& [p, g] : c.columns) {
      INFO(p);
      double worst = 0.0;
      for (std::size_t k = 0; k < a.rows.size(); ++k)
        worst = std::max(worst, std::abs(a.rows[k][a.col(p)] - b.rows[k][b.col(g)]));
      CHECK(worst == 0.0);
    }
    if (morita) {
      CHECK(a.columns.back() == "lyapunov");
      CHECK(std::find(a.columns.begin(), a.columns.end(), "rotation_tip") == a.columns.end());
    }
  }
}
