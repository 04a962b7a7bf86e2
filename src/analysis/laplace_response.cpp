#include "flexarm/analysis/laplace_response.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <utility>

#include "flexarm/dae/output_filter.hpp"
#include "flexarm/error.hpp"
#include "flexarm/math_constants.hpp"

namespace flexarm::analysis {

namespace {


std::string str(Complex z)
{
  std::ostringstream o;
  o.precision(10);
  o << z.real() << (z.imag() < 0 ? " - " : " + ") << std::abs(z.imag()) << "i";
  return o.str();
}

/// Newton on f from s (deflated by the roots in `deflate`), f' by central differences (their
/// error only slows the last step).
Complex newton(const LaplaceModel& m, Complex s, int level, const std::vector<Complex>& deflate = {})
{
  double last = std::numeric_limits<double>::infinity();
  for (int it = 0, stalled = 0; it < 80 && stalled < 3; ++it) {
    const double scale = std::max(std::abs(s), 1.0), h = 1e-7 * scale;
    const Complex f = m.characteristic(s, level);
    if (f == 0.0) {  // exactly on a root (a rigid-body motion's pole at 0)
      last = 0.0;
      break;
    }
    const Complex fp = (m.characteristic(s + h, level) - m.characteristic(s - h, level)) / (2.0 * h);
    if (fp == 0.0) break;
    // Newton on f/Π(s − p) over the roots already found: it cannot return to them.
    Complex logd = fp / f;
    for (const Complex& p : deflate) logd -= 1.0 / (s - p);
    const Complex d = 1.0 / logd;
    s -= d;
    const double step = std::abs(d);
    stalled = step >= 0.9 * last ? stalled + 1 : 0;  // round-off; a multiple root converges linearly
    last = step;
    if (step <= 4e-16 * scale) break;
  }
  // Not converged (wandering, or stalled far from a root): no root.
  if (!(last <= 1e-8 * std::max(std::abs(s), 1.0))) return {std::nan(""), std::nan("")};
  return s;
}

/// A zero of the characteristic function met on a counting contour (f vanishes at a sample, or
/// its phase cannot be resolved there): the contour's edge through `at` has to move.
struct OnContour {
  Complex at;
};

/// Reduces the imaginary part of a logarithm to (−π, π].
Complex reduce(Complex w)
{
  double im = std::remainder(w.imag(), 2 * pi);
  if (im <= -pi) im += 2 * pi;
  return {w.real(), im};
}

/// The winding of f around a polygon, helped by points p_k where f is known (or thought) to
/// vanish: f = g·Π(s − p_k), the factors' phase along a straight piece is exact (a segment
/// subtends less than π at any point off it), and g, with those zeros divided out, varies
/// slowly; each piece is halved until log g changes by less than 0.4 on both of its halves. A
/// zero of f that is not among the p_k shows as a phase jump of about π in g between the
/// samples on either side of it, so the count cannot step over it.
class Winding {
 public:
  Winding(std::function<Complex(Complex)> f, std::vector<Complex> known) : f_(std::move(f)), known_(std::move(known)) {}

  [[nodiscard]] int around(const std::vector<Complex>& corners) const
  {
    double total = 0.0;
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const Complex a = corners[k], b = corners[(k + 1) % corners.size()];
      Complex s0 = a, f0 = value(a);
      for (int p = 1; p <= 16; ++p) {
        const Complex s1 = p == 16 ? b : a + (b - a) * (double(p) / 16);
        const Complex f1 = value(s1);
        total += along(s0, s1, f0, f1, 0);
        s0 = s1;
        f0 = f1;
      }
    }
    const double n = total / (2 * pi);
    if (std::abs(n - std::round(n)) > 0.05) throw Error("find_poles: the winding number is not an integer");
    return int(std::lround(n));
  }

