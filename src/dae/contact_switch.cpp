#include "flexarm/dae/contact_switch.hpp"

#include <cmath>
#include <string>

#include <Eigen/SparseLU>

#include "flexarm/error.hpp"

namespace flexarm::dae {

using Index = Eigen::Index;

ContactSwitch::ContactSwitch(const ClosedLoopDae& dae)
{
  const MechanicalSystem& S = dae.system();
  g_ = Eigen::MatrixXd(S.G);
  Eigen::SparseLU<MechanicalSystem::Sparse> mass(S.M);
  if (mass.info() != Eigen::Success) throw Error("ContactSwitch: the mass matrix is singular");
  minv_gt_ = mass.solve(Eigen::MatrixXd(g_.transpose()));
  schur_.compute(g_ * minv_gt_);
}

double ContactSwitch::value(const ClosedLoopDae& dae, const Eigen::VectorXd& y) const
{
  return switching_value(dae.contact_law(), dae.contact_mode(), dae.gap(y), dae.approach_rate(y), dae.contact_force(y));
}

double ContactSwitch::root_lag(const ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd& yp) const
{
  const StateLayout& L = dae.layout();
  const ContactLaw& law = dae.contact_law();
  const Index c = dae.system().contact_row, n = L.n_q;
  const double gap = dae.gap(y), approach = dae.approach_rate(y);
  double value = 0.0, slope = 0.0;
  if (dae.contact_mode() == ContactMode::closed) {
    value = dae.contact_force(y);
    slope = -yp[L.lambda() + c];
  } else if (law.surface.rigid() || gap >= 0.0) {
    value = gap;
    slope = -approach;
  } else {  // the push k p + c ṗ it would give, negated
    const double acceleration = g_.row(c).dot(yp.segment(L.v(), n));
    value = law.surface.stiffness * gap - law.surface.damping * approach;
    slope = -law.surface.stiffness * approach - law.surface.damping * acceleration;
  }
  return value < 0.0 && slope < 0.0 ? value / slope : 0.0;
}

Eigen::VectorXd ContactSwitch::project(const Eigen::VectorXd& x, const Eigen::VectorXd& target,
                                       Eigen::VectorXd* multipliers) const
{
  const Eigen::VectorXd p = schur_.solve(target - g_ * x);
  if (multipliers) *multipliers = p;
  return x + minv_gt_ * p;
}

void ContactSwitch::apply(double t, ClosedLoopDae& dae, Eigen::VectorXd& y, Eigen::VectorXd& yp,
                          std::vector<ContactEvent>& events) const
{
  const StateLayout& L = dae.layout();
  const ContactLaw& law = dae.contact_law();
  const Index c = dae.system().contact_row, n = L.n_q;
  ContactEvent e;
  e.t = t;
  e.velocity_before = dae.approach_rate(y);
  if (dae.contact_mode() == ContactMode::closed) {
    e.kind = ContactEventKind::release;
    e.mode_after = ContactMode::open;
  } else if (!law.surface.rigid() || !(e.velocity_before > 0.0)) {
    e.kind = ContactEventKind::close;  // a compliant surface, or a touch at no speed
    e.mode_after = ContactMode::closed;
  } else {
    // The other rows keep G v and G q as they are (their g(t), ġ(t), to round-off).
    const double rebound = law.restitution * e.velocity_before;
    const bool bounces = rebound > law.capture_velocity;
    e.kind = bounces || law.restitution == 0.0 ? ContactEventKind::impact : ContactEventKind::capture;
    e.mode_after = bounces ? ContactMode::open : ContactMode::closed;
    Eigen::VectorXd target = g_ * y.segment(L.v(), n), p;
    target[c] = bounces ? -rebound : 0.0;
    y.segment(L.v(), n) = project(y.segment(L.v(), n), target, &p);
    e.impulse = -p[c];
    target = g_ * y.segment(L.q(), n);
    target[c] = 0.0;
    y.segment(L.q(), n) = project(y.segment(L.q(), n), target);
  }
  dae.set_contact_mode(e.mode_after);
  dae.make_consistent(t, y, yp);
  e.velocity_after = dae.approach_rate(y);
  events.push_back(e);
  // A contact that closes where its force would pull opens again at once.
  if (e.mode_after == ContactMode::closed && value(dae, y) < 0.0) apply(t, dae, y, yp, events);
}

void ContactSwitch::settle(double t, ClosedLoopDae& dae, Eigen::VectorXd& y, Eigen::VectorXd& yp,
                           std::vector<ContactEvent>& events) const
{
  dae.make_consistent(t, y, yp);
  if (dae.contact_law().unilateral && value(dae, y) < 0.0) apply(t, dae, y, yp, events);
  if (dae.contact_law().unilateral && value(dae, y) < 0.0)
    throw SolverError(t, formatted("the contact can hold neither closed nor open at t = %.9g s (gap %.3g m, "
                                   "contact force %.3g N)",
                                   t, dae.gap(y), dae.contact_force(y)));
}

void ContactSwitch::open_start(ClosedLoopDae& dae, double gap, double approach_velocity, Eigen::VectorXd& y,
                               Eigen::VectorXd& yp) const
{
  const MechanicalSystem& S = dae.system();
  const Index j = S.approach_coordinate, c = S.contact_row;
  if (j < 0)
    throw ConfigError("initial.gap and initial.approach_velocity move the arm rigidly by its motor, or by its slider "
                      "where it has no motor, and this arm has neither free (both are locked, prescribed or absent)");
  const double along = g_(c, j);  // G_c e_j: how far the tip moves per unit of the coordinate
  dae.set_contact_mode(ContactMode::open);
  dae.initial_state(0.0, y, yp);
  const StateLayout& L = dae.layout();
  y[L.q() + j] -= gap / along;
  y[L.v() + j] += approach_velocity / along;
  dae.make_consistent(0.0, y, yp);
  if (L.n_filter > 0) {  // the instrument at rest at its reading there
    y[L.s()] = dae.read(dae.system().reading(dae.filter().reading).functional, y, yp);
    y[L.s() + 1] = 0.0;
    dae.make_consistent(0.0, y, yp);
  }
}

}  // namespace flexarm::dae
