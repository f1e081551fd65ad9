#pragma once

#include <cmath>
#include <cstdint>

namespace stripeslam {

// SplitMix64 finalizer: a well-mixed 64-bit hash of a 64-bit key. Used to
// derive independent, order-free random streams (per frame, per surface) so
// the output depends only on the seed, never on evaluation order.
inline uint64_t MixBits(uint64_t key) {
  key += 0x9E3779B97F4A7C15ull;
  key = (key ^ (key >> 30)) * 0xBF58476D1CE4E5B9ull;
  key = (key ^ (key >> 27)) * 0x94D049BB133111EBull;
  return key ^ (key >> 31);
}

inline uint64_t HashCombine(uint64_t a, uint64_t b) {
  return MixBits(a ^ (MixBits(b) + 0x632BE59BD9B4E019ull));
}

// Uniform in [0, 1) from a hash.
inline double HashToUnit(uint64_t hash) {
  return static_cast<double>(hash >> 11) * (1.0 / 9007199254740992.0);
}

// A small seeded generator with its own uniform and Gaussian transforms, so
// the stream is byte-identical across standard libraries (std::
// normal_distribution is implementation-defined).
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(MixBits(seed)) {}

  uint64_t NextBits() {
    state_ += 0x9E3779B97F4A7C15ull;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform() { return HashToUnit(NextBits()); }
  double Uniform(double low, double high) {
    return low + (high - low) * Uniform();
  }
  // Standard normal by Box-Muller (one of the pair is cached).
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = Uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 6.283185307179586 * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }
  double Gaussian(double std) { return std * Gaussian(); }
  // +1 or -1 with equal probability.
  double Sign() { return (NextBits() >> 63) ? 1.0 : -1.0; }

 private:
  uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace stripeslam
