#pragma once
/// @file A sign change of a continuous function, bisected to machine precision.
#include <limits>

namespace flexarm::analysis {

/// The root of f in [lo, hi], where f(lo) = f_lo and f(hi) have opposite signs: bisection
/// until the bracket is 4ε relative (at most 200 halvings); an exact zero ends it early.
template <class F>
[[nodiscard]] double bisect_sign_change(F&& f, double lo, double hi, double f_lo)
{
  for (int i = 0; i < 200 && hi - lo > 4 * std::numeric_limits<double>::epsilon() * hi; ++i) {
    const double mid = 0.5 * (lo + hi), f_mid = f(mid);
    if (f_mid == 0.0) return mid;
    if ((f_mid < 0) == (f_lo < 0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

/// The root of f in [lo, hi] if f changes sign there (bisect_sign_change), else NaN: the
/// refinement roots_by_count takes from a characteristic function.
template <class F>
[[nodiscard]] double sign_change_in(F&& f, double lo, double hi)
{
  const double f_lo = f(lo), f_hi = f(hi);
  if (f_lo == 0.0) return lo;
  if ((f_lo < 0) == (f_hi < 0)) return std::numeric_limits<double>::quiet_NaN();
  return bisect_sign_change(f, lo, hi, f_lo);
}

}  // namespace flexarm::analysis