 private:
  [[nodiscard]] Complex value(Complex s) const
  {
    const Complex v = f_(s);
    if (v == 0.0) throw OnContour{s};
    if (!std::isfinite(v.real()) || !std::isfinite(v.imag()))
      throw Error("find_poles: the characteristic function overflows on the counting contour, at " + str(s));
    return v;
  }
  /// The known factors' phase from a to b, and log g's change there (reduced).
  [[nodiscard]] double known_turn(Complex a, Complex b) const
  {
    double t = 0.0;
    for (const Complex& p : known_) t += std::arg((b - p) / (a - p));
    return t;
  }
  [[nodiscard]] Complex g_change(Complex a, Complex b, Complex fa, Complex fb) const
  {
    Complex w = std::log(fb / fa);
    for (const Complex& p : known_) w -= std::log((b - p) / (a - p));
    return reduce(w);
  }
  /// arg f's change from a to b.
  [[nodiscard]] double along(Complex a, Complex b, Complex fa, Complex fb, int depth) const
  {
    const Complex m = 0.5 * (a + b), fm = value(m);
    const Complex w1 = g_change(a, m, fa, fm), w2 = g_change(m, b, fm, fb), w = g_change(a, b, fa, fb);
    if (std::abs(w1) < 0.4 && std::abs(w2) < 0.4 && std::abs(w - w1 - w2) < 1e-9) return w.imag() + known_turn(a, b);
    if (depth > 60) throw OnContour{m};  // a zero on the piece, between its samples
    return along(a, m, fa, fm, depth + 1) + along(m, b, fm, fb, depth + 1);
  }

  std::function<Complex(Complex)> f_;
  std::vector<Complex> known_;
};

int winding(const std::function<Complex(Complex)>& f, const std::vector<Complex>& corners)
{
  return Winding(f, {}).around(corners);
}

bool before(Complex a, Complex b)
{
  return std::abs(a.imag()) != std::abs(b.imag()) ? std::abs(a.imag()) < std::abs(b.imag()) : a.real() > b.real();
}

/// A root's imaginary part below round-off of its size is 0: the root is real.
void snap_real(Complex& p)
{
  if (std::abs(p.imag()) < 1e-12 * std::max(std::abs(p), 1.0)) p = p.real();
}

/// find_poles() in named steps. The search's state is what its steps move: the poles found
/// (and `known_`, with their conjugates, which the counts divide out), the counting contour's
/// sides, its top and the band |im| ≤ δ about the real axis.
class PoleSearch {
 public:
  PoleSearch(const LaplaceModel& model, double re_min, double re_max)
      : model_(model),
        re_min_(re_min),
        re_max_(re_max),
        step_(std::ldexp(re_max - re_min, -30)),
        left_(re_min),
        right_(re_max)
  {
  }

  PoleSet run(const std::vector<Complex>& guesses, double im_max)
  {
    poles_ = merge_duplicates(refine_guesses(guesses, im_max));
    choose_rectangle(im_max);
    count_rectangle();
    std::sort(out_.poles.begin(), out_.poles.end(), before);
    if (out_.counted != int(out_.poles.size()))
      throw Error("find_poles: the argument principle counts " + std::to_string(out_.counted) + " poles in [" +
                  std::to_string(re_min_) + ", " + std::to_string(re_max_) + "] x [0, " + std::to_string(top_) + "], " +
                  std::to_string(out_.poles.size()) + " were found (a missing guess)");
    return out_;
  }

 private:
  /// The rectangle is closed, to 2⁻³⁰ of its width: a pole on re = re_min or re_max (Newton's
  /// round-off either side of it) belongs to it, and the counting contour's sides pass outside.
  [[nodiscard]] bool inside(Complex p) const { return p.real() >= re_min_ - step_ && p.real() <= re_max_ + step_; }

