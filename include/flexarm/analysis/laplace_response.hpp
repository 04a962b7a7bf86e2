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
  std::function<Eigen::MatrixXcd(Complex)> transfer;    ///< outputs × channels
  std::function<Complex(Complex, int)> characteristic;  ///< (s, discretisation level)
  std::function<int(double)> level_for;                 ///< a level good up to |s|
};

/// The poles in a rectangle of the upper half plane (real axis included), each once per
/// multiplicity, and what the argument principle counted there.
struct PoleSet {
  std::vector<Complex> poles;                       ///< by increasing |im|, then decreasing re
  double re_min = 0.0, re_max = 0.0, im_max = 0.0;  ///< the rectangle [re_min, re_max] × [−δ, im_max]
  int counted = 0;                                  ///< zeros of the characteristic function in it
};

/// Newton on the characteristic function from each guess (conjugates and guesses outside the
/// rectangle dropped), duplicates merged, then the zeros in the rectangle counted by the
/// winding number of its boundary (adaptive steps: log f changes by < 0.4 per step). The
/// rectangle: im up to `im_max` (moved into the widest gap between poles near it), re from
/// `re_min` to `re_max` > every pole, closed (a pole on a side is in it). No counting edge runs
/// through a root: real poles are counted by a contour that crosses the axis at the sides only,
/// complex ones in strips above the band |im| < δ, real ones no guess led to by Newton along
/// the axis, and a side, top or halving line that meets a zero moves off it (by 2⁻³⁰ of the
/// width or height). Throws Error when the count differs from the poles found.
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
/// estimates the error by the sum's change from those with |im| ≤ im_max/2, plus what
/// count_left_out() added, plus the sum's round-off.
class ResidueSeries {
 public:
  /// Relative round-off of a term: the residue's quadrature ((1/3)³² on 32 nodes) and the
  /// boundary system's solution; the shipped configs' statics agree with the FE's to 1e-13.
  static constexpr double roundoff = 1e-12;
  /// transform_gap() evaluates `model` again: what its functions refer to must outlive the series.
  ResidueSeries(const LaplaceModel& model, const PoleSet& poles, const std::vector<LaplaceInput>& inputs,
                const Eigen::VectorXd& initial, const std::vector<double>& bandwidth, double t_end);
  struct Value {
    Eigen::VectorXd y, error;
  };
  [[nodiscard]] Value at(double t) const;
  [[nodiscard]] std::size_t terms() const { return terms_.size(); }

  /// Input `input`'s response at its own start, per output: the value it takes there (the sum
  /// of its terms), the error estimate's share in it (without count_left_out's), and Σ |c|.
  struct Onset {
    Eigen::VectorXd value, error, magnitude;
  };
  [[nodiscard]] Onset onset(std::size_t input) const;
  /// σ |Y(σ) − Ŷ(σ)| per output at a real σ > every pole's real part, for input `input`'s response
  /// from its start: Y the exact transform, Ŷ the series' own. The poles the series leaves out
  /// (and those above im_max) make the difference, each residue c weighted by σ/(σ − p).
  [[nodiscard]] Eigen::VectorXd transform_gap(std::size_t input, double sigma) const;
  /// Adds amount[o]·e^{rate (t − start)} to output o's error estimate from input `input`'s start
  /// on: the share of poles left out of the series that all decay faster than e^{rate t}.
  void count_left_out(std::size_t input, const Eigen::VectorXd& amount, double rate);
  /// Multiplies the last octave's share in the error estimate of input `input`'s response.
  void scale_estimate(std::size_t input, double factor) { factor_[input] *= factor; }
  /// The value the response settles to when every closed-loop pole decays: `initial` plus the
  /// steps' final values (their inputs' poles at 0).
  [[nodiscard]] Eigen::VectorXd final_value() const;

 private:
  /// c·e^{p(t − start)} for t ≥ start, into output o; `fine`: beyond im_max/2; `transient`: a
  /// closed-loop or filter pole, not one of the input's own (whose terms are what remains).
  struct Term {
    Complex p;
    double start;
    Eigen::VectorXcd c;
    bool fine;
    std::size_t input;
    bool transient;
    Eigen::VectorXd size = {};  ///< |c|: |c e^{p t}| = |c| e^{t re p}
  };
  struct LeftOut {
    std::size_t input;
    Eigen::VectorXd amount;
    double rate;
  };
  struct Singularities;
  [[nodiscard]] static bool acts(double start, double t);
  // The constructor's steps: the closed loop's poles, each alone or in a cluster summed by a
  // contour of its own, then each input's own poles and the filters'.
  void add(Term term);
  void cluster_terms(const std::vector<Complex>& members, double cluster, const Singularities& around);
  void pole_terms(Complex c, double weight, const Singularities& around);
  void contour_terms(Complex c, double r, double weight, bool fine);
  void input_terms(std::size_t input, const std::vector<Complex>& poles);
  void filter_terms(std::size_t input);
  LaplaceModel model_;
  std::vector<LaplaceInput> inputs_;
  std::vector<double> bandwidth_;
  std::vector<Term> terms_;
  std::vector<LeftOut> left_out_;
  std::vector<double> factor_;  ///< per input, on its fine terms' share of the error
  Eigen::VectorXd initial_;
};

}  // namespace flexarm::analysis
