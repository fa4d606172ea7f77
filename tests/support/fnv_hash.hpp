// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// FNV-1a, 64 bits: the fingerprint the determinism and model tests take of every pose and sensor value
// (the bytes themselves, so any change of rounding changes it).

#include <cstddef>
#include <cstdint>

namespace recolab::test {

struct Fnv1a {
  std::uint64_t value = 14695981039346656037ull;
  void add(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      value ^= p[i];
      value *= 1099511628211ull;
    }
  }
};

}  // namespace recolab::test
