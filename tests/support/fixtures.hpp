// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shared test helpers: tolerances, inline scenes, scratch directories. Header-only so every test binary
// (normal and sanitizer) can use it.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <string>

#include "recolab/common/error.hpp"
#include "recolab/common/json.hpp"
#include "support/paths.hpp"  // scratchDir(), sourceDir()

namespace recolab::test {

/// Expects `f` to throw an Error whose message contains every fragment (the file, the field, the reason).
template <class F>
void expectError(F f, std::initializer_list<const char*> fragments) {
  try {
    f();
    ADD_FAILURE() << "no error thrown";
  } catch (const Error& e) {
    for (const char* frag : fragments)
      EXPECT_NE(std::string(e.what()).find(frag), std::string::npos)
          << "message: " << e.what() << "\nmissing: " << frag;
  }
}

/// Tolerances used across the suite, in one place.
inline constexpr double kExact = 1e-12;   ///< same arithmetic done twice
inline constexpr double kTight = 1e-9;    ///< closed-form values
inline constexpr double kPhysics = 1e-3;  ///< simulated vs analytic physics (relative)
/// A value of order 1 that went through single precision (float ε ≈ 1.2e-7, a few roundings), e.g. the
/// recorded link poses.
inline constexpr double kFloatRounding = 1e-6;
/// One millimetre, in metres: how exactly a simulated body settles where geometry says it rests.
inline constexpr double kMillimetre = 1e-3;

inline Json json(const char* text) {
  return Json::parse(text);
}

}  // namespace recolab::test
