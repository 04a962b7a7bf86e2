#include "flexarm/trace/linear_rows.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "flexarm/analysis/propagator.hpp"
#include "flexarm/error.hpp"
#include "../support/slider_contact.hpp"

using namespace flexarm;
namespace sc = test_support::slider_contact;

namespace {

/// The slider pressing a sprung plate (tests/support/slider_contact.hpp): k_w = 800 N/m,
/// k_p = 200 N/m, f_d = 10 N, instrument at 100 rad/s. Its columns are the default ones (all
/// affine) and plate_energy (general), plus an energy column of the plate's spring, ½k_w y²,
/// which is plate_energy again by another road.
struct Loop {
  sc::SliderContact spec;
  models::BuiltModel model = spec.build();
  std::vector<trace::Column> columns = with_spring(model);
  analysis::LtiClosedLoop loop = analysis::linearize(model.system, *model.controller, model.instrument);
  dae::ClosedLoopDae dae{model.system, *model.controller, model.instrument};

  static std::vector<trace::Column> with_spring(const models::BuiltModel& m)
  {
    std::vector<trace::Column> c = m.columns;
    trace::Energy spring;
    spring.wq.resize(2, 2);
    spring.wq.insert(1, 1) = m.system.K.coeff(1, 1);  // k_w on y
    spring.wv.resize(2, 2);
    spring.q_ref = Eigen::VectorXd::Zero(2);
    c.push_back(trace::energy_column("plate_spring", "J", spring));
    return c;
  }
  [[nodiscard]] std::size_t col(const std::string& name) const
  {
    for (std::size_t j = 0; j < columns.size(); ++j)
      if (columns[j].name == name) return j + 1;  // row[0] is t
    throw Error("no column " + name);
  }
  void disturb(double d) { dae.set_disturbance(Eigen::VectorXd::Constant(1, d)); }
};

}  // namespace

TEST_CASE("LinearRows: the rows at the closed-loop equilibrium are the statics in closed form", "[trace][linear_rows]")
{
  Loop l;
  trace::LinearRows rows(l.loop, l.dae, l.columns);
  const double k_w = 800.0, k_p = 200.0, f_d = 10.0;
  std::vector<double> row(3, -1.0);  // resized to t and one value per column
  SECTION("without disturbance: s = s_d = f_d/k_w, f = f_d")
  {
    rows.evaluate(0.75, analysis::equilibrium(l.loop, Eigen::VectorXd::Zero(1)), row);
    REQUIRE(row.size() == l.columns.size() + 1);
    CHECK(row[0] == 0.75);
    const double s_d = f_d / k_w;
    CHECK(row[l.col("s")] == Approx(s_d).epsilon(1e-12));
    CHECK(row[l.col("s_dot")] == Approx(0.0).margin(1e-14));
    CHECK(row[l.col("contact_force")] == Approx(f_d).epsilon(1e-12));
    CHECK(row[l.col("plate_force")] == Approx(f_d).epsilon(1e-12));
    CHECK(row[l.col("slider_force")] == Approx(f_d).epsilon(1e-12));  // F = −k_p(s − s_d) + f_d
    CHECK(row[l.col("slider_force_disturbance")] == 0.0);
    CHECK(row[l.col("contact_force_filtered")] == Approx(f_d).epsilon(1e-12));  // settled too
    CHECK(row[l.col("constraint_residual")] == Approx(0.0).margin(1e-15));
    CHECK(row[l.col("velocity_residual")] == Approx(0.0).margin(1e-15));
    CHECK(row[l.col("plate_energy")] == Approx(0.5 * k_w * s_d * s_d).epsilon(1e-12));
    CHECK(row[l.col("plate_spring")] == Approx(0.5 * k_w * s_d * s_d).epsilon(1e-12));
  }
  SECTION("a disturbance d on the slider: the constants follow update_disturbance()")
  {
    // Statics: (k_w + k_p) s = k_w s_d + k_p s_d + d, so s = s_d + d/(k_w + k_p); f = k_w s;
    // F = −k_p(s − s_d) + f_d, and F + d = f (the slider's balance).
    const double d = 3.0, s = f_d / k_w + d / (k_w + k_p);
    l.disturb(d);
    trace::LinearRows moved(l.loop, l.dae, l.columns);  // built under d
    rows.update_disturbance();
    for (const trace::LinearRows* r : {&rows, &moved}) {
      r->evaluate(0.0, analysis::equilibrium(l.loop, Eigen::VectorXd::Constant(1, d)), row);
      CHECK(row[l.col("s")] == Approx(s).epsilon(1e-12));
      CHECK(row[l.col("contact_force")] == Approx(k_w * s).epsilon(1e-12));
      CHECK(row[l.col("slider_force")] == Approx(-k_p * (s - f_d / k_w) + f_d).epsilon(1e-12));
      CHECK(row[l.col("slider_force_disturbance")] == Approx(d).epsilon(1e-15));
      CHECK(row[l.col("slider_force")] + d == Approx(row[l.col("contact_force")]).epsilon(1e-12));
      CHECK(row[l.col("plate_spring")] == Approx(0.5 * k_w * s * s).epsilon(1e-12));
    }
    // c₀ of the disturbance column is d itself (its C row is zero: it reads no state).
    const auto& affine = rows.affine_columns();
    const auto it = std::find(affine.begin(), affine.end(), l.col("slider_force_disturbance") - 1);
    REQUIRE(it != affine.end());
    const auto k = Eigen::Index(it - affine.begin());
    CHECK(rows.affine_constant()[k] == Approx(d).epsilon(1e-15));
    CHECK(rows.affine_by_z().row(k).norm() == 0.0);
  }
}

