// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Whether this test program is built with AddressSanitizer (the asan.* variants of the core's tests,
// tests/CMakeLists.txt). A few slow cases run a shorter version there, or fewer robots, where the plain
// build runs them in full; each says what it leaves to the plain build.

#if defined(__SANITIZE_ADDRESS__)
#define RECOLAB_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RECOLAB_TEST_UNDER_ASAN 1
#endif
#endif
#ifndef RECOLAB_TEST_UNDER_ASAN
#define RECOLAB_TEST_UNDER_ASAN 0
#endif

namespace recolab::test {

inline constexpr bool kUnderAsan = RECOLAB_TEST_UNDER_ASAN != 0;

}  // namespace recolab::test
