#include "flexarm/models/arm/continuum.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <unsupported/Eigen/MatrixFunctions>

#include "flexarm/analysis/balance.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/arm/discretization.hpp"

namespace flexarm::models::arm {

using Complex = std::complex<double>;

ContinuumOf continuum_of(const ArmDiscretization& disc, double modal_ratio)
{
  ContinuumOf out;
  if (disc.options.damping.alpha != 0.0) {
    out.unavailable =
        "mass-proportional damping (damping.rayleigh.alpha) acts on the FE arm's relative coordinates and "
        "has no continuum counterpart here";
    return out;
  }
  if (modal_ratio != 0.0) {
    out.unavailable = "modal damping (damping.modal_ratio) is defined on the FE arm's modes only";
    return out;
  }
  auto a = std::make_shared<ContinuumArm>();
  a->arm = disc.arm;
  a->stiffness_damping = disc.options.damping.beta;
  a->gauge_position = disc.options.gauge_position;
  out.arm = std::move(a);
  return out;
}

namespace {

/// Unknowns X: the section state at each node, then the hub coordinates, the commands, the
/// drives' multipliers and the contact multiplier.
struct Layout {
  int n = 4;                  ///< state per section: (u, ψ, M, Q) (+ (φ̃, T) with torsion)
  std::vector<double> nodes;  ///< x of each node, 0 … l
  [[nodiscard]] Eigen::Index y(int node, int c) const { return Eigen::Index(node) * n + c; }
  [[nodiscard]] Eigen::Index extra() const { return Eigen::Index(nodes.size()) * n; }
  [[nodiscard]] Eigen::Index S() const { return extra(); }
  [[nodiscard]] Eigen::Index theta() const { return extra() + 1; }
  [[nodiscard]] Eigen::Index command(int hub) const { return extra() + 2 + hub; }     // 0 slider, 1 motor
  [[nodiscard]] Eigen::Index multiplier(int hub) const { return extra() + 4 + hub; }  // a drive's μ
  [[nodiscard]] Eigen::Index lambda() const { return extra() + 6; }
  [[nodiscard]] Eigen::Index size() const { return extra() + 7; }
  [[nodiscard]] int last() const { return int(nodes.size()) - 1; }
};

enum State { U = 0, PSI = 1, MOMENT = 2, SHEAR = 3, TWIST = 4, TORQUE = 5 };

/// A linear combination of the unknowns and of the two disturbances.
struct Lin {
  std::vector<std::pair<Eigen::Index, Complex>> x;
  Complex d[2] = {0.0, 0.0};  ///< on slider_force's, hub_torque's disturbance
  Lin& add(Eigen::Index i, Complex c)
  {
    x.emplace_back(i, c);
    return *this;
  }
};

}  // namespace

struct ContinuumClosedLoop::System {
  Layout layout;
  Eigen::SparseMatrix<Complex> A;  ///< in scaled unknowns X̂ (X = diag(scale) X̂), rows scaled
  Eigen::MatrixXcd B;              ///< size × n_channels
  Eigen::SparseMatrix<Complex> C;  ///< outputs × size, on X̂
  Eigen::MatrixXcd D;              ///< outputs × n_channels (the disturbances read directly)
  double log_row_scale = 0.0;      ///< log of the factors the rows were divided by beyond their units
};

namespace {

/// y' = A y for the section state (u, ψ, M, Q[, φ̃, T]) at s (the class comment's equations).
Eigen::MatrixXcd field_matrix(const ContinuumArm& c, Complex s)
{
  const ArmDescription& a = c.arm;
  const Complex kv = 1.0 + c.stiffness_damping * s, s2 = s * s;
  const int n = a.torsion.present ? 6 : 4;
  Eigen::MatrixXcd A = Eigen::MatrixXcd::Zero(n, n);
  A(U, PSI) = 1.0;
  A(PSI, MOMENT) = 1.0 / (a.beam.bending_stiffness * kv);
  A(MOMENT, SHEAR) = -1.0;
  A(SHEAR, U) = a.beam.mass_per_length * s2;
  if (a.beam.theory == BeamTheory::timoshenko) {
    A(U, SHEAR) = 1.0 / (a.beam.shear_stiffness * kv);
    A(MOMENT, PSI) = a.beam.rotary_inertia_per_length * s2;
  }
  if (a.torsion.present) {
    A(TWIST, TORQUE) = 1.0 / (a.torsion.stiffness * kv);
    A(TORQUE, TWIST) = a.torsion.inertia_per_length * s2;
  }
  return A;
}

/// Magnitudes of the section state at s: a wave e^{κx} has ψ ~ κu, M ~ EIκ²u, Q ~ EIκ³u, and
/// the torsion moment ~ GJκ_tφ̃ (κ at least 1/l). Unknowns scaled by them keep the system's
/// columns balanced at every frequency.
struct Magnitudes {
  double k, kt;
};
Magnitudes magnitudes(const ContinuumArm& c, Complex s)
{
  const ArmDescription& a = c.arm;
  const double l = a.beam.length, w = std::abs(s);
  double k = std::pow(a.beam.mass_per_length * w * w / a.beam.bending_stiffness, 0.25);
  if (a.beam.theory == BeamTheory::timoshenko)
    k = std::max({k, w * std::sqrt(a.beam.mass_per_length / a.beam.shear_stiffness),
                  w * std::sqrt(a.beam.rotary_inertia_per_length / a.beam.bending_stiffness)});
  const double kt = a.torsion.present ? w * std::sqrt(a.torsion.inertia_per_length / a.torsion.stiffness) : 0.0;
  return {std::max(k, 1.0 / l), std::max(kt, 1.0 / l)};
}
Eigen::VectorXd state_scale(const ContinuumArm& c, Complex s, int n)
{
  const Magnitudes m = magnitudes(c, s);
  const double EI = c.arm.beam.bending_stiffness;
  Eigen::VectorXd d(n);
  d.head(4) << 1.0, m.k, EI * m.k * m.k, EI * m.k * m.k * m.k;
  if (n == 6) d.tail(2) << 1.0, c.arm.torsion.stiffness * m.kt;
  return d;
}

/// The field matrix in the scaled state ŷ = diag(state_scale)⁻¹ y: Â = D⁻¹AD, entries of the
/// order of the wavenumber.
Eigen::MatrixXcd scaled_field_matrix(const ContinuumArm& c, Complex s)
{
  const Eigen::VectorXd dy = state_scale(c, s, c.arm.torsion.present ? 6 : 4);
  return dy.cwiseInverse().asDiagonal() * field_matrix(c, s) * dy.asDiagonal();
}

}  // namespace

ContinuumClosedLoop::ContinuumClosedLoop(std::shared_ptr<const ContinuumArm> arm, const control::Controller* controller,
                                         std::vector<Output> outputs)
    : arm_(std::move(arm)), outputs_(std::move(outputs))
{
  if (!arm_) throw Error("ContinuumClosedLoop: no arm");
  const ArmDescription& a = arm_->arm;
  if (a.beam.theory == BeamTheory::timoshenko && !(a.beam.shear_stiffness > 0.0))
    throw ConfigError("the continuum Timoshenko arm needs a shear stiffness > 0");
  if (controller) {
    if (!controller->is_linear() || controller->n_states() != 0)
      throw ConfigError("the continuum reference needs a linear, stateless control law; " + controller->name() +
                        " is not");
    law_readings_ = controller->readings();
    for (const auto& r : law_readings_)
      if (!has_reading(r))
        throw ConfigError("the control law reads " + r + ", which the continuum arm does not define");
    for (const auto& act : controller->actuators()) {
      const int hub = act == "slider_force" ? 0 : act == "hub_torque" ? 1 : -1;
      if (hub < 0 || !(hub == 0 ? a.slider.present : a.motor.present))
        throw ConfigError("the control law commands " + act + ", which this arm does not have");
      commanded_.push_back(hub);
    }
    control::Linearization lin;
    const auto nc = Eigen::Index(commanded_.size()), nr = Eigen::Index(law_readings_.size());
    lin.resize(nc, nr, 0);
    const Eigen::VectorXd m0 = Eigen::VectorXd::Zero(nr), x0 = Eigen::VectorXd::Zero(0);
    controller->linearize(0.0, m0, x0, lin);
    gain_ = lin.command_by_reading;
    c0_ = Eigen::VectorXd::Zero(nc);
    controller->command(0.0, m0, x0, c0_);
  }
  for (const auto& o : outputs_) {
    if (o.kind == Output::Kind::reading && !has_reading(o.name))
      throw ConfigError("the continuum arm does not define the reading " + o.name);
    if (o.kind == Output::Kind::command &&
        !((o.name == "slider_force" && a.slider.present) || (o.name == "hub_torque" && a.motor.present)))
      throw ConfigError("the continuum arm has no actuator " + o.name);
  }
}

bool ContinuumClosedLoop::has_reading(const std::string& r) const
{
  const ArmDescription& a = arm_->arm;
  const bool slider = a.slider.present, motor = a.motor.present, twist = a.torsion.present;
  if (r == "s" || r == "s_dot" || r == "root_shear_reaction") return slider;
  if (r == "theta" || r == "theta_dot" || r == "root_moment_reaction") return motor;
  if (r == "slider_force_reaction") return slider && a.slider.drive.drive != Drive::actuated;
  if (r == "hub_torque_reaction") return motor && a.motor.drive.drive != Drive::actuated;
  if (r == "torsion_moment" || r == "phi_tip") return twist;
  if (r == "root_moment_gauge") return arm_->gauge_position.has_value();
  return r == "contact_force" || r == "root_shear" || r == "root_shear_rate" || r == "root_moment" ||
         r == "root_moment_rate" || r == "w_tip" || r == "rotation_tip";
}

double ContinuumClosedLoop::frequency_scale() const
{
  const Beam& b = arm_->arm.beam;
  return 3.5 * std::sqrt(b.bending_stiffness / (b.mass_per_length * std::pow(b.length, 4)));
}

int ContinuumClosedLoop::members_for(double s_abs) const
{
  // The field matrix's entries (1, 1/EI, ρω², …) span many orders of magnitude at high ω, where
  // an eigensolver's error ε‖A‖ would swamp the wavenumbers (|λ| = 1205 for k = 707 at 1e6 rad/s
  // on the unit tests' arm): its eigenvalues are taken after the exact similarity by the wave's
  // magnitudes (assemble()'s scaling), balanced on top (Timoshenko's and torsion's waves).
  const Complex s(0.0, std::max(s_abs, frequency_scale()));
  Eigen::VectorXd d;
  const Eigen::VectorXcd lambda = analysis::balance(scaled_field_matrix(*arm_, s), d).eigenvalues();
  double largest = 0.0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) largest = std::max(largest, std::abs(lambda[i]));
  return std::max(2, int(std::ceil(largest * arm_->arm.beam.length / 1.5)));
}

