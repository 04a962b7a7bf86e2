#include "flexarm/analysis/closed_loop_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "flexarm/analysis/closed_loop_modes.hpp"
#include "flexarm/analysis/lti_closed_loop.hpp"

namespace flexarm::analysis {

using Index = Eigen::Index;

ClosedLoopSpectrum closed_loop_spectrum(const dae::MechanicalSystem& system, const control::Controller& controller,
                                        const dae::OutputFilter& filter)
{
  dae::MechanicalSystem homogeneous = system;
  homogeneous.motions.clear();
  const LtiClosedLoop loop = linearize(homogeneous, controller, filter);
  ClosedLoopSpectrum out;
  out.states = loop.size();
  out.abscissa = out.abscissa_low = out.abscissa_high = -std::numeric_limits<double>::infinity();
  // The instrument reading's residues, where the eigenvector basis spans.
  const Eigen::Index response = system.find_reading(filter.reading);
  Eigensystem modes = eigensystem(loop);
  std::optional<ModalResponse> from_rest;
  Eigen::VectorXcd residues;
  if (response >= 0 && modes.spans()) {
    from_rest = modal_response(loop, std::move(modes));
    residues = analysis::residues(loop, *from_rest, system.readings[std::size_t(response)].functional);
  }
  const Eigensystem& spectrum = from_rest ? from_rest->modes : modes;
  const Eigen::VectorXcd& lambda = spectrum.values;
  const Eigen::VectorXd& error = spectrum.errors;
  // The instrument's two poles come last (Eigensystem::values).
  const Index instrument = filter.bandwidth > 0.0 ? lambda.size() - 2 : lambda.size();
  std::vector<Index> listed;
  for (Index i = 0; i < lambda.size(); ++i) {
    const auto l = lambda[i];
    out.abscissa = std::max(out.abscissa, l.real());
    out.abscissa_low = std::max(out.abscissa_low, l.real() - error[i]);
    out.abscissa_high = std::max(out.abscissa_high, l.real() + error[i]);
    if (error[i] > 0.0) out.largest = std::max(out.largest, std::abs(l));  // the filter's exact poles aside
    if (l.imag() >= 0.0) listed.push_back(i);
  }
  std::sort(listed.begin(), listed.end(), [&](Index a, Index b) {
    return lambda[a].imag() != lambda[b].imag() ? lambda[a].imag() < lambda[b].imag()
                                                : lambda[a].real() > lambda[b].real();
  });
  for (const Index i : listed) {
    out.eigenvalues.push_back(lambda[i]);
    out.errors.push_back(error[i]);
    out.sources.emplace_back(i >= instrument ? "instrument" : "arm");
    if (residues.size() > 0) out.amplitudes.push_back((lambda[i].imag() > 0.0 ? 2.0 : 1.0) * std::abs(residues[i]));
  }
  if (residues.size() > 0) {
    out.response = filter.reading;
    const Eigen::VectorXd d = Eigen::VectorXd::Zero(loop.E.cols());
    out.response_final = read(system.readings[std::size_t(response)].functional, state(loop, from_rest->final, d));
    out.response_start = out.response_final + residues.sum().real();
  }
  return out;
}

SettlingEstimate settling_estimate(const ClosedLoopSpectrum& s, double band)
{
  SettlingEstimate out;
  out.time = std::numeric_limits<double>::quiet_NaN();
  const double limit = band * std::abs(s.response_final);
  if (s.amplitudes.empty() || !(limit > 0.0)) return out;
  // A term whose real part round-off cannot tell from 0 (|re| within its bound) stays: it takes
  // its amplitude out of the band; one that grows beyond its bound never settles.
  double floor = 0.0;
  std::vector<bool> decays(s.amplitudes.size(), false);
  for (std::size_t k = 0; k < s.amplitudes.size(); ++k) {
    if (!(s.amplitudes[k] > 0.0)) continue;
    const double re = s.eigenvalues[k].real(), bound = k < s.errors.size() ? s.errors[k] : 0.0;
    if (re > bound) return out;
    decays[k] = re < -bound;
    if (!decays[k]) floor += s.amplitudes[k];
  }
  const double band_left = limit - floor;
  if (!(band_left > 0.0)) return out;
  const auto envelope = [&](double t) {
    double e = 0.0;
    for (std::size_t k = 0; k < s.amplitudes.size(); ++k)
      if (decays[k]) e += s.amplitudes[k] * std::exp(s.eigenvalues[k].real() * t);
    return e;
  };
  double low = 0.0, high = 1.0;
  if (envelope(0.0) <= band_left) {
    high = 0.0;
  } else {
    while (envelope(high) > band_left) {
      low = high;
      high *= 2.0;
      if (!std::isfinite(high) || high > 1e300) return out;
    }
    for (int i = 0; i < 200 && high - low > 1e-12 * high; ++i) {
      const double mid = 0.5 * (low + high);
      (envelope(mid) > band_left ? low : high) = mid;
    }
  }
  out.time = high;
  const double total = envelope(high) + floor;
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < s.amplitudes.size(); ++k)
    if (s.amplitudes[k] > 0.0) order.push_back(k);
  const auto term = [&](std::size_t k) {
    return decays[k] ? s.amplitudes[k] * std::exp(s.eigenvalues[k].real() * high) : s.amplitudes[k];
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return term(a) > term(b); });
  double covered = 0.0;
  for (const std::size_t k : order) {  // the terms that make up 90 % of E there, at most 5
    if (covered >= 0.9 * total || out.dominant.size() == 5) break;
    out.dominant.push_back(k);
    out.shares.push_back(total > 0.0 ? term(k) / total : 0.0);
    covered += term(k);
  }
  return out;
}

}  // namespace flexarm::analysis