  /// Newton from each guess in the rectangle, each root in the upper half plane. A root outside
  /// the rectangle is not counted there (fill_missing() finds one that a guess missed).
  [[nodiscard]] std::vector<Complex> refine_guesses(const std::vector<Complex>& guesses, double im_max) const
  {
    std::vector<Complex> found;
    for (const Complex& g0 : guesses) {
      if (g0.imag() < 0.0 || g0.real() < re_min_ || g0.real() > re_max_ || g0.imag() > 1.2 * im_max) continue;
      const Complex p = newton(model_, g0, model_.level_for(1.5 * std::abs(g0)));
      if (!std::isfinite(p.real()) || !std::isfinite(p.imag()) || !inside(p)) continue;
      found.push_back(p.imag() < 0.0 ? std::conj(p) : p);
    }
    return found;
  }

  /// One entry per root: two guesses that reach the same root are one root, unless the count
  /// on a small circle around it says it is double.
  [[nodiscard]] std::vector<Complex> merge_duplicates(std::vector<Complex> found) const
  {
    std::sort(found.begin(), found.end(), before);
    std::vector<Complex> poles;
    for (const Complex& p : found) {
      const double tol = 1e-6 * std::max(std::abs(p), 1.0);
      const auto same = std::count_if(poles.begin(), poles.end(), [&](Complex q) { return std::abs(q - p) < tol; });
      if (same == 0) {
        poles.push_back(p);
        continue;
      }
      const int level = model_.level_for(2 * std::abs(p));
      const auto f = [&](Complex s) { return model_.characteristic(s, level); };
      const double r = 50 * tol;
      std::vector<Complex> circle;
      for (int k = 0; k < 8; ++k) circle.push_back(p + r * std::polar(1.0, 2 * pi * k / 8));
      const int inside_circle = winding(f, circle);
      if (inside_circle > same) poles.push_back(p);
    }
    for (Complex& p : poles) snap_real(p);
    std::sort(poles.begin(), poles.end(), before);
    return poles;
  }

  /// The rectangle's top in the gap between the poles around im_max; a pole on it (none above
  /// im_max) is inside, the edge passing 2⁻³⁰ im_max above it. The band |im| ≤ δ holds no
  /// complex pole known: the real axis's poles are counted inside [−δ, top], and the strips
  /// that look for complex ones run from +δ up (an edge along the axis would pass through the
  /// real poles).
  void choose_rectangle(double im_max)
  {
    top_ = im_max;
    double below = 0.0, above = std::numeric_limits<double>::infinity();
    for (const Complex& p : poles_) {
      if (p.imag() <= im_max) below = std::max(below, p.imag());
      else above = std::min(above, p.imag());
    }
    if (std::isfinite(above)) top_ = 0.5 * (below + above);
    else if (below == im_max) top_ = im_max + std::ldexp(im_max, -30);
    double smallest_im = std::numeric_limits<double>::infinity();
    for (const Complex& p : poles_)
      if (p.imag() > 0.0) smallest_im = std::min(smallest_im, p.imag());
    bottom_ = -0.5 * std::min(smallest_im, 1e-3 * top_);
    lifted_ = -bottom_;
    out_.re_min = re_min_;
    out_.re_max = re_max_;
    out_.im_max = top_;
    for (const Complex& p : poles_)
      if (p.imag() <= top_) out_.poles.push_back(p);
    level_ = model_.level_for(std::abs(Complex(re_min_, top_)));
    for (const Complex& p : poles_) {
      known_.push_back(p);
      if (p.imag() != 0.0) known_.push_back(std::conj(p));
    }
  }

  /// The counting contour's sides run along re = re_min and re_max unless a root lies on one
  /// (within `step_`): then that side moves out by steps of that much, so that the root is
  /// inside, off the contour.
  void clear(double& side, double out_by) const
  {
    for (int moved = 0; moved < 8; ++moved) {
      if (std::none_of(known_.begin(), known_.end(), [&](Complex p) { return std::abs(p.real() - side) < step_; }))
        return;
      side += out_by;
    }
  }

