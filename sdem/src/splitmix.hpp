// splitmix64 (Steele, Lea & Flood 2014): a small seeded generator whose whole state is one
// integer, so it checkpoints as that integer. Internal to sdem (engine, deposition, sandbox).
#pragma once

#include <cstdint>

namespace smear::sdem {

struct SplitMix64 {
  std::uint64_t s = 0;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1) from the top 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

}  // namespace smear::sdem
