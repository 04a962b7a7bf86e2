#pragma once
/// @file Time response of a linear system known in the Laplace domain, as a residue series
/// over its poles: the poles refined from guesses and counted by the argument principle, the
/// residues by contour quadrature, the series truncated at two frequencies so that it carries
/// its own error estimate (docs/theory.md §12).
#include <complex>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace flexarm::analysis {

using Complex = std::complex<double>;

/// A linear system from rest: Y(s) = G(s) w(s), G analytic but at the zeros of an entire
/// characteristic function.
struct LaplaceModel {
  std::function<Eigen::MatrixXcd(Complex)> transfer;         ///< outputs × channels
  std::function<Complex(Complex, int)> characteristic;       ///< (s, discretisation level)
  std::function<int(double)> level_for;                      ///< a level good up to |s|
};

/// The poles in a rectangle of the upper half plane (real axis included), each once per
/// multiplicity, and what the argument principle counted there.
struct PoleSet {
  std::vector<Complex> poles;  ///< by increasing |im|, then decreasing re
  double re_min = 0.0, re_max = 0.0, im_max = 0.0;  ///< the rectangle [re_min, re_max] × [−δ, im_max]
  int counted = 0;             ///< zeros of the characteristic function in it
};

/// Newton on the characteristic function from each guess (conjugates and guesses outside the
/// rectangle dropped), duplicates merged, then the zeros in the rectangle counted by the
/// winding number of its boundary (adaptive steps: log f changes by < 0.4 per step). The
/// rectangle: im up to `im_max` (moved into the widest gap between poles near it), re from
/// `re_min` to `re_max` > every pole. Throws Error when the count differs from the poles found.
[[nodiscard]] PoleSet find_poles(const LaplaceModel& model, const std::vector<Complex>& guesses, double re_min,
                                 double re_max, double im_max);

/// One input: from t = start on, channel `channel` receives Σ beta_i/(s − nu_i) (a step of
/// height h: nu = {0}, beta = {h}); its poles must be simple and apart from the system's.
struct LaplaceInput {
  int channel = 0;
  double start = 0.0;
  std::vector<Complex> nu, beta;
};

/// The response: Y at each output o, from `initial` (a constant, e.g. an equilibrium) plus each
/// input's response, output o optionally through a second-order Butterworth low-pass at
/// `bandwidth[o]` > 0 (from rest, as the inputs). `at(t)` sums the poles with |im| ≤ im_max and
/// estimates the error by the sum's change from those with |im| ≤ im_max/2.
class ResidueSeries {
 public:
  ResidueSeries(const LaplaceModel& model, const PoleSet& poles, const std::vector<LaplaceInput>& inputs,
                const Eigen::VectorXd& initial, const std::vector<double>& bandwidth, double t_end);
  struct Value {
    Eigen::VectorXd y, error;
  };
  [[nodiscard]] Value at(double t) const;
  [[nodiscard]] std::size_t terms() const { return terms_.size(); }

 private:
  /// c·e^{p(t − start)} for t ≥ start, into output o; `fine`: beyond im_max/2.
  struct Term {
    Complex p;
    double start;
    Eigen::VectorXcd c;
    bool fine;
  };
  std::vector<Term> terms_;
  Eigen::VectorXd initial_;
};

}  // namespace flexarm::analysis