  /// The zeros in [left, right] × [lo, hi]; a zero met on a horizontal edge is the caller's to
  /// move (OnContour).
  int count(double lo, double hi)
  {
    const int level = level_;
    const LaplaceModel& model = model_;
    const auto f = [&model, level](Complex s) { return model.characteristic(s, level); };
    for (int moved = 0;; ++moved) {
      clear(left_, -step_);
      clear(right_, step_);
      try {
        return Winding(f, known_).around(
            {Complex(left_, lo), Complex(right_, lo), Complex(right_, hi), Complex(left_, hi)});
      } catch (const OnContour& e) {
        if (moved >= 16 || (e.at.real() != left_ && e.at.real() != right_)) throw;
        (e.at.real() == left_ ? left_ : right_) += e.at.real() == left_ ? -step_ : step_;
      }
    }
  }

  /// Complex zeros with lo < im ≤ hi (lo = 0: above the band).
  int count_in(double lo, double hi)
  {
    for (int moved = 0;; ++moved) {
      const double from = lo > 0.0 ? lo : lifted_;
      if (hi <= from) return 0;
      try {
        return count(from, hi);
      } catch (const OnContour& e) {
        if (moved >= 16 || from != lifted_ || e.at.imag() != from) throw;
        lifted_ *= 0.5;
      }
    }
  }

  [[nodiscard]] int found_in(double lo, double hi) const
  {
    return int(std::count_if(out_.poles.begin(), out_.poles.end(),
                             [&](Complex p) { return p.imag() > lo && p.imag() <= hi; }));
  }
  [[nodiscard]] bool explained(double lo, double hi) { return count_in(lo, hi) <= found_in(lo, hi); }
  [[nodiscard]] bool is_known(Complex p) const
  {
    return std::any_of(known_.begin(), known_.end(), [&](Complex q) { return std::abs(q - p) < 1e-6 * std::abs(p); });
  }

  /// Roots the guesses missed: deflated Newton from points spread over the strip whose count
  /// exceeds its roots, the strip halved until every count is explained.
  void fill_missing(double lo, double hi, int depth)
  {
    if (explained(lo, hi) || newton_in_strip(lo, hi) || depth >= 24) return;
    halve(lo, hi, depth);
  }

  /// Deflated Newton from twelve points of the strip; true once its count is explained.
  bool newton_in_strip(double lo, double hi)
  {
    double re = 0.0;
    int n = 0;
    for (const Complex& p : out_.poles)
      if (p.imag() > lo - (hi - lo) && p.imag() <= hi + (hi - lo)) re += p.real(), ++n;
    re = n > 0 ? re / n : 0.5 * (re_min_ + re_max_);
    for (const double x : {re, 0.5 * re, 0.25 * re_min_})
      for (int k = 1; k <= 4; ++k) {
        const Complex start(x, lo + (hi - lo) * k / 5.0);
        const Complex p = newton(model_, start, model_.level_for(1.5 * std::abs(start)), known_);
        // Above the band only: a real root Newton reaches (im ~ 1e-17) is fill_axis()'s.
        if (!std::isfinite(p.real()) || !(p.imag() > std::max(lo, lifted_) && p.imag() <= hi && inside(p)) ||
            is_known(p))
          continue;
        out_.poles.push_back(p);
        known_.push_back(p);
        known_.push_back(std::conj(p));
        if (explained(lo, hi)) return true;
      }
    return false;
  }

