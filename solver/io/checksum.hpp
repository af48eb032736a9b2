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
  /// "v2:" and 16 hex digits: the scheme is named so that another can replace it later.
  std::string text() const {
    char buf[24];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return std::string("v2:") + buf;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace inchm::io
