// The closed loop in each mode of a unilateral contact, and the state of one mode's loop at
// the DAE's coordinates (what the exact propagator maps across a switch).
#include <Eigen/Dense>

#include "flexarm/analysis/lti_closed_loop.hpp"
#include "flexarm/error.hpp"

namespace flexarm::analysis {

using Index = Eigen::Index;
using Sparse = dae::MechanicalSystem::Sparse;

namespace {

/// `system` without its contact row c, the row's multiplier read as λ_c = by_q q + by_v v.
dae::MechanicalSystem without_contact_row(const dae::MechanicalSystem& system, const Eigen::RowVectorXd& by_q,
                                          const Eigen::RowVectorXd& by_v)
{
  const Index c = system.contact_row, nc = system.n_constraints(), n = system.n_dofs();
  dae::MechanicalSystem out = system;
  std::vector<Eigen::Triplet<double>> kept;
  for (Index j = 0; j < system.G.outerSize(); ++j)
    for (Sparse::InnerIterator it(system.G, j); it; ++it)
      if (it.row() != c) kept.emplace_back(it.row() < c ? it.row() : it.row() - 1, j, it.value());
  out.G.resize(nc - 1, n);
  out.G.setFromTriplets(kept.begin(), kept.end());
  if (!out.motions.empty()) out.motions.erase(out.motions.begin() + c);
  out.contact_row = -1;
  for (auto& reading : out.readings) {
    dae::Functional f;
    for (const auto& term : reading.functional.terms) {
      if (term.part != dae::Part::multiplier) {
        f.terms.push_back(term);
      } else if (term.index != c) {
        f.add(dae::Part::multiplier, term.index < c ? term.index : term.index - 1, term.coefficient);
      } else {
        for (Index i = 0; i < n; ++i) {
          if (by_q[i] != 0.0) f.add(dae::Part::q, i, term.coefficient * by_q[i]);
          if (by_v[i] != 0.0) f.add(dae::Part::v, i, term.coefficient * by_v[i]);
        }
      }
    }
    reading.functional = std::move(f);
  }
  return out;
}

}  // namespace

LtiClosedLoop linearize(const dae::MechanicalSystem& system, const control::Controller& controller,
                        const dae::OutputFilter& filter, const dae::ContactLaw& law, dae::ContactMode mode)
{
  const bool by_law = law.unilateral && (mode == dae::ContactMode::open || !law.surface.rigid());
  if (!by_law) return linearize(system, controller, filter);
  if (system.contact_row < 0) throw Error("linearize: the system has no contact row");
  const Eigen::RowVectorXd gc = Eigen::MatrixXd(system.G).row(system.contact_row);
  const bool open = mode == dae::ContactMode::open;
  const double k = open ? 0.0 : law.surface.stiffness, c = open ? 0.0 : law.surface.damping;
  dae::MechanicalSystem held = without_contact_row(system, -k * gc, -c * gc);
  if (!open) {  // the surface's push −Gᵀλ_c = k G_cᵀG_c q + c G_cᵀG_c v joins K and C
    const Sparse gc_sparse = Eigen::MatrixXd(gc).sparseView();
    const Sparse outer = Sparse(gc_sparse.transpose()) * gc_sparse;
    held.K = system.K + k * outer;
    held.C = system.C.nonZeros() > 0 ? Sparse(system.C + c * outer) : Sparse(c * outer);
    if (c == 0.0) held.C = system.C;
  }
  LtiClosedLoop loop = linearize(held, controller, filter);
  loop.law_row = {system.contact_row, -k * gc, -c * gc};
  return loop;
}

Eigen::VectorXd coordinates(const LtiClosedLoop& loop, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                            const Eigen::Vector2d& filter)
{
  if (loop.driven()) throw Error("coordinates: a loop driven by a prescribed motion");
  const Eigen::MatrixXd M(loop.multipliers.M);
  const Eigen::MatrixXd& Q = loop.q_by_z;  // q = Q z.head(r)
  const Eigen::MatrixXd& W = loop.v_by_z;  // v = W z.tail(r)
  const Eigen::MatrixXd MQ = M * Q, MW = M * W;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(loop.size());
  z.head(loop.r) = (Q.transpose() * MQ).ldlt().solve(MQ.transpose() * q);
  z.segment(loop.r, loop.r) = (W.transpose() * MW).ldlt().solve(MW.transpose() * v);
  if (loop.instrument.active()) {  // (s, ṡ) = (x₁, ω x₂)
    z[loop.n_mechanics()] = filter[0];
    z[loop.n_mechanics() + 1] = filter[1] / loop.instrument.omega;
  }
  return z;
}

}  // namespace flexarm::analysis