  /// Halves the strip where the line keeps furthest from the roots known (a count line through
  /// a root cannot be resolved); a line that meets a zero all the same gives way to the next.
  void halve(double lo, double hi, int depth)
  {
    std::vector<std::pair<double, double>> lines;  // (clearance, y), the clearest first
    for (const double fraction : {0.5, 0.42, 0.58, 0.34, 0.66}) {
      const double y = lo + fraction * (hi - lo);
      double c = std::numeric_limits<double>::infinity();
      for (const Complex& p : known_) c = std::min(c, std::abs(p.imag() - y));
      lines.emplace_back(c, y);
    }
    std::stable_sort(lines.begin(), lines.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (std::size_t i = 0;; ++i) {
      const double mid = lines[i].second;
      try {
        fill_missing(lo, mid, depth + 1);
        fill_missing(mid, hi, depth + 1);
        return;
      } catch (const OnContour& e) {
        if (e.at.imag() != mid || i + 1 == lines.size()) throw;
      }
    }
  }

  /// Real roots the guesses missed: the band [−δ, δ] counted against the real poles known, and
  /// deflated Newton from points spread along the axis while it holds more.
  void fill_axis()
  {
    const auto real_known = [&] {
      return int(std::count_if(out_.poles.begin(), out_.poles.end(), [](Complex p) { return p.imag() == 0.0; }));
    };
    const double band = -bottom_;
    if (count(-band, band) <= real_known()) return;
    for (int k = 0; k < 16; ++k) {
      const Complex start(re_min_ + (re_max_ - re_min_) * (k + 0.5) / 16, 0.0);
      Complex p = newton(model_, start, model_.level_for(1.5 * std::abs(start)), known_);
      if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) continue;
      snap_real(p);
      if (p.imag() != 0.0 || !inside(p) || is_known(p)) continue;
      out_.poles.push_back(p);
      known_.push_back(p);
      if (count(-band, band) <= real_known()) return;
    }
  }

  /// Every zero in the rectangle counted and found; a zero met on the top edge (there being no
  /// pole known near it) moves the edge up, one on the band's bottom moves it towards the axis.
  void count_rectangle()
  {
    for (int moved = 0;; ++moved) {
      try {
        fill_missing(0.0, top_, 0);
        out_.counted = count(bottom_, top_);
        if (out_.counted > int(out_.poles.size())) {
          fill_axis();
          out_.counted = count(bottom_, top_);
        }
        return;
      } catch (const OnContour& e) {
        if (moved >= 16 || (e.at.imag() != top_ && e.at.imag() != bottom_)) throw;
        if (e.at.imag() == bottom_) {
          bottom_ *= 0.5;
          continue;
        }
        const double was = top_;
        top_ += std::ldexp(std::max(top_, 1.0), -30);
        out_.im_max = top_;
        for (const Complex& p : poles_)
          if (p.imag() > was && p.imag() <= top_) out_.poles.push_back(p);
      }
    }
  }

  const LaplaceModel& model_;
  double re_min_, re_max_, step_;
  double left_, right_;              ///< the counting contour's sides
  double top_ = 0.0, bottom_ = 0.0;  ///< its top and bottom (−δ)
  double lifted_ = 0.0;              ///< where the strips above the band start
  int level_ = 0;                    ///< the discretisation level good over the rectangle
  std::vector<Complex> poles_;       ///< from the guesses, merged
  std::vector<Complex> known_;       ///< the poles found and their conjugates
  PoleSet out_;
};

}  // namespace

PoleSet find_poles(const LaplaceModel& model, const std::vector<Complex>& guesses, double re_min, double re_max,
                   double im_max)
{
  if (!(re_min < re_max) || !(im_max > 0.0)) throw Error("find_poles: an empty rectangle");
  try {
    return PoleSearch(model, re_min, re_max).run(guesses, im_max);
  } catch (const OnContour& e) {
    throw Error("find_poles: the counting contour meets a zero of the characteristic function that no edge could "
                "move off, at " +
                str(e.at));
  }
}