TEST_CASE("LinearRows: rows along the exact propagation follow the oscillator's closed form", "[trace][linear_rows]")
{
  Loop l;
  const trace::LinearRows rows(l.loop, l.dae, l.columns);
  const sc::ClosedForm exact(l.spec);
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(1);
  const double h = 0.05;
  const auto step = analysis::propagator(l.loop, h);
  Eigen::VectorXd z = analysis::rest(l.loop, d), one_d(2);
  one_d << 1.0, 0.0;
  std::vector<double> row;
  for (int k = 1; k <= 40; ++k) {
    z = step.phi * z + step.gamma * one_d;
    const double t = k * h;
    rows.evaluate(t, z, row);
    INFO("t = " << t);
    CHECK(row[0] == t);
    // |s| ≤ 2 s_d, |f| ≤ 2 f_d: 1e-10 of the scale is far below the propagator's error budget
    // and far above round-off.
    CHECK(row[l.col("s")] == Approx(exact.s(t)).margin(1e-10 * exact.s_d));
    CHECK(row[l.col("contact_force")] == Approx(exact.force(t)).margin(1e-9));
    // ½k_w s² moves by k_w s δs ≤ k_w (2 s_d)(1e-10 s_d) for the δs allowed above.
    CHECK(row[l.col("plate_spring")] ==
          Approx(0.5 * exact.k_w * exact.s(t) * exact.s(t)).margin(2e-10 * exact.k_w * exact.s_d * exact.s_d));
  }
}

TEST_CASE("LinearRows: every column agrees with trace::evaluate at (y, ẏ) of the same state", "[trace][linear_rows]")
{
  Loop l;
  l.disturb(-1.5);
  const trace::LinearRows rows(l.loop, l.dae, l.columns);
  Eigen::VectorXd z(l.loop.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = std::sin(1.0 + 2.0 * double(i));  // a state away from rest
  std::vector<double> mapped, direct;
  rows.evaluate(0.3, z, mapped);
  Eigen::VectorXd y, yp;
  analysis::to_dae(l.loop, z, l.dae.disturbance(), l.dae.layout(), y, yp);
  trace::evaluate(l.columns, l.dae, 0.3, y, yp, direct);
  REQUIRE(mapped.size() == direct.size());
  for (std::size_t j = 0; j < direct.size(); ++j) {
    INFO((j == 0 ? std::string("t") : l.columns[j - 1].name));
    CHECK(mapped[j] == Approx(direct[j]).epsilon(1e-12).margin(1e-13));
  }
  // The affine columns are C z + c₀ (the accessors are what evaluate() uses).
  const Eigen::VectorXd affine = rows.affine_by_z() * z + rows.affine_constant();
  REQUIRE(rows.affine_columns().size() == std::size_t(affine.size()));
  std::size_t affine_count = 0;
  for (const auto& c : l.columns) affine_count += c.form == trace::Column::Form::affine ? 1 : 0;
  CHECK(rows.affine_columns().size() == affine_count);
  for (std::size_t k = 0; k < rows.affine_columns().size(); ++k) {
    const std::size_t j = rows.affine_columns()[k];
    CHECK(l.columns[j].form == trace::Column::Form::affine);
    CHECK(affine[Eigen::Index(k)] == Approx(mapped[j + 1]).epsilon(1e-14).margin(1e-15));
  }
}

TEST_CASE("LinearRows: a column that is not of its declared form throws Error naming it", "[trace][linear_rows]")
{
  Loop l;
  SECTION("declared affine, but quadratic in s")
  {
    l.columns.push_back({"s_squared",
                         "m^2",
                         [](const dae::ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd&) {
                           const double s = y[dae.layout().q()];
                           return s * s;
                         },
                         trace::Column::Form::affine,
                         nullptr,
                         {}});
    CHECK_THROWS_AS(trace::LinearRows(l.loop, l.dae, l.columns), Error);
    CHECK_THROWS_WITH(trace::LinearRows(l.loop, l.dae, l.columns),
                      Catch::StartsWith("trace column s_squared is declared affine but its value is not"));
  }
  SECTION("declared an energy whose weights are not the value's")
  {
    trace::Column& spring = l.columns.back();
    auto wrong = std::make_shared<trace::Energy>(*spring.energy);
    wrong->wq.coeffRef(1, 1) *= 2.0;  // the value still computes ½k_w y²
    spring.energy = wrong;
    CHECK_THROWS_WITH(trace::LinearRows(l.loop, l.dae, l.columns),
                      Catch::StartsWith("trace column plate_spring is declared an energy but its value is not"));
  }
  SECTION("the check follows the disturbance: a column affine only at d = 0")
  {
    // d·s² vanishes at d = 0 (affine there, the constructor accepts it), not at d = 2.
    l.columns.push_back({"d_s_squared",
                         "",
                         [](const dae::ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd&) {
                           const double s = y[dae.layout().q()];
                           return dae.disturbance()[0] * s * s;
                         },
                         trace::Column::Form::affine,
                         nullptr,
                         {}});
    trace::LinearRows rows(l.loop, l.dae, l.columns);
    l.disturb(2.0);
    CHECK_THROWS_WITH(rows.update_disturbance(), Catch::Contains("d_s_squared is declared affine"));
  }
}
