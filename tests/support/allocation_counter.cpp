// SPDX-License-Identifier: GPL-3.0-or-later
// Global operator new and delete, replaced to count allocations (see allocation_counter.hpp). Every
// unaligned form is replaced (the nothrow ones too: std::stable_sort uses them), so each allocation here is
// a malloc and each release a free, whatever form the caller uses.

#include "support/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

// The replaced operators pair malloc with free consistently; GCC cannot see that once they are inlined.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<long long> gAllocations{0};

void* countedAlloc(std::size_t n) noexcept {
  gAllocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
}  // namespace

long long recolab::test::allocationCount() {
  return gAllocations.load(std::memory_order_relaxed);
}

void* operator new(std::size_t n) {
  if (void* p = countedAlloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = countedAlloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return countedAlloc(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return countedAlloc(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
