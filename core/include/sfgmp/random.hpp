#pragma once
/// \file random.hpp
/// \brief A seeded, portable random source: the same seed gives the same numbers on every
/// platform and standard library (std::*_distribution are not portable, so none is used).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace sfgmp {

/// \brief SplitMix64 finaliser: decorrelates nearby seeds (e.g. seed + index).
inline std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// \brief mt19937_64 with portable uniform, integer and normal draws.
class Rng {
 public:
  /// \brief Generator seeded with mixSeed(seed).
  explicit Rng(std::uint64_t seed = 0) : engine_(mixSeed(seed)) {}
  /// \brief Generator whose engine is seeded with `seed` itself (no mixSeed). SfgmpPlanner's
  /// sampler, the random worlds and the OctoMap import draw from such a stream: their seeds
  /// were defined that way, and every published figure depends on it.
  static Rng unmixed(std::uint64_t seed) {
    Rng r;
    r.engine_.seed(seed);
    return r;
  }
  /// \brief Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// \brief Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// \brief floor(uniform() * n) for n > 0: one draw, a bias below n 2^-53 (cheaper than below()
  /// where that is negligible, e.g. picking one of a few robot body points).
  int index(int n) { return std::min(static_cast<int>(uniform() * n), n - 1); }
  /// \brief Uniform integer in [0, n) (n > 0), unbiased by rejection.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t r;
    do r = engine_(); while (r >= limit);
    return r % n;
  }
  /// \brief Standard normal (Box-Muller, one value per call).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  /// \brief The underlying engine.
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

/// \brief Fisher-Yates shuffle driven by Rng (portable, unlike std::shuffle).
template <typename It>
void shuffle(It first, It last, Rng& rng) {
  const auto n = static_cast<std::uint64_t>(last - first);
  for (std::uint64_t i = n; i > 1; --i) std::swap(first[i - 1], first[rng.below(i)]);
}

}  // namespace sfgmp
