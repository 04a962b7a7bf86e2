#include "flexarm/models/arm/continuum.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <unsupported/Eigen/MatrixFunctions>

#include "flexarm/analysis/balance.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/arm/discretization.hpp"
#include "flexarm/models/arm/natural_frequencies.hpp"

namespace flexarm::models::arm {

using Complex = std::complex<double>;

namespace {

constexpr int U = Section::u, PSI = Section::psi, MOMENT = Section::moment, SHEAR = Section::shear,
              TWIST = Section::twist, TORQUE = Section::torque;

/// One side of the root, the slider or the motor: its hub, the beam's load on it, its names and
/// its place among the hub unknowns (`slot`: the slider 0, the motor 1).
struct HubSide {
  std::size_t slot;
  const Hub* hub;
  int load;                    ///< Q(0) on the slider, M(0) on the motor
  const char* name;            ///< as arm::hub_names: "slider", "motor"
  const char* actuator;        ///< "slider_force", "hub_torque"
  const char* position;        ///< the readings "s", "theta"
  const char* rate;            ///< "s_dot", "theta_dot"
  const char* drive_reaction;  ///< a locked or prescribed drive's multiplier: "slider_force_reaction"
  const char* load_reaction;   ///< the consistent reaction: "root_shear_reaction", "root_moment_reaction"
  ContinuumClosedLoop::Channel disturbance, motion;
};

std::array<HubSide, 2> hub_sides(const ArmDescription& a)
{
  using C = ContinuumClosedLoop;
  return {{{0, &a.slider, SHEAR, "slider", "slider_force", "s", "s_dot", "slider_force_reaction", "root_shear_reaction",
            C::slider_disturbance, C::slider_motion},
           {1, &a.motor, MOMENT, "motor", "hub_torque", "theta", "theta_dot", "hub_torque_reaction",
            "root_moment_reaction", C::motor_disturbance, C::motor_motion}}};
}

/// The side whose actuator is `actuator` and whose hub the arm has.
const HubSide* actuated_side(const std::array<HubSide, 2>& sides, const std::string& actuator)
{
  for (const HubSide& h : sides)
    if (h.hub->present && actuator == h.actuator) return &h;
  return nullptr;
}

/// Unknowns X: the section state at each node, then the hub coordinates, the commands, the
/// drives' multipliers (each per hub side's slot) and the contact multiplier.
struct Layout {
  int n = 4;                  ///< state per section: (u, ψ, M, Q) (+ (φ̃, T) with torsion)
  std::vector<double> nodes;  ///< x of each node, 0 … l
  int gauge_node = -1;        ///< the node at the strain gauge, if any
  [[nodiscard]] Eigen::Index y(int node, int c) const { return Eigen::Index(node) * n + c; }
  [[nodiscard]] Eigen::Index extra() const { return Eigen::Index(nodes.size()) * n; }
  [[nodiscard]] Eigen::Index coordinate(std::size_t slot) const { return extra() + Eigen::Index(slot); }  // S, Θ
  [[nodiscard]] Eigen::Index command(std::size_t slot) const { return extra() + 2 + Eigen::Index(slot); }
  [[nodiscard]] Eigen::Index multiplier(std::size_t slot) const { return extra() + 4 + Eigen::Index(slot); }
  [[nodiscard]] Eigen::Index lambda() const { return extra() + 6; }
  [[nodiscard]] Eigen::Index size() const { return extra() + 7; }
  [[nodiscard]] int last() const { return int(nodes.size()) - 1; }
};

/// `members` equal members, with a node inserted at the strain gauge unless one lies there.
Layout layout(const ContinuumArm& c, int members)
{
  const double l = c.arm.beam.length;
  Layout L;
  L.n = c.arm.torsion.present ? 6 : 4;
  for (int j = 0; j <= members; ++j) L.nodes.push_back(l * j / members);
  if (c.gauge_position) {
    const double rg = *c.gauge_position;
    auto it = std::lower_bound(L.nodes.begin(), L.nodes.end(), rg);
    if (it != L.nodes.end() && std::abs(*it - rg) <= 1e-12 * l) L.gauge_node = int(it - L.nodes.begin());
    else if (it != L.nodes.begin() && std::abs(*(it - 1) - rg) <= 1e-12 * l)
      L.gauge_node = int(it - L.nodes.begin()) - 1;
    else {
      L.gauge_node = int(it - L.nodes.begin());
      L.nodes.insert(it, rg);
    }
  }
  return L;
}

/// A linear combination of the unknowns and of the two disturbances (per hub side's slot).
struct Lin {
  std::vector<std::pair<Eigen::Index, Complex>> x;
  Complex d[2] = {0.0, 0.0};  ///< on slider_force's, hub_torque's disturbance
  Lin& add(Eigen::Index i, Complex c)
  {
    x.emplace_back(i, c);
    return *this;
  }
};

/// The reading `r` as a combination of the unknowns at s, in the arm's own w, φ (σ), elastic
/// loads without the Kelvin–Voigt part, as the FE readings, which are stiffness × strain; none
/// where the arm does not define it (docs/theory.md §12).
std::optional<Lin> reading(const ContinuumArm& c, const Layout& L, Complex s, const std::string& r)
{
  const ArmDescription& a = c.arm;
  const double l = a.beam.length, sigma = a.sign();
  const Complex kv = 1.0 + c.stiffness_damping * s, s2 = s * s;
  const int E = L.last();
  const bool twist = a.torsion.present;
  Lin f;
  for (const HubSide& h : hub_sides(a)) {
    if (!h.hub->present) continue;
    if (r == h.position) return f.add(L.coordinate(h.slot), 1.0);
    if (r == h.rate) return f.add(L.coordinate(h.slot), s);
    if (r == h.drive_reaction) {
      if (h.hub->drive.drive == Drive::actuated) return std::nullopt;
      return f.add(L.multiplier(h.slot), 1.0);
    }
    if (r == h.load_reaction) {  // σ(inertia · s²q − command − μ − d)
      f.add(L.coordinate(h.slot), sigma * h.hub->inertia * s2)
          .add(L.command(h.slot), -sigma)
          .add(L.multiplier(h.slot), -sigma);
      f.d[h.slot] = -sigma;
      return f;
    }
  }
  if (r == "contact_force") return f.add(L.lambda(), -1.0);
  if (r == "root_shear") return f.add(L.y(0, SHEAR), sigma / kv);
  if (r == "root_shear_rate") return f.add(L.y(0, SHEAR), sigma * s / kv);
  if (r == "root_moment") return f.add(L.y(0, MOMENT), sigma / kv);
  if (r == "root_moment_rate") return f.add(L.y(0, MOMENT), sigma * s / kv);
  if (r == "root_moment_gauge" && L.gauge_node >= 0) return f.add(L.y(L.gauge_node, MOMENT), sigma / kv);
  if (r == "torsion_moment" && twist) return f.add(L.y(0, TORQUE), sigma / kv);
  if (r == "w_tip") return f.add(L.y(E, U), sigma).add(L.coordinate(0), -sigma).add(L.coordinate(1), -sigma * l);
  if (r == "rotation_tip") return f.add(L.y(E, PSI), sigma).add(L.coordinate(1), -sigma);
  if (r == "phi_tip" && twist) return f.add(L.y(E, TWIST), sigma);
  return std::nullopt;
}

}  // namespace

Eigen::MatrixXcd field_matrix(const ArmDescription& a, Complex s, double stiffness_damping)
{
  const Complex kv = 1.0 + stiffness_damping * s, s2 = s * s;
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

struct ContinuumClosedLoop::System {
  Layout layout;
  Eigen::SparseMatrix<Complex> A;  ///< in scaled unknowns X̂ (X = diag(scale) X̂), rows scaled
  Eigen::MatrixXcd B;              ///< size × n_channels
  Eigen::SparseMatrix<Complex> C;  ///< outputs × size, on X̂
  Eigen::MatrixXcd D;              ///< outputs × n_channels (the disturbances read directly)
  double log_row_scale = 0.0;      ///< log of the factors the rows were divided by beyond their units
};

namespace {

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
  return dy.cwiseInverse().asDiagonal() * field_matrix(c.arm, s, c.stiffness_damping) * dy.asDiagonal();
}

/// The boundary system's rows as they are written, in the scaled unknowns X = diag(dc) X̂.
struct Rows {
  const Layout& L;
  Eigen::VectorXd dc;
  std::vector<Eigen::Triplet<Complex>> t;
  Eigen::MatrixXcd B;
  double log_row_scale = 0.0;
  Eigen::Index row = 0;

  /// One scaled row: Σ coefficient·X = rhs, divided by its largest entry. Boundary, hub and law
  /// rows mix terms like J s² with EI/l: each is equilibrated so (det 𝒜 keeps the factor, in
  /// log_row_scale, so it stays analytic in s).
  void put(const Lin& lin, std::initializer_list<std::pair<int, Complex>> rhs = {})
  {
    double scale = 0.0;
    for (const auto& [i, v] : lin.x) scale = std::max(scale, std::abs(v * dc[i]));
    if (!(scale > 0.0)) scale = 1.0;
    log_row_scale += std::log(scale);
    for (const auto& [i, v] : lin.x) t.emplace_back(row, i, v * dc[i] / scale);
    for (const auto& [ch, v] : rhs) B(row, ch) += v / scale;
    // A disturbance term in the row moves to the right-hand side.
    B(row, ContinuumClosedLoop::slider_disturbance) -= lin.d[0] / scale;
    B(row, ContinuumClosedLoop::motor_disturbance) -= lin.d[1] / scale;
    ++row;
  }
};

/// The scale of each unknown: the section state's at every node, then S, Θ, the commands (a
/// force, a moment), the multipliers (the same) and λ (a force).
Eigen::VectorXd unknown_scale(const Layout& L, const Eigen::VectorXd& dy)
{
  Eigen::VectorXd dc(L.size());
  for (int j = 0; j <= L.last(); ++j) dc.segment(L.y(j, 0), L.n) = dy;
  dc.tail(7) << dy[U], dy[PSI], dy[SHEAR], dy[MOMENT], dy[SHEAR], dy[MOMENT], dy[SHEAR];
  return dc;
}

/// Root: u = S, ψ = Θ, φ̃ = 0.
void root_rows(Rows& rows, bool twist)
{
  const Layout& L = rows.L;
  rows.put(Lin{}.add(L.y(0, U), 1.0).add(L.coordinate(0), -1.0));
  rows.put(Lin{}.add(L.y(0, PSI), 1.0).add(L.coordinate(1), -1.0));
  if (twist) rows.put(Lin{}.add(L.y(0, TWIST), 1.0));
}

/// Members: ŷ_j − Φ̂ ŷ_{j−1} = 0 in scaled states, Φ̂ = e^{Â a} (one exponential per distinct
/// length a).
void member_rows(Rows& rows, const Eigen::MatrixXcd& Ahat)
{
  const Layout& L = rows.L;
  std::map<double, Eigen::MatrixXcd> transfer;
  for (int j = 1; j <= L.last(); ++j) {
    const double len = L.nodes[std::size_t(j)] - L.nodes[std::size_t(j) - 1];
    auto it = transfer.find(len);
    if (it == transfer.end()) it = transfer.emplace(len, Eigen::MatrixXcd((Ahat * len).exp())).first;
    const Eigen::MatrixXcd& Phi = it->second;
    for (int r = 0; r < L.n; ++r) {
      rows.t.emplace_back(rows.row, L.y(j, r), 1.0);
      for (int q = 0; q < L.n; ++q)
        if (Phi(r, q) != 0.0) rows.t.emplace_back(rows.row, L.y(j - 1, q), -Phi(r, q));
      ++rows.row;
    }
  }
}

/// Tip: M = 0; m s²(u + e_zφ̃) + Q − λ = 0; m e_z s²(u + e_zφ̃) + J_x s²φ̃ + T − l_zλ = 0; contact.
void tip_rows(Rows& rows, const ArmDescription& a, Complex s2)
{
  const Layout& L = rows.L;
  const TipBody& tip = a.tip;
  const bool twist = a.torsion.present;
  const int E = L.last();
  rows.put(Lin{}.add(L.y(E, MOMENT), 1.0));
  {
    Lin f;
    f.add(L.y(E, U), tip.mass * s2).add(L.y(E, SHEAR), 1.0).add(L.lambda(), -1.0);
    if (twist) f.add(L.y(E, TWIST), tip.mass * tip.com_offset * s2);
    rows.put(f);
  }
  if (twist) {
    Lin f;
    f.add(L.y(E, U), tip.mass * tip.com_offset * s2)
        .add(L.y(E, TWIST), (tip.mass * tip.com_offset * tip.com_offset + tip.inertia_x) * s2)
        .add(L.y(E, TORQUE), 1.0)
        .add(L.lambda(), -tip.contact_offset);
    rows.put(f);
  }
  Lin g;
  g.add(L.y(E, U), 1.0);
  if (twist && tip.contact_offset != 0.0) g.add(L.y(E, TWIST), tip.contact_offset);
  rows.put(g);
}

/// A hub: inertia s²q − (its load at x = 0) − command − μ = d; a drive's row (μ = 0 where the
/// actuator drives it, else q = g(s)). An absent hub: q = μ = 0 (its command's row: law_rows).
void hub_rows(Rows& rows, const HubSide& h, Complex s2)
{
  const Layout& L = rows.L;
  const Eigen::Index q = L.coordinate(h.slot);
  if (!h.hub->present) {
    rows.put(Lin{}.add(q, 1.0));
    rows.put(Lin{}.add(L.multiplier(h.slot), 1.0));
    return;
  }
  rows.put(Lin{}
               .add(q, h.hub->inertia * s2)
               .add(L.y(0, h.load), -1.0)
               .add(L.command(h.slot), -1.0)
               .add(L.multiplier(h.slot), -1.0),
           {{h.disturbance, 1.0}});
  if (h.hub->drive.drive == Drive::actuated) rows.put(Lin{}.add(L.multiplier(h.slot), 1.0));
  else rows.put(Lin{}.add(q, 1.0), {{h.motion, 1.0}});
}

/// The hub's command: u − Σ gain·m = c₀ where the law commands it (a reading's disturbance term
/// moves right with the opposite sign), else u = 0.
void law_rows(Rows& rows, const HubSide& h, const ContinuumClosedLoop::Law& law,
              const std::function<Lin(const std::string&)>& read)
{
  const Layout& L = rows.L;
  const auto it = h.hub->present ? std::find(law.side.begin(), law.side.end(), h.slot) : law.side.end();
  if (it == law.side.end()) {
    rows.put(Lin{}.add(L.command(h.slot), 1.0));
    return;
  }
  const auto i = Eigen::Index(it - law.side.begin());
  Lin u;
  u.add(L.command(h.slot), 1.0);
  for (std::size_t r = 0; r < law.readings.size(); ++r) {
    const double g = law.gain(i, Eigen::Index(r));
    if (g == 0.0) continue;
    const Lin m = read(law.readings[r]);
    for (const auto& [j, v] : m.x) u.add(j, -g * v);
    u.d[0] -= g * m.d[0];
    u.d[1] -= g * m.d[1];
  }
  rows.put(u, {{ContinuumClosedLoop::setpoints, law.c0[i]}});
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
  const std::array<HubSide, 2> sides = hub_sides(a);
  if (controller) {
    if (!controller->is_linear() || controller->n_states() != 0)
      throw ConfigError("the continuum reference needs a linear, stateless control law; " + controller->name() +
                        " is not");
    law_.readings = controller->readings();
    for (const auto& r : law_.readings)
      if (!has_reading(r))
        throw ConfigError("the control law reads " + r + ", which the continuum arm does not define");
    for (const auto& act : controller->actuators()) {
      const HubSide* h = actuated_side(sides, act);
      if (!h) throw ConfigError("the control law commands " + act + ", which this arm does not have");
      law_.side.push_back(h->slot);
    }
    control::Linearization lin;
    const auto nc = Eigen::Index(law_.side.size()), nr = Eigen::Index(law_.readings.size());
    lin.resize(nc, nr, 0);
    const Eigen::VectorXd m0 = Eigen::VectorXd::Zero(nr), x0 = Eigen::VectorXd::Zero(0);
    controller->linearize(0.0, m0, x0, lin);
    law_.gain = lin.command_by_reading;
    law_.c0 = Eigen::VectorXd::Zero(nc);
    controller->command(0.0, m0, x0, law_.c0);
  }
  for (const auto& o : outputs_) {
    if (o.kind == Output::Kind::reading && !has_reading(o.name))
      throw ConfigError("the continuum arm does not define the reading " + o.name);
    if (o.kind == Output::Kind::command && !actuated_side(sides, o.name))
      throw ConfigError("the continuum arm has no actuator " + o.name);
  }
}

bool ContinuumClosedLoop::has_reading(const std::string& r) const
{
  return reading(*arm_, layout(*arm_, 1), 0.0, r).has_value();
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
  const Complex s2 = s * s;
  System sys;
  sys.layout = layout(c, members);
  const Layout& L = sys.layout;
  const Eigen::Index N = L.size();
  Rows rows{L, unknown_scale(L, state_scale(c, s, L.n)), {}, Eigen::MatrixXcd::Zero(N, n_channels)};
  const auto read = [&](const std::string& r) { return reading(c, L, s, r).value(); };

  root_rows(rows, a.torsion.present);
  member_rows(rows, scaled_field_matrix(c, s));
  tip_rows(rows, a, s2);
  for (const HubSide& h : hub_sides(a)) {
    hub_rows(rows, h, s2);
    law_rows(rows, h, law_, read);
  }
  if (rows.row != N)
    throw Error("ContinuumClosedLoop: " + std::to_string(rows.row) + " equations for " + std::to_string(N) +
                " unknowns");
  sys.A.resize(N, N);
  sys.A.setFromTriplets(rows.t.begin(), rows.t.end());
  sys.B = std::move(rows.B);
  sys.log_row_scale = rows.log_row_scale;

  // The outputs: a command is its unknown, a reading its combination (the disturbances directly).
  const auto no = Eigen::Index(outputs_.size());
  std::vector<Eigen::Triplet<Complex>> tc;
  sys.D = Eigen::MatrixXcd::Zero(no, n_channels);
  for (Eigen::Index o = 0; o < no; ++o) {
    const Output& out = outputs_[std::size_t(o)];
    const Lin f = out.kind == Output::Kind::command
                      ? Lin{}.add(L.command(actuated_side(hub_sides(a), out.name)->slot), 1.0)
                      : read(out.name);
    for (const auto& [j, v] : f.x) tc.emplace_back(o, j, v * rows.dc[j]);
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

namespace {

/// Every arm's analysis::Continuum: the closed loop of ContinuumClosedLoop, the FE arm of the
/// same description for its guesses, the natural frequencies of natural_frequencies.hpp.
class ArmContinuum final : public analysis::Continuum {
 public:
  ArmContinuum(std::shared_ptr<const ContinuumArm> arm, std::array<Eigen::Index, 2> coordinates,
               std::string unavailable)
      : arm_(std::move(arm)), coordinates_(coordinates), unavailable_(std::move(unavailable))
  {
  }

  [[nodiscard]] std::string closed_loop_unavailable() const override { return unavailable_; }

  [[nodiscard]] analysis::LaplaceModel close(const control::Controller* law,
                                             const std::vector<analysis::ContinuumOutput>& outputs) const override
  {
    const auto loop = std::make_shared<const ContinuumClosedLoop>(arm_, law, outputs);
    return {[loop](Complex s) { return loop->transfer(s); },
            [loop](Complex s, int members) { return loop->determinant(s, members); },
            [loop](double s_abs) { return loop->members_for(s_abs); }};
  }

  [[nodiscard]] std::vector<analysis::ContinuumChannel> channels() const override
  {
    using Kind = analysis::ContinuumChannel::Kind;
    std::vector<analysis::ContinuumChannel> out(ContinuumClosedLoop::n_channels);
    out[ContinuumClosedLoop::setpoints] = {Kind::setpoints, "setpoints", nullptr};
    for (const HubSide& h : hub_sides(arm_->arm)) {
      const HubDrive& drive = h.hub->drive;
      const bool prescribed = h.hub->present && drive.drive == Drive::prescribed;
      out[std::size_t(h.disturbance)] = {Kind::disturbance, h.actuator, nullptr};
      out[std::size_t(h.motion)] = {Kind::motion, h.name, prescribed ? drive.motion : nullptr, drive.location};
    }
    return out;
  }

  [[nodiscard]] bool defines(const std::string& r) const override
  {
    return reading(*arm_, layout(*arm_, 1), 0.0, r).has_value();
  }

  [[nodiscard]] bool continuous(const std::string& r) const override
  {
    if (r == "root_shear_rate" || r == "root_moment_rate") return false;
    for (const HubSide& h : hub_sides(arm_->arm)) {
      if (r == h.drive_reaction) return false;
      // A locked hub's coordinate is 0 by its constraint: its terms are round-off alone.
      if (h.hub->drive.drive == Drive::locked && (r == h.position || r == h.rate)) return false;
    }
    return true;
  }

  [[nodiscard]] dae::MechanicalSystem guess_system(int elements) const override
  {
    ArmDiscretizationOptions o;
    o.elements = elements;
    o.damping.beta = arm_->stiffness_damping;
    o.gauge_position = arm_->gauge_position;
    return assemble_arm(arm_->arm, o).system;
  }

  [[nodiscard]] double stiffness_damping() const override { return arm_->stiffness_damping; }

  [[nodiscard]] std::string describe_drives(bool controlled) const override
  {
    return arm::describe_drives(arm_->arm, controlled);
  }

  [[nodiscard]] std::vector<double> natural_frequencies(const std::vector<Eigen::Index>& held, int count) const override
  {
    const auto is_held = [&](Eigen::Index i) { return i >= 0 && std::find(held.begin(), held.end(), i) != held.end(); };
    return arm::natural_frequencies(arm_->arm, {is_held(coordinates_[0]), is_held(coordinates_[1])}, count);
  }

 private:
  std::shared_ptr<const ContinuumArm> arm_;
  std::array<Eigen::Index, 2> coordinates_;  ///< s and θ in the FE system (−1: no such hub)
  std::string unavailable_;
};

}  // namespace

std::shared_ptr<const analysis::Continuum> continuum_of(const ArmDiscretization& disc, double modal_ratio)
{
  std::string unavailable;
  if (disc.options.damping.alpha != 0.0)
    unavailable = "mass-proportional damping (damping.rayleigh.alpha) acts on the FE arm's relative coordinates and "
                  "has no continuum counterpart here";
  else if (modal_ratio != 0.0)
    unavailable = "modal damping (damping.modal_ratio) is defined on the FE arm's modes only";
  auto a = std::make_shared<ContinuumArm>();
  a->arm = disc.arm;
  a->stiffness_damping = disc.options.damping.beta;
  a->gauge_position = disc.options.gauge_position;
  return std::make_shared<ArmContinuum>(std::move(a), std::array<Eigen::Index, 2>{disc.dofs.s(), disc.dofs.theta()},
                                        std::move(unavailable));
}

}  // namespace flexarm::models::arm
