// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Counts every allocation the program makes through global operator new, so a test can check that a hot
// loop allocates nothing. The replacement operators live in allocation_counter.cpp: a test binary that
// includes this header must also compile that file (once: a program replaces operator new in exactly one
// translation unit; tests/CMakeLists.txt adds it to the binaries that use it).

namespace recolab::test {

/// How many times global operator new (any unaligned form, throwing or nothrow) has been called so far, on
/// any thread. A check takes the difference around the code it looks at.
long long allocationCount();

}  // namespace recolab::test
