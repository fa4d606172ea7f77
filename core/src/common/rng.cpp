// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/common/rng.hpp"

#include <cstdio>

#include "recolab/common/error.hpp"

namespace recolab {

std::string Rng::stateString() const {
  char buf[4 * 16 + 1];
  std::snprintf(buf, sizeof buf, "%016llx%016llx%016llx%016llx", static_cast<unsigned long long>(s_[0]),
                static_cast<unsigned long long>(s_[1]), static_cast<unsigned long long>(s_[2]),
                static_cast<unsigned long long>(s_[3]));
  return buf;
}

Rng Rng::fromStateString(const std::string& s) {
  if (s.size() != 64) throw Error("RNG state: expected 64 hex digits, got " + std::to_string(s.size()));
  Rng r;
  State st{};
  for (int i = 0; i < 4; ++i) {
    std::uint64_t v = 0;
    for (int k = 0; k < 16; ++k) {
      const char c = s[static_cast<std::size_t>(i * 16 + k)];
      int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : -1;
      if (d < 0) throw Error("RNG state: not a hex digit '" + std::string(1, c) + "'");
      v = (v << 4) | static_cast<std::uint64_t>(d);
    }
    st[static_cast<std::size_t>(i)] = v;
  }
  r.setState(st);
  return r;
}

}  // namespace recolab
