#pragma once
// The engine's random numbers: xoshiro256** (Blackman & Vigna 2018), seeded through splitmix64.
// Small (32 bytes of state, saved in checkpoints), fast, and the same sequence on every platform,
// so that a scene and a seed determine a run bit for bit.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace knudsen::md {

class Random {
 public:
  explicit Random(std::uint64_t seed = 1) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& word : state_) word = splitmix64(x);
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in (0, 1]: the argument of a logarithm (eqs 1–3) is never zero.
  double uniform_positive() { return 1.0 - uniform(); }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Two independent standard normal deviates by the Box–Muller transform (the form of eqs 1–2).
  void normal_pair(double& a, double& b) {
    const double radius = std::sqrt(-2.0 * std::log(uniform_positive()));
    const double angle = 2.0 * std::numbers::pi * uniform();
    a = radius * std::cos(angle);
    b = radius * std::sin(angle);
  }

  const std::uint64_t* state() const { return state_; }
  std::uint64_t* state() { return state_; }
  static constexpr int state_words = 4;

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_[state_words];
};

}  // namespace knudsen::md
