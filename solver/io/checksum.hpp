#pragma once
/// @file checksum.hpp
/// @brief A 64-bit checksum over values (not bytes in memory), so a dump's checksum is the same
/// on any machine that reads the same numbers: each value enters as its 64-bit pattern.
///
/// For corruption (a truncated copy, a flipped bit on a disk), not against an adversary: an FNV-1a
/// style multiply per word with an extra shift so high bits reach the low ones.

#include <bit>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace inchm::io {

class Checksum {
 public:
  void add(std::uint64_t word) {
    h_ ^= word;
    h_ *= 0x100000001b3ULL;
    h_ ^= h_ >> 29;
  }
  void add(double v) { add(std::bit_cast<std::uint64_t>(v)); }
  void add(std::int32_t v) { add(static_cast<std::uint64_t>(static_cast<std::uint32_t>(v))); }
  void add(long long v) { add(static_cast<std::uint64_t>(v)); }
  void add(std::string_view s) {
    add(static_cast<std::uint64_t>(s.size()));
    for (unsigned char c : s) add(static_cast<std::uint64_t>(c));
  }
  /// The scheme's name, ':' and 16 hex digits: "v2" (every value in order) or "v3" (each
  /// dataset's values entered as the sum of their shares, value_share below).
  std::string text(const char* scheme = "v2") const {
    char buf[24];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return std::string(scheme) + ":" + buf;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

/// splitmix64's finaliser: every input bit reaches every output bit.
inline std::uint64_t mix64(std::uint64_t z) {
  z ^= z >> 30;
  z *= 0xbf58476d1ce4e5b9ULL;
  z ^= z >> 27;
  z *= 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Scheme v3 (snapshots written by several ranks at once): value k of a dataset contributes
/// value_share(k, bits); the shares of disjoint rows add (mod 2^64) to the dataset's sum in any
/// order, so each rank sums its own rows and one sum over the ranks completes it.
inline std::uint64_t value_share(std::uint64_t index, std::uint64_t bits) {
  return mix64(bits + mix64(index + 0x9e3779b97f4a7c15ULL));
}
inline std::uint64_t value_share(std::uint64_t index, double v) {
  return value_share(index, std::bit_cast<std::uint64_t>(v));
}
inline std::uint64_t value_share(std::uint64_t index, std::int32_t v) {
  return value_share(index, static_cast<std::uint64_t>(static_cast<std::uint32_t>(v)));
}

}  // namespace inchm::io