ContinuumClosedLoop::System ContinuumClosedLoop::assemble(Complex s, int members) const
{
  const ContinuumArm& c = *arm_;
  const ArmDescription& a = c.arm;
  const double l = a.beam.length, sigma = a.sign();
  const Complex kv = 1.0 + c.stiffness_damping * s, s2 = s * s;
  const bool twist = a.torsion.present;

  System sys;
  Layout& L = sys.layout;
  L.n = twist ? 6 : 4;
  for (int j = 0; j <= members; ++j) L.nodes.push_back(l * j / members);
  int gauge_node = -1;
  if (c.gauge_position) {
    const double rg = *c.gauge_position;
    auto it = std::lower_bound(L.nodes.begin(), L.nodes.end(), rg);
    if (it != L.nodes.end() && std::abs(*it - rg) <= 1e-12 * l) gauge_node = int(it - L.nodes.begin());
    else if (it != L.nodes.begin() && std::abs(*(it - 1) - rg) <= 1e-12 * l) gauge_node = int(it - L.nodes.begin()) - 1;
    else {
      gauge_node = int(it - L.nodes.begin());
      L.nodes.insert(it, rg);
    }
  }
  const Eigen::Index N = L.size();
  const Eigen::VectorXd dy = state_scale(c, s, L.n);
  Eigen::VectorXd dc(N);  // X = diag(dc) X̂
  for (int j = 0; j <= L.last(); ++j) dc.segment(L.y(j, 0), L.n) = dy;
  dc.tail(7) << dy[U], dy[PSI], dy[SHEAR], dy[MOMENT], dy[SHEAR], dy[MOMENT], dy[SHEAR];

  std::vector<Eigen::Triplet<Complex>> t;
  sys.B = Eigen::MatrixXcd::Zero(N, n_channels);
  Eigen::Index row = 0;
  // One scaled row: Σ coefficient·X = rhs, divided by `scale`.
  // Boundary, hub and law rows mix terms like J s² with EI/l: each is equilibrated by its
  // largest entry (det 𝒜 keeps the factor, in log_row_scale, so it stays analytic in s).
  auto put = [&](const Lin& lin, std::initializer_list<std::pair<int, Complex>> rhs = {}) {
    double scale = 0.0;
    for (const auto& [i, v] : lin.x) scale = std::max(scale, std::abs(v * dc[i]));
    if (!(scale > 0.0)) scale = 1.0;
    sys.log_row_scale += std::log(scale);
    for (const auto& [i, v] : lin.x) t.emplace_back(row, i, v * dc[i] / scale);
    for (const auto& [ch, v] : rhs) sys.B(row, ch) += v / scale;
    // A disturbance term in the row moves to the right-hand side.
    sys.B(row, slider_disturbance) -= lin.d[0] / scale;
    sys.B(row, motor_disturbance) -= lin.d[1] / scale;
    ++row;
  };
  const int E = L.last();

  // Root: u = S, ψ = Θ, φ̃ = 0.
  put(Lin{}.add(L.y(0, U), 1.0).add(L.S(), -1.0));
  put(Lin{}.add(L.y(0, PSI), 1.0).add(L.theta(), -1.0));
  if (twist) put(Lin{}.add(L.y(0, TWIST), 1.0));
  // Members: ŷ_j − Φ̂ ŷ_{j−1} = 0 in scaled states (one exponential per distinct length).
  const Eigen::MatrixXcd Ahat = scaled_field_matrix(c, s);
  std::map<double, Eigen::MatrixXcd> transfer;
  for (int j = 1; j <= E; ++j) {
    const double len = L.nodes[std::size_t(j)] - L.nodes[std::size_t(j) - 1];
    auto it = transfer.find(len);
    if (it == transfer.end()) it = transfer.emplace(len, Eigen::MatrixXcd((Ahat * len).exp())).first;
    const Eigen::MatrixXcd& Phi = it->second;
    for (int r = 0; r < L.n; ++r) {
      t.emplace_back(row, L.y(j, r), 1.0);
      for (int q = 0; q < L.n; ++q)
        if (Phi(r, q) != 0.0) t.emplace_back(row, L.y(j - 1, q), -Phi(r, q));
      ++row;
    }
  }
  // Tip: M = 0; m s²(u + e_zφ̃) + Q − λ = 0; m e_z s²(u + e_zφ̃) + J_x s²φ̃ + T − l_zλ = 0; contact.
  const TipBody& tip = a.tip;
  put(Lin{}.add(L.y(E, MOMENT), 1.0));
  {
    Lin f;
    f.add(L.y(E, U), tip.mass * s2).add(L.y(E, SHEAR), 1.0).add(L.lambda(), -1.0);
    if (twist) f.add(L.y(E, TWIST), tip.mass * tip.com_offset * s2);
    put(f);
  }
  if (twist) {
    Lin f;
    f.add(L.y(E, U), tip.mass * tip.com_offset * s2)
        .add(L.y(E, TWIST), (tip.mass * tip.com_offset * tip.com_offset + tip.inertia_x) * s2)
        .add(L.y(E, TORQUE), 1.0)
        .add(L.lambda(), -tip.contact_offset);
    put(f);
  }
  {
    Lin g;
    g.add(L.y(E, U), 1.0);
    if (twist && tip.contact_offset != 0.0) g.add(L.y(E, TWIST), tip.contact_offset);
    put(g);
  }

  // Readings (in the arm's own w, φ: σ; elastic loads without the Kelvin–Voigt part, as the FE
  // readings, which are stiffness × strain).
  auto reading = [&](const std::string& r) -> Lin {
    Lin f;
    if (r == "s") return f.add(L.S(), 1.0);
    if (r == "s_dot") return f.add(L.S(), s);
    if (r == "theta") return f.add(L.theta(), 1.0);
    if (r == "theta_dot") return f.add(L.theta(), s);
    if (r == "contact_force") return f.add(L.lambda(), -1.0);
    if (r == "root_shear") return f.add(L.y(0, SHEAR), sigma / kv);
    if (r == "root_shear_rate") return f.add(L.y(0, SHEAR), sigma * s / kv);
    if (r == "root_moment") return f.add(L.y(0, MOMENT), sigma / kv);
    if (r == "root_moment_rate") return f.add(L.y(0, MOMENT), sigma * s / kv);
    if (r == "root_moment_gauge") return f.add(L.y(gauge_node, MOMENT), sigma / kv);
    if (r == "torsion_moment") return f.add(L.y(0, TORQUE), sigma / kv);
    if (r == "w_tip") return f.add(L.y(E, U), sigma).add(L.S(), -sigma).add(L.theta(), -sigma * l);
    if (r == "rotation_tip") return f.add(L.y(E, PSI), sigma).add(L.theta(), -sigma);
    if (r == "phi_tip") return f.add(L.y(E, TWIST), sigma);
    if (r == "slider_force_reaction") return f.add(L.multiplier(0), 1.0);
    if (r == "hub_torque_reaction") return f.add(L.multiplier(1), 1.0);
    if (r == "root_shear_reaction" || r == "root_moment_reaction") {
      const int hub = r == "root_shear_reaction" ? 0 : 1;
      const double inertia = hub == 0 ? a.slider.inertia : a.motor.inertia;
      f.add(hub == 0 ? L.S() : L.theta(), sigma * inertia * s2)
          .add(L.command(hub), -sigma)
          .add(L.multiplier(hub), -sigma);
      f.d[hub] = -sigma;
      return f;
    }
    throw Error("ContinuumClosedLoop: no reading " + r);
  };

  // Hubs: M s²S − Q(0) − F − μ = 0 (d on the right); a drive's row; the command's row.
  for (int hub = 0; hub < 2; ++hub) {
    const Hub& h = hub == 0 ? a.slider : a.motor;
    const Eigen::Index q = hub == 0 ? L.S() : L.theta();
    const Channel disturbance = hub == 0 ? slider_disturbance : motor_disturbance;
    const Channel motion = hub == 0 ? slider_motion : motor_motion;
    if (!h.present) {
      put(Lin{}.add(q, 1.0));
      put(Lin{}.add(L.multiplier(hub), 1.0));
      put(Lin{}.add(L.command(hub), 1.0));
      continue;
    }
    put(Lin{}
            .add(q, h.inertia * s2)
            .add(L.y(0, hub == 0 ? SHEAR : MOMENT), -1.0)
            .add(L.command(hub), -1.0)
            .add(L.multiplier(hub), -1.0),
        {{disturbance, 1.0}});
    if (h.drive.drive == Drive::actuated) put(Lin{}.add(L.multiplier(hub), 1.0));
    else put(Lin{}.add(q, 1.0), {{motion, 1.0}});
    const auto it = std::find(commanded_.begin(), commanded_.end(), hub);
    if (it == commanded_.end()) {
      put(Lin{}.add(L.command(hub), 1.0));
      continue;
    }
    // u − Σ gain·m = c₀ (a reading's disturbance term moves right with the opposite sign).
    const auto i = Eigen::Index(it - commanded_.begin());
    Lin law;
    law.add(L.command(hub), 1.0);
    for (std::size_t r = 0; r < law_readings_.size(); ++r) {
      const double g = gain_(i, Eigen::Index(r));
      if (g == 0.0) continue;
      const Lin m = reading(law_readings_[r]);
      for (const auto& [j, v] : m.x) law.add(j, -g * v);
      law.d[0] -= g * m.d[0];
      law.d[1] -= g * m.d[1];
    }
    put(law, {{setpoints, c0_[i]}});
  }
  if (row != N)
    throw Error("ContinuumClosedLoop: " + std::to_string(row) + " equations for " + std::to_string(N) + " unknowns");
  sys.A.resize(N, N);
  sys.A.setFromTriplets(t.begin(), t.end());

  const auto no = Eigen::Index(outputs_.size());
  std::vector<Eigen::Triplet<Complex>> tc;
  sys.D = Eigen::MatrixXcd::Zero(no, n_channels);
  for (Eigen::Index o = 0; o < no; ++o) {
    const Output& out = outputs_[std::size_t(o)];
    const Lin f = out.kind == Output::Kind::command ? Lin{}.add(L.command(out.name == "slider_force" ? 0 : 1), 1.0)
                                                    : reading(out.name);
    for (const auto& [j, v] : f.x) tc.emplace_back(o, j, v * dc[j]);
    sys.D(o, slider_disturbance) += f.d[0];
    sys.D(o, motor_disturbance) += f.d[1];
  }
  sys.C.resize(no, N);
  sys.C.setFromTriplets(tc.begin(), tc.end());
  return sys;
}

