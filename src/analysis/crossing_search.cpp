#include "flexarm/analysis/crossing_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "flexarm/error.hpp"

namespace flexarm::analysis {

using Index = Eigen::Index;

CrossingSearch::CrossingSearch(const LtiClosedLoop& loop, const Eigen::MatrixXd& by_z)
    : loop_(loop), modes_(eigensystem(loop))
{
  if (loop.driven()) throw Error("a loop driven by a prescribed motion is not a sum of modes");
  if (!modes_.spans()) throw Error("the closed loop is nearly defective: its modes do not form a basis");
  const Eigen::VectorXcd& l = modes_.values;
  const double largest = l.cwiseAbs().maxCoeff();
  for (Index k = 0; k < l.size(); ++k)
    if (!(std::abs(l[k]) > 1e-12 * largest))
      throw Error("the closed loop has an eigenvalue at 0 (a rigid-body motion: a hub nothing holds)");
  by_speed_.resize(std::size_t(l.size()));
  std::iota(by_speed_.begin(), by_speed_.end(), Index(0));
  std::sort(by_speed_.begin(), by_speed_.end(), [&](Index a, Index b) { return std::abs(l[a]) < std::abs(l[b]); });
  cv_ = by_z.cast<std::complex<double>>() * modes_.vectors;
  speed_.resize(l.size());
  for (std::size_t i = 0; i < by_speed_.size(); ++i) speed_[Index(i)] = std::abs(l[by_speed_[i]]);
  grows_ = l.real().maxCoeff() > 0.0;
}

void CrossingSearch::bound(double h) const
{
  if (h == bound_h_ || (!grows_ && bound_h_ >= 0.0)) return;
  const Eigen::VectorXcd& l = modes_.values;
  amplitude_.resize(beta_.rows(), beta_.cols());
  for (std::size_t i = 0; i < by_speed_.size(); ++i) {
    const Index k = by_speed_[i];
    const double g = std::max(1.0, std::exp(l[k].real() * h));
    for (Index j = 0; j < beta_.rows(); ++j) amplitude_(j, Index(i)) = std::abs(beta_(j, k)) * g;
  }
  bound_h_ = h;
}

void CrossingSearch::start(const Eigen::VectorXd& z, const Eigen::VectorXd& d, const Eigen::VectorXd& c0)
{
  const Eigen::VectorXcd f = modes_.basis.solve(forcing(loop_, d).cast<std::complex<double>>());
  const Eigen::VectorXcd zp_modal = -f.cwiseQuotient(modes_.values);  // V⁻¹z_p
  alpha_ = modes_.basis.solve(z.cast<std::complex<double>>()) - zp_modal;
  particular_ = (cv_ * zp_modal).real() + c0;
  beta_ = cv_ * alpha_.asDiagonal();
  // The basis' round-off: ε/rcond of every term's size, with room.
  const double eps = std::numeric_limits<double>::epsilon();
  margin_.resize(cv_.rows());
  for (Index j = 0; j < cv_.rows(); ++j)
    margin_[j] = 1e3 * eps / modes_.rcond * (std::abs(particular_[j]) + beta_.row(j).cwiseAbs().sum());
  bound_h_ = -1.0;
}

void CrossingSearch::advance(double h)
{
  if (!(h == step_h_)) {  // rows are mostly one output interval apart
    step_factor_ = (modes_.values * h).array().exp().matrix();
    step_h_ = h;
  }
  alpha_ = alpha_.cwiseProduct(step_factor_);
  beta_ = cv_ * alpha_.asDiagonal();
  bound_h_ = -1.0;
}

double CrossingSearch::safe_step(Index j, const Eigen::VectorXd& slow) const
{
  // With the modes split at i: φ(s + Δ) ≥ slow_i(s) − fast_i − Δ·rate_i, slow_i the
  // particular part and the i slowest terms at s, fast_i the amplitude of the others and
  // rate_i bounds the slow terms' rate (bound()).
  const auto a = amplitude_.row(j);
  const Index n = a.size();
  double fast = a.sum(), rate = 0.0, best = 0.0;
  for (Index i = 0; i <= n; ++i) {
    const double room = slow[i] - fast - margin_[j];
    if (room > 0.0) best = rate > 0.0 ? std::max(best, room / rate) : std::numeric_limits<double>::infinity();
    if (i == n) break;
    fast -= a[i];
    if (fast < 0.0) fast = 0.0;
    rate += a[i] * speed_[i];
  }
  return best;
}

std::optional<CrossingSearch::Crossing> CrossingSearch::first(double h) const
{
  const Index nf = cv_.rows(), n = modes_.values.size();
  const Eigen::VectorXcd& l = modes_.values;
  bound(h);
  // Where the bound stops helping, visit points this close: an eighth of a radian of the
  // fastest mode (no term turns further between two points), or 1/4096 of the interval if
  // that is longer. There the terms move on by one multiplication each (the factor
  // e^{λ·floor} is the same at every such step), recomputed from β every 64 steps so that the
  // products' round-off stays below the margin.
  const double floor = n == 0 ? h : std::min(h, std::max(h / 4096.0, 0.125 / speed_[n - 1]));
  if (!(floor == floor_h_)) {
    floor_factor_ = (l * floor).array().exp().matrix();
    floor_h_ = floor;
  }
  // Scratch sized once: this runs at every row. terms_: β_jk e^{λ_k s} at s; next_: at the
  // next point (swapped in once it is reached).
  Eigen::MatrixXcd& terms = terms_;
  Eigen::MatrixXcd& next_terms = next_terms_;
  Eigen::VectorXd& phi = phi_;
  Eigen::VectorXd& slow = slow_;
  terms = beta_;
  phi.resize(nf);
  slow.resize(n + 1);
  auto partial_sums = [&](Index j) {  // slow[i]: p_j + the i slowest terms' real parts
    double sum = particular_[j];
    slow[0] = sum;
    for (Index i = 0; i < n; ++i) slow[i + 1] = sum += terms(j, by_speed_[std::size_t(i)]).real();
    return sum;
  };
  for (Index j = 0; j < nf; ++j) phi[j] = particular_[j] + terms.row(j).sum().real();
  double s = 0.0;
  long since_exact = 0;
  while (s < h) {
    double step = std::numeric_limits<double>::infinity();
    for (Index j = 0; j < nf; ++j)
      if (phi[j] >= 0.0) {
        (void)partial_sums(j);
        step = std::min(step, safe_step(j, slow));
      }
    if (!(step < h - s)) return std::nullopt;  // every candidate stays >= 0 to the interval's end
    const double next = step <= floor && s + floor < h ? s + floor : std::min(h, s + std::max(step, floor));
    const bool small = next == s + floor && ++since_exact % 64 != 0;
    if (small) {
      next_terms.noalias() = terms * floor_factor_.asDiagonal();
    } else {
      factor_ = (l * next).array().exp().matrix();
      next_terms.noalias() = beta_ * factor_.asDiagonal();
    }
    std::optional<Crossing> earliest;
    for (Index j = 0; j < nf; ++j) {
      const double v = particular_[j] + next_terms.row(j).sum().real();
      if (phi[j] >= 0.0 && v < 0.0) {  // bracketed in (s, next]: bisect to round-off
        double lo = s, hi = next;
        for (int i = 0; i < 200; ++i) {
          const double mid = 0.5 * (lo + hi);
          if (!(mid > lo && mid < hi)) break;
          const double at = particular_[j] + (terms.row(j) * (l * (mid - s)).array().exp().matrix()).real()(0);
          (at < 0.0 ? hi : lo) = mid;
        }
        if (!earliest || hi < earliest->s) earliest = Crossing{hi, j};
      }
      phi[j] = v;
    }
    if (earliest) return earliest;
    terms.swap(next_terms);
    s = next;
  }
  return std::nullopt;
}

}  // namespace flexarm::analysis
