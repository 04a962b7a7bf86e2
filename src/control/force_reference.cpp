#include "flexarm/control/force_reference.hpp"

#include <algorithm>
#include <cmath>

#include "flexarm/error.hpp"
#include "flexarm/math_constants.hpp"

namespace flexarm::control {

double ForceReference::at(double t) const
{
  switch (kind) {
    case Kind::step: return value;
    case Kind::ramp: return t >= duration ? to : t <= 0.0 ? from : from + (to - from) * (t / duration);
    case Kind::sine: return mean + amplitude * std::sin(2.0 * pi * frequency * t);
    case Kind::table: {
      if (t <= table.front().first) return table.front().second;
      if (t >= table.back().first) return table.back().second;
      const auto after = std::upper_bound(table.begin(), table.end(), t,
                                          [](double time, const auto& row) { return time < row.first; });
      const auto& [t1, f1] = *after;
      const auto& [t0, f0] = *(after - 1);
      return f0 + (f1 - f0) * ((t - t0) / (t1 - t0));
    }
  }
  return value;
}

double ForceReference::nominal() const
{
  switch (kind) {
    case Kind::step: return value;
    case Kind::ramp: return to;
    case Kind::sine: return mean;
    case Kind::table: return table.back().second;
  }
  return value;
}

std::string ForceReference::describe() const
{
  switch (kind) {
    case Kind::step: return formatted("a step to %g N", value);
    case Kind::ramp: return formatted("a ramp from %g to %g N over %g s", from, to, duration);
    case Kind::sine: return formatted("a sine %g + %g sin(2 pi %g Hz t) N", mean, amplitude, frequency);
    case Kind::table: return formatted("a table of %zu points", table.size());
  }
  return "";
}

}  // namespace flexarm::control