namespace {

/// (1/2πi)∮ F(s) ds on a circle of radius r around c, by the trapezoidal rule on n nodes.
template <class F>
auto circle_integral(const F& f, Complex c, double r, int n)
{
  using Value = decltype(f(c));
  Value sum;
  for (int k = 0; k < n; ++k) {
    const Complex z = r * std::polar(1.0, 2 * pi * (k + 0.5) / n);
    const Value v = f(c + z) * (z / double(n));
    if (k == 0) sum = v;
    else sum += v;
  }
  return sum;
}

Complex input_at(const LaplaceInput& in, Complex s)
{
  Complex u = 0.0;
  for (std::size_t i = 0; i < in.nu.size(); ++i) u += in.beta[i] / (s - in.nu[i]);
  return u;
}

/// The poles in groups linked by distances below `distance` (single linkage): poles of different
/// groups lie at least `distance` apart.
std::vector<std::vector<Complex>> linked(const std::vector<Complex>& poles, double distance)
{
  std::vector<int> group(poles.size(), -1);
  int groups = 0;
  for (std::size_t k = 0; k < poles.size(); ++k) {
    if (group[k] >= 0) continue;
    group[k] = groups;
    for (std::vector<std::size_t> open{k}; !open.empty();) {
      const std::size_t i = open.back();
      open.pop_back();
      for (std::size_t j = 0; j < poles.size(); ++j)
        if (group[j] < 0 && std::abs(poles[j] - poles[i]) < distance) {
          group[j] = groups;
          open.push_back(j);
        }
    }
    ++groups;
  }
  std::vector<std::vector<Complex>> out(static_cast<std::size_t>(groups));
  for (std::size_t k = 0; k < poles.size(); ++k) out[std::size_t(group[k])].push_back(poles[k]);
  return out;
}

Complex filter_at(double bandwidth, Complex s) { return dae::OutputFilter::transfer(bandwidth, s); }

/// The distance from p to the nearest point of `set` farther than `exclude` from it.
double gap(const std::vector<Complex>& set, Complex p, double exclude)
{
  double d = std::numeric_limits<double>::infinity();
  for (const Complex& q : set)
    if (std::abs(q - p) > exclude) d = std::min(d, std::abs(q - p));
  return d;
}

}  // namespace

/// What a residue's contour must keep clear of: the closed loop's poles and their conjugates
/// (`poles`), and those with the inputs' and the filters' poles (`all`); the series' split
/// frequency (terms beyond it are `fine`), and the smallest cluster distance, 1e-3/t_end.
struct ResidueSeries::Singularities {
  std::vector<Complex> poles, all;
  double half, t_end, floor;
};

ResidueSeries::ResidueSeries(const LaplaceModel& model, const PoleSet& poles, const std::vector<LaplaceInput>& inputs,
                             const Eigen::VectorXd& initial, const std::vector<double>& bandwidth, double t_end)
    : model_(model), inputs_(inputs), bandwidth_(bandwidth), factor_(inputs.size(), 1.0), initial_(initial)
{
  Singularities around{{}, {}, 0.5 * poles.im_max, t_end, 1e-3 / t_end};
  for (const Complex& p : poles.poles) {
    around.poles.push_back(p);
    if (p.imag() != 0.0) around.poles.push_back(std::conj(p));
  }
  around.all = around.poles;
  for (const auto& in : inputs) around.all.insert(around.all.end(), in.nu.begin(), in.nu.end());
  for (double w : bandwidth)
    if (w > 0.0) {
      const Complex pf = dae::OutputFilter::pole(w);
      around.all.push_back(pf);
      around.all.push_back(std::conj(pf));
    }
  for (const auto& part : linked(poles.poles, 0.05 / t_end)) cluster_terms(part, 0.05 / t_end, around);
  for (std::size_t input = 0; input < inputs.size(); ++input) {
    input_terms(input, around.poles);
    filter_terms(input);
  }
}

void ResidueSeries::add(Term term)
{
  term.size = term.c.cwiseAbs();
  terms_.push_back(std::move(term));
}

void ResidueSeries::pole_terms(Complex c, double weight, const Singularities& around)
{
  // The residue of G at a simple pole, on a circle a third of the way to the next singularity.
  const bool fine = std::abs(c.imag()) > around.half;
  const double r = std::min(gap(around.poles, c, 0.0) / 3.0, 0.3 * std::max(std::abs(c), 1.0));
  const Eigen::MatrixXcd R = circle_integral([&](Complex s) { return Eigen::MatrixXcd(model_.transfer(s)); }, c, r, 32);
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const LaplaceInput& in = inputs_[i];
    Eigen::VectorXcd coefficient = weight * R.col(in.channel) * input_at(in, c);
    for (Eigen::Index o = 0; o < initial_.size(); ++o) coefficient[o] *= filter_at(bandwidth_[std::size_t(o)], c);
    add({c, in.start, coefficient, fine, i, true});
  }
}

