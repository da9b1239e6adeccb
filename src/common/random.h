#pragma once
// Portable seeded randomness: the same numbers from the same seed on every
// platform and standard library, so that a printed seed replays anywhere.
// std::hash and the std:: distributions are implementation-defined; the
// std::mt19937_64 engine is fully specified and is what we draw from.
#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>

namespace dircon {

/// FNV-1a, 64 bit: a fixed hash for seeds derived from names (and for exact
/// byte keys). `h` continues a hash over several pieces.
constexpr std::uint64_t kFnv1a64Offset = 14695981039346656037ULL;
constexpr std::uint64_t fnv1a64(std::string_view s, std::uint64_t h = kFnv1a64Offset) {
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

/// Uniform on (0, 1) from the top 53 bits of one draw.
inline double uniformOpen01(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

/// Standard normal by Box–Muller (two draws per value; no cached second value,
/// so the stream position depends only on how many values were drawn).
inline double standardNormal(std::mt19937_64& rng) {
  const double u1 = uniformOpen01(rng), u2 = uniformOpen01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925 * u2);
}

}  // namespace dircon
