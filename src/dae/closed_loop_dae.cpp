#include "flexarm/dae/closed_loop_dae.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Dense>

#include "flexarm/error.hpp"

namespace flexarm::dae {

using Index = Eigen::Index;
using Triplet = Eigen::Triplet<double>;
using Sparse = Eigen::SparseMatrix<double>;

ClosedLoopDae::ClosedLoopDae(const MechanicalSystem& system, const control::Controller& controller,
                             const OutputFilter& filter, const ContactLaw& contact)
    : system_(system), controller_(controller), filter_(filter), contact_(contact)
{
  check_shapes();
  bind_by_name();
  size_layout();
  build_jacobian_pattern();
}

void ClosedLoopDae::check_shapes() const
{
  const MechanicalSystem& system = system_;
  const OutputFilter& filter = filter_;
  if (!(filter.bandwidth >= 0.0)) throw Error("ClosedLoopDae: the filter bandwidth must be >= 0");
  if (system.B.rows() != system.n_dofs() || Index(system.actuators.size()) != system.B.cols())
    throw Error("ClosedLoopDae: B must be n_dofs x n_actuators, one column per declared actuator");
  if (contact_.unilateral && !(system.contact_row >= 0 && system.contact_row < system.n_constraints()))
    throw ConfigError("contact.type: unilateral needs a contact row, and this model declares none");
}

void ClosedLoopDae::set_contact_mode(ContactMode mode)
{
  if (mode == ContactMode::open && !contact_.unilateral) throw Error("ClosedLoopDae: a bilateral contact cannot open");
  mode_ = mode;
  if (contact_.unilateral) values_y_ = mode == ContactMode::open ? values_y_open_ : values_y_closed_;
}

namespace {

/// G_c x for the contact row c.
double contact_row_times(const Sparse& G, Index c, const Eigen::Ref<const Eigen::VectorXd>& x)
{
  double sum = 0.0;
  for (Index j = 0; j < G.outerSize(); ++j)
    for (Sparse::InnerIterator it(G, j); it; ++it)
      if (it.row() == c) sum += it.value() * x[it.col()];
  return sum;
}

}  // namespace

double ClosedLoopDae::gap(const ConstVector& y) const
{
  const Index c = system_.contact_row;
  return c < 0 ? 0.0 : -contact_row_times(system_.G, c, y.segment(layout_.q(), layout_.n_q));
}

double ClosedLoopDae::approach_rate(const ConstVector& y) const
{
  const Index c = system_.contact_row;
  return c < 0 ? 0.0 : contact_row_times(system_.G, c, y.segment(layout_.v(), layout_.n_q));
}

double ClosedLoopDae::contact_force(const ConstVector& y) const
{
  const Index c = system_.contact_row;
  return c < 0 ? 0.0 : -y[layout_.lambda() + c];
}

void ClosedLoopDae::bind_by_name()
{
  const MechanicalSystem& system = system_;
  const control::Controller& controller = controller_;
  // Once: the residual and Jacobian only ever see indices.
  const std::string who = "controller " + controller.name();
  command_of_actuator_.assign(std::size_t(system.n_actuators()), -1);
  try {
    for (const auto& name : controller.readings()) {
      (void)system.reading(name);  // throws, naming the declared readings
      readings_.push_back(system.find_reading(name));
    }
    for (const auto& name : controller.actuators()) {
      const Index a = system.actuator(name);
      if (command_of_actuator_[std::size_t(a)] >= 0) throw ConfigError("actuator '" + name + "' is commanded twice");
      command_of_actuator_[std::size_t(a)] = Index(commands_.size());
      commands_.push_back(a);
    }
  } catch (const ConfigError& e) {
    throw ConfigError(who + ": " + e.what());
  }
}

void ClosedLoopDae::size_layout()
{
  const MechanicalSystem& system = system_;
  const OutputFilter& filter = filter_;
  if (filter.bandwidth > 0.0) filter_input_ = &system.reading(filter.reading).functional;
  layout_.n_q = system.n_dofs();
  layout_.n_states = controller_.n_states();
  layout_.n_filter = filter.bandwidth > 0.0 ? 2 : 0;
  layout_.n_inputs = system.n_actuators();
  layout_.n_constraints = system.n_constraints();
  disturbance_ = Eigen::VectorXd::Zero(system.n_actuators());
  m_.setZero(Index(readings_.size()));
  u_.setZero(Index(commands_.size()));
  g_.setZero(layout_.n_states);
  lin_.resize(Index(commands_.size()), Index(readings_.size()), layout_.n_states);
}

void ClosedLoopDae::set_disturbance(const Eigen::VectorXd& d)
{
  if (d.size() != disturbance_.size()) throw Error("ClosedLoopDae: one disturbance per actuator");
  disturbance_ = d;
}

double ClosedLoopDae::read(const Functional& f, const ConstVector& y, const ConstVector& yp) const
{
  const StateLayout& L = layout_;
  double value = 0.0;
  for (const auto& term : f.terms) {
    double x = 0.0;
    switch (term.part) {
      case Part::q: x = y[L.q() + term.index]; break;
      case Part::v: x = y[L.v() + term.index]; break;
      case Part::a: x = yp[L.v() + term.index]; break;
      case Part::input: x = y[L.u() + term.index] + disturbance_[term.index]; break;
      case Part::multiplier: x = y[L.lambda() + term.index]; break;
    }
    value += term.coefficient * x;
  }
  return value;
}

void ClosedLoopDae::measure(const ConstVector& y, const ConstVector& yp) const
{
  for (std::size_t j = 0; j < readings_.size(); ++j) m_[Index(j)] = read(readings_[j], y, yp);
}

void ClosedLoopDae::residual(double t, const ConstVector& y, const ConstVector& yp, Vector r) const
{
  const StateLayout& L = layout_;
  const Index n = L.n_q, nc = L.n_constraints, ns = L.n_states, nu = L.n_inputs;
  const auto& S = system_;
  const auto q = y.segment(L.q(), n);
  const auto v = y.segment(L.v(), n);
  const auto x = y.segment(L.x(), ns);
  const auto u = y.segment(L.u(), nu);
  const auto lambda = y.segment(L.lambda(), nc);
  const auto mu = y.segment(L.mu(), nc);

  r.segment(L.q(), n) = yp.segment(L.q(), n) - v;
  r.segment(L.q(), n).noalias() += S.G.transpose() * mu;
  auto rv = r.segment(L.v(), n);
  rv.noalias() = S.M * yp.segment(L.v(), n);
  rv.noalias() += S.K * q;
  if (S.C.nonZeros() > 0) rv.noalias() += S.C * v;
  for (Index a = 0; a < nu; ++a)  // B(u + d), column by column: no temporary in the hot loop
    rv -= (u[a] + disturbance_[a]) * S.B.col(a);
  rv.noalias() -= S.G.transpose() * lambda;

  measure(y, yp);
  controller_.command(t, m_, x, u_);
  for (Index a = 0; a < nu; ++a) {
    const Index j = command_of_actuator_[std::size_t(a)];
    r[L.u() + a] = u[a] - (j >= 0 ? u_[j] : 0.0);
  }
  if (ns > 0) {
    controller_.state_rates(t, m_, x, g_);
    r.segment(L.x(), ns) = yp.segment(L.x(), ns) - g_;
  }
  if (L.n_filter > 0) {
    const double w = filter_.bandwidth, s1 = y[L.s()], s2 = y[L.s() + 1];
    r[L.s()] = yp[L.s()] - s2;
    r[L.s() + 1] = yp[L.s() + 1] + OutputFilter::two_zeta() * w * s2 + w * w * (s1 - read(*filter_input_, y, yp));
  }
  r.segment(L.lambda(), nc).noalias() = S.G * q;
  r.segment(L.mu(), nc).noalias() = S.G * v;
  for (std::size_t k = 0; k < S.motions.size(); ++k)  // G q = g(t), G v = ġ(t)
    if (S.motions[k]) {
      r[L.lambda() + Index(k)] -= S.motions[k]->value(t);
      r[L.mu() + Index(k)] -= S.motions[k]->rate(t);
    }
  if (contact_by_law()) {  // open: λ_c = 0; a compliant surface: λ_c = −(k p + c ṗ), p = G_c q
    const Index c = S.contact_row;
    const double k = mode_ == ContactMode::open ? 0.0 : contact_.surface.stiffness;
    const double d = mode_ == ContactMode::open ? 0.0 : contact_.surface.damping;
    r[L.lambda() + c] = lambda[c] + k * r[L.lambda() + c] + d * r[L.mu() + c];
    r[L.mu() + c] = mu[c];
  }
}

Eigen::VectorXd ClosedLoopDae::differential_ids() const
{
  const StateLayout& L = layout_;
  Eigen::VectorXd id = Eigen::VectorXd::Zero(L.size());
  id.segment(L.q(), 2 * L.n_q).setOnes();
  id.segment(L.x(), L.n_states + L.n_filter).setOnes();
  return id;
}

std::string ClosedLoopDae::newton_failure(const char* what, double t) const
{
  const std::string why = std::string(what) + ": Newton iteration did not converge";
  for (const auto& m : system_.motions) {
    if (!m) continue;
    const double g = m->value(t), rate = m->rate(t), acceleration = m->acceleration(t);
    if (!std::isfinite(g) || !std::isfinite(rate) || !std::isfinite(acceleration))
      return why + ": the prescribed motion " + m->describe() + " is not finite there (g = " + readable(g, 3) +
             ", dg/dt = " + readable(rate, 3) + ", d2g/dt2 = " + readable(acceleration, 3) +
             "): it changes faster than double precision can represent";
  }
  // A linear law converges in one Newton step (converged()); only a nonlinear one can fail
  // for want of continuity.
  if (!controller_.is_linear())
    return why + ": the controller " + controller_.name() + " is nonlinear; is it continuous at this state?";
  return why + " although the closed loop is linear: its equations are too badly scaled for double precision "
               "(an input far out of its range: a motion, a gain, a damping coefficient?)";
}

std::string ClosedLoopDae::component_name(Index i) const
{
  const StateLayout& L = layout_;
  struct Segment {
    Index end;
    const char *symbol, *meaning;
  };
  const Segment segments[] = {{L.v(), "q", "coordinate"},
                              {L.x(), "v", "velocity"},
                              {L.s(), "x", "controller state"},
                              {L.u(), "s", "force filter state"},
                              {L.lambda(), "u", "actuator command"},
                              {L.mu(), "lambda", "constraint multiplier"},
                              {L.size(), "mu", "constraint multiplier"}};
  Index first = 0;
  for (const Segment& p : segments) {
    if (i < p.end) return std::string(p.symbol) + "[" + std::to_string(i - first) + "] (" + p.meaning + ")";
    first = p.end;
  }
  return ResidualProblem::component_name(i);
}

}  // namespace flexarm::dae