namespace {

using SparseLU = Eigen::SparseLU<Eigen::SparseMatrix<Complex>, Eigen::COLAMDOrdering<int>>;

void factorize(SparseLU& lu, Eigen::SparseMatrix<Complex>& A, Complex s)
{
  A.makeCompressed();
  lu.compute(A);
  if (lu.info() != Eigen::Success)
    throw Error("the continuum arm's boundary system is singular at s = " + std::to_string(s.real()) + " + " +
                std::to_string(s.imag()) + "i (a closed-loop pole)");
}

}  // namespace

Eigen::MatrixXcd ContinuumClosedLoop::transfer(Complex s) const
{
  System sys = assemble(s, members_for(std::abs(s)));
  SparseLU lu;
  factorize(lu, sys.A, s);
  const Eigen::MatrixXcd X = lu.solve(sys.B);
  return sys.C * X + sys.D;
}

Complex ContinuumClosedLoop::determinant(Complex s, int members) const
{
  System sys = assemble(s, members);
  SparseLU lu;
  sys.A.makeCompressed();
  lu.compute(sys.A);
  if (lu.info() != Eigen::Success) return 0.0;
  const Complex d = lu.determinant() * std::exp(sys.log_row_scale);
  if (!std::isfinite(d.real()) || !std::isfinite(d.imag()))
    throw Error("the continuum arm's characteristic determinant overflows at |s| = " + std::to_string(std::abs(s)));
  return d;
}

}  // namespace flexarm::models::arm
