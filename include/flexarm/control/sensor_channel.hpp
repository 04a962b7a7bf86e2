#pragma once
/// @file What a sensor adds to a reading before a law sees it: offset, noise, quantisation.
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "flexarm/control/bind_by_name.hpp"

namespace flexarm::control {

/// sensors.<reading>: the value a law reads is q·round((m + offset + n)/q), n ~ N(0, σ²)
/// drawn anew at each sample (an offset and noise before the converter, the converter's steps
/// last). Noise and quantisation need a sampled law; an offset applies to any law.
struct SensorChannel {
  std::string reading;        ///< a reading the model declares and the law reads
  double offset = 0.0;        ///< in the reading's unit
  double noise_sd = 0.0;      ///< σ, >= 0
  double quantization = 0.0;  ///< q, >= 0 (0: none)
  std::string location;       ///< "file:line:column: sensors.<reading>", for messages

  /// The value read for m with the standard normal draw `normal` (unused where σ = 0).
  [[nodiscard]] double read(double m, double normal) const
  {
    double value = m + offset + noise_sd * normal;
    if (quantization > 0.0) value = quantization * std::nearbyint(value / quantization);
    return value;
  }
  [[nodiscard]] bool sampled_only() const { return noise_sd > 0.0 || quantization > 0.0; }
};

/// The channel of each of a law's `readings` (null: none; the law named `law` in messages). A
/// channel on a reading the law does not read would change nothing: ConfigError at the channel.
[[nodiscard]] inline std::vector<const SensorChannel*> channels_for(const std::vector<SensorChannel>& channels,
                                                                    const std::vector<std::string>& readings,
                                                                    const std::string& law)
{
  return bind_by_name(channels, readings, &SensorChannel::reading, law, "read", "sensor");
}

/// The sensors of a run: the channels and the noise's seed (sensors.seed).
struct Sensors {
  std::vector<SensorChannel> channels;
  std::uint64_t seed = 0;
  [[nodiscard]] bool sampled_only() const
  {
    for (const auto& c : channels)
      if (c.sampled_only()) return true;
    return false;
  }
};

/// Standard normal numbers from a seed, the same sequence on every platform: the 64-bit
/// Mersenne twister (its output is fixed by the C++ standard) through Box–Muller, since
/// std::normal_distribution's algorithm is left to each library.
class NormalSequence {
 public:
  explicit NormalSequence(std::uint64_t seed) : bits_(seed) {}
  double next()
  {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // Two uniforms on (0, 1] from 53 bits each.
    const double u1 = (double(bits_() >> 11) + 1.0) * 0x1.0p-53, u2 = (double(bits_() >> 11) + 1.0) * 0x1.0p-53;
    const double radius = std::sqrt(-2.0 * std::log(u1)), angle = 6.283185307179586 * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  std::mt19937_64 bits_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace flexarm::control
