// PCG32 (O'Neill 2014, "PCG: a family of simple fast space-efficient statistically good
// algorithms for random number generation"): 64-bit LCG state, XSH-RR output. Each scan point
// (and pass) gets its own stream from (seed, stream id), which is what makes renders identical
// whatever the thread count: no generator is shared between work items.
#pragma once

#include <cstdint>

namespace ellipsis {

class Pcg32 {
 public:
  Pcg32(std::uint64_t seed, std::uint64_t stream) { reseed(seed, stream); }

  void reseed(std::uint64_t seed, std::uint64_t stream) {
    m_state = 0;
    m_inc = (mix(stream) << 1u) | 1u;
    next_u32();
    m_state += mix(seed);
    next_u32();
  }

  std::uint32_t next_u32() {
    const std::uint64_t old = m_state;
    m_state = old * 6364136223846793005ULL + m_inc;
    const auto xorshifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
    const auto rot = std::uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }

  // Uniform double in [0, 1) with 53 random bits (two outputs).
  double next_double() {
    const std::uint64_t hi = next_u32() >> 5;  // 27 bits
    const std::uint64_t lo = next_u32() >> 6;  // 26 bits
    return double((hi << 26) | lo) * (1.0 / 9007199254740992.0);
  }

 private:
  // SplitMix64 finaliser: decorrelates nearby seeds and stream ids.
  static std::uint64_t mix(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  std::uint64_t m_state = 0;
  std::uint64_t m_inc = 1;
};

}  // namespace ellipsis
