#pragma once
// Seed mixing shared by every stochastic model (simulated truths, CTD noise, Monte-Carlo TL
// realizations, routing regimes): SplitMix64 (Steele, Lea and Flood 2014). Streams derived by
// mixing (seed, index) are decorrelated and do not depend on thread count or evaluation order,
// which is what common random numbers need.
#include <cstdint>

namespace areabench {

// The SplitMix64 finaliser (a bijection of 64-bit words).
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// One SplitMix64 step from state x: mix64(x + golden gamma).
inline std::uint64_t splitmix64(std::uint64_t x) { return mix64(x + 0x9e3779b97f4a7c15ull); }

// Seed streams (issue 26): streams = disjoint named streams, the seed of stream NAME with key K
// is stream_seed(NAME, K); legacy = one seed for everything (the results before issue 26).
enum class Seeding { Streams, Legacy };
inline const char* to_string(Seeding s) { return s == Seeding::Streams ? "streams" : "legacy"; }

// splitmix64(FNV-1a(name) xor splitmix64(key)): streams of one key differ by their name.
inline std::uint64_t stream_seed(const char* name, std::uint64_t key) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (; *name; ++name) h = (h ^ static_cast<unsigned char>(*name)) * 0x100000001b3ull;
  return splitmix64(h ^ splitmix64(key));
}

}  // namespace areabench
