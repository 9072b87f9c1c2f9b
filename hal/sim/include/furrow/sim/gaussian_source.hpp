#pragma once
// Standard normal variates from a seeded std::mt19937_64 via the Box-Muller transform.
// Written out (rather than std::normal_distribution, whose algorithm is left to the library)
// so a seed gives the same sequence with every standard library.

#include <cstdint>
#include <random>

namespace furrow::sim {

class GaussianSource {
 public:
  explicit GaussianSource(std::uint64_t seed) noexcept : engine_(seed) {}

  /// Restarts the sequence of `seed`.
  void reseed(std::uint64_t seed) noexcept;
  /// Next N(0, 1) variate; consumes two engine outputs every second call.
  double next() noexcept;

 private:
  /// Uniform on (0, 1]: 53 random bits, never 0, so log() stays finite.
  double uniform_open_zero() noexcept;

  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace furrow::sim
