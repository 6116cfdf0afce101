// fnv1a.hpp (private): the 64-bit FNV-1a hash, one definition for the grid's content hash (kept
// in graph files: its values must never change), the baselines' word hash and io::fnv1a64.
#pragma once

#include <cstdint>
#include <string_view>

namespace taut::detail {

inline constexpr uint64_t kFnv1aOffset = 0xcbf29ce484222325ull;  // 14695981039346656037
inline constexpr uint64_t kFnv1aPrime = 0x100000001b3ull;        // 1099511628211
/// The offset basis Grid::hash (and the baselines' word hash) start from: the published one
/// with its last decimal digit lost. Graph files store the grid's hash, so it stays.
inline constexpr uint64_t kGridHashOffset = 1469598103934665603ull;

/// One step: the hash so far xor the next value (a byte, or a wider unit where the caller says
/// so), times the prime.
constexpr uint64_t fnv1a_step(uint64_t h, uint64_t value) {
  return (h ^ value) * kFnv1aPrime;
}

/// The hash of a byte string, continuing from `h`.
constexpr uint64_t fnv1a(std::string_view bytes, uint64_t h = kFnv1aOffset) {
  for (const char c : bytes) h = fnv1a_step(h, uint8_t(c));
  return h;
}

}  // namespace taut::detail