void ResidueSeries::cluster_terms(const std::vector<Complex>& members, double cluster, const Singularities& around)
{
  // Clusters: poles closer than 0.05/t_end are summed together by a contour of their own (their
  // residues, of size 1/d, cancel over t ≤ t_end to d·t: 20 times the residues' round-off).
  // A cluster that no contour isolates from an input's or a filter's pole (a short t_end makes
  // clusters wide) is split at an eighth of its distance, down to 1e-3/t_end, where summing
  // neighbours apart costs at most 3 digits of the residues' 13.
  Complex c = 0.0;
  for (const Complex& p : members) c += p;
  c /= double(members.size());
  double spread = 0.0;
  for (const Complex& p : members) spread = std::max(spread, std::abs(p - c));
  std::vector<Complex> group = members;
  // A pole closer to the real axis than the cluster size is one cluster with its conjugate.
  const bool real = std::abs(c.imag()) < cluster;
  if (real) {
    spread = std::max(spread, std::abs(c.imag()));
    c = c.real();
    if (group.size() == 1 && members[0].imag() != 0.0) group.push_back(std::conj(members[0]));
  }
  const double weight = real ? 1.0 : 2.0;
  if (group.size() == 1) return pole_terms(c, weight, around);
  double r = std::max(3 * spread, 0.5 / around.t_end);
  r = std::min(r, gap(around.all, c, spread * 1.01 + 1e-300) / 3.0);
  if (r > 1.5 * spread) return contour_terms(c, r, weight, std::abs(c.imag()) > around.half);
  if (cluster / 8.0 < around.floor)
    throw Error("ResidueSeries: the pole cluster at " + str(c) + " is too close to another pole");
  for (const auto& part : linked(members, cluster / 8.0)) cluster_terms(part, cluster / 8.0, around);
}

void ResidueSeries::contour_terms(Complex c, double r, double weight, bool fine)
{
  // (1/2πi)∮ G U L e^{s(t − start)} ds on 64 nodes, summed node by node at each t.
  const int n = 64;
  for (int kq = 0; kq < n; ++kq) {
    const Complex z = r * std::polar(1.0, 2 * pi * (kq + 0.5) / n), s = c + z;
    const Eigen::MatrixXcd G = model_.transfer(s);
    for (std::size_t i = 0; i < inputs_.size(); ++i) {
      const LaplaceInput& in = inputs_[i];
      Eigen::VectorXcd coefficient = weight * G.col(in.channel) * input_at(in, s) * (z / double(n));
      for (Eigen::Index o = 0; o < initial_.size(); ++o) coefficient[o] *= filter_at(bandwidth_[std::size_t(o)], s);
      add({s, in.start, coefficient, fine, i, true});
    }
  }
}

void ResidueSeries::input_terms(std::size_t input, const std::vector<Complex>& poles)
{
  // The input's own poles: the final values, a forced motion.
  const LaplaceInput& in = inputs_[input];
  for (std::size_t i = 0; i < in.nu.size(); ++i) {
    const Complex nu = in.nu[i];
    if (gap(poles, nu, -1.0) < 1e-9 * std::max(std::abs(nu), 1.0))
      throw Error("ResidueSeries: an input's pole " + str(nu) +
                  " coincides with a pole of the closed loop (resonance)");
    const Eigen::MatrixXcd G = model_.transfer(nu);
    Eigen::VectorXcd coefficient = G.col(in.channel) * in.beta[i];
    for (Eigen::Index o = 0; o < initial_.size(); ++o) coefficient[o] *= filter_at(bandwidth_[std::size_t(o)], nu);
    add({nu, in.start, coefficient, false, input, false});
  }
}

