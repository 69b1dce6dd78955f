#pragma once
// Per-item seeds for plan/'s random draws (private to the module).

#include <cstdint>

namespace holdfast::detail {

// splitmix64: a seed for item `index` of a stream seeded `seed`. A pure function of both, so
// draws do not depend on which thread or in which order the items are computed.
inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace holdfast::detail
