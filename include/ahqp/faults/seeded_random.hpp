// A small seeded random generator whose sequence is fixed by this code alone (not by the
// standard library's distributions), so a seed gives bit-identical runs on every platform.
#pragma once

#include <cstdint>

namespace ahqp::faults {

/// SplitMix64 (Steele, Lea and Flood, OOPSLA 2014) with uniform and Gaussian draws.
/// Never allocates.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed = 1) : state_(seed) {}

  /// The next 64 random bits.
  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi] (inclusive).
  long uniform_int(long lo, long hi);
  /// Standard normal (Box–Muller; one draw per call, the pair's second value is discarded so
  /// the generator holds no hidden state besides its counter).
  double normal();
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }

 private:
  std::uint64_t state_;
};

}  // namespace ahqp::faults
