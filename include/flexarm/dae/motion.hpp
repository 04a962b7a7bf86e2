#pragma once
/// @file Prescribed motions g(t) of a constraint row G q = g(t): how a hub coordinate follows
/// a given time history, its multiplier then being the force or torque that imposes it.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace flexarm::dae {

/// A linear generator of a motion: ẇ = S w, w(0) = w0, g = c w (so ġ = c S w, g̈ = c S² w):
/// how exact propagation carries a prescribed motion, as more states of the LTI system.
struct Exosystem {
  Eigen::MatrixXd S;
  Eigen::RowVectorXd c;
  Eigen::VectorXd w0;
};

/// A smooth time history with its first two derivatives (the DAE enforces G q = g and
/// G v = ġ, and its consistent start G v̇ = g̈).
class Motion {
 public:
  virtual ~Motion() = default;
  [[nodiscard]] virtual double value(double t) const = 0;
  [[nodiscard]] virtual double rate(double t) const = 0;
  [[nodiscard]] virtual double acceleration(double t) const = 0;
  [[nodiscard]] virtual std::string describe() const = 0;  ///< e.g. "0.001 (1 - cos 600 t)/2"
  /// g ≡ 0: the coordinate is held (a locked hub), the constraint does not depend on time.
  [[nodiscard]] virtual bool holds() const { return false; }
  /// The motion's exosystem, if it has one (a spline table has none: it runs on IDA only).
  [[nodiscard]] virtual bool exosystem(Exosystem& out) const
  {
    (void)out;
    return false;
  }
};

using MotionPtr = std::shared_ptr<const Motion>;

/// g = 0: a locked coordinate.
[[nodiscard]] MotionPtr hold();
/// g = a(1 − cos ωt)/2: from rest to a at t = π/ω and back, smooth (ġ(0) = 0).
[[nodiscard]] MotionPtr cosine_ramp(double amplitude, double omega);
/// g = a sin ωt (ġ(0) = aω: the start is not at rest).
[[nodiscard]] MotionPtr sine(double amplitude, double omega);
/// g = rate · t.
[[nodiscard]] MotionPtr ramp(double rate);
/// Through the points (t_i, g_i), t_0 = 0 < t_1 < …: a cubic spline with zero slope at both
/// ends (C², so the multiplier is continuous inside), then g = g_last. Throws Error for
/// fewer than two points or times not strictly increasing from 0.
[[nodiscard]] MotionPtr table(const std::vector<double>& times, const std::vector<double>& values);

}  // namespace flexarm::dae
