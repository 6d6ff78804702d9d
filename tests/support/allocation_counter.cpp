#include "tests/support/allocation_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

inline void note() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

// glibc's own entry points, which the interposers below forward to.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

extern "C" void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t k, std::size_t n) {
  note();
  return __libc_calloc(k, n);
}
extern "C" void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}

namespace corniche::test {

CountAllocations::CountAllocations() {
  g_allocations = 0;
  g_counting = true;
}
CountAllocations::~CountAllocations() {
  g_counting = false;
}
long CountAllocations::count() const {
  return g_allocations.load();
}

bool allocation_counting_works() {
  long seen = 0;
  {
    CountAllocations scope;
    void* volatile probe = std::malloc(32);
    seen = scope.count();
    std::free(probe);
  }
  return seen == 1;
}

}  // namespace corniche::test