void ResidueSeries::filter_terms(std::size_t input)
{
  // The filters' poles, output by output.
  const LaplaceInput& in = inputs_[input];
  const auto no = initial_.size();
  for (Eigen::Index o = 0; o < no; ++o) {
    const double w = bandwidth_[std::size_t(o)];
    if (w <= 0.0) continue;
    for (const double sign : {1.0, -1.0}) {
      const Complex pf = sign > 0.0 ? dae::OutputFilter::pole(w) : std::conj(dae::OutputFilter::pole(w)),
                    residue = w * w / (pf - std::conj(pf));
      const Eigen::MatrixXcd G = model_.transfer(pf);
      Eigen::VectorXcd coefficient = Eigen::VectorXcd::Zero(no);
      coefficient[o] = G(o, in.channel) * input_at(in, pf) * residue;
      add({pf, in.start, coefficient, false, input, true});
    }
  }
}

bool ResidueSeries::acts(double start, double t)
{
  // An input switched on at 0 acts from the first row; a later one from just after its time
  // (a row on a breakpoint is its left limit, as in flexsim run).
  return start > 0.0 ? t > start : t >= 0.0;
}

ResidueSeries::Value ResidueSeries::at(double t) const
{
  const auto no = initial_.size();
  Eigen::VectorXcd all = Eigen::VectorXcd::Zero(no);
  Value v;
  v.error = roundoff * initial_.cwiseAbs();
  for (const Term& term : terms_) {
    if (!acts(term.start, t)) continue;
    const Eigen::VectorXcd ce = term.c * std::exp(term.p * (t - term.start));
    all += ce;
    v.error += (term.fine ? factor_[term.input] + roundoff : roundoff) * std::exp(term.p.real() * (t - term.start)) *
               term.size;
  }
  for (const LeftOut& l : left_out_) {
    const double start = inputs_[l.input].start;
    if (acts(start, t)) v.error += l.amount * std::exp(l.rate * (t - start));
  }
  v.y = initial_ + all.real();
  return v;
}

ResidueSeries::Onset ResidueSeries::onset(std::size_t input) const
{
  const auto no = initial_.size();
  Eigen::VectorXcd sum = Eigen::VectorXcd::Zero(no);
  Onset o{Eigen::VectorXd::Zero(no), Eigen::VectorXd::Zero(no), Eigen::VectorXd::Zero(no)};
  for (const Term& term : terms_) {
    if (term.input != input) continue;
    sum += term.c;
    o.magnitude += term.size;
    o.error += (term.fine ? factor_[input] + roundoff : roundoff) * term.size;
  }
  o.value = sum.real();
  return o;
}

Eigen::VectorXd ResidueSeries::transform_gap(std::size_t input, double sigma) const
{
  const LaplaceInput& in = inputs_[input];
  const auto no = initial_.size();
  // Y(σ): the transfer times the input's transform (and the filter); Ŷ(σ): Σ c/(σ − p). The
  // series takes the real part of its complex terms, conjugates included: Re of the sum is
  // the transform of the real response at a real σ.
  Eigen::VectorXcd exact = model_.transfer(sigma).col(in.channel) * input_at(in, sigma);
  for (Eigen::Index o = 0; o < no; ++o) exact[o] *= filter_at(bandwidth_[std::size_t(o)], sigma);
  Eigen::VectorXcd series = Eigen::VectorXcd::Zero(no);
  for (const Term& term : terms_)
    if (term.input == input) series += term.c / (sigma - term.p);
  return sigma * (exact.real() - series.real()).cwiseAbs();
}

void ResidueSeries::count_left_out(std::size_t input, const Eigen::VectorXd& amount, double rate)
{
  left_out_.push_back({input, amount, rate});
}

Eigen::VectorXd ResidueSeries::final_value() const
{
  Eigen::VectorXcd sum = Eigen::VectorXcd::Zero(initial_.size());
  for (const Term& term : terms_)
    if (!term.transient && term.p == 0.0) sum += term.c;
  return initial_ + sum.real();
}

}  // namespace flexarm::analysis
