// Counts heap allocations in a test binary, to check that a control cycle or a solve allocates
// nothing. Linking `corniche_test_allocation` interposes malloc, calloc and realloc for the whole
// binary (operator new, Eigen and Bullet all allocate through malloc); counting is off unless a
// CountAllocations scope is alive.
#pragma once

namespace corniche::test {

/// Counts the allocations made, by any thread, while this object is alive. Scopes do not nest.
class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;

  /// Allocations made since construction.
  long count() const;
};

/// Runs f and returns how many allocations it made.
template <class F>
long allocations_during(F&& f) {
  CountAllocations scope;
  f();
  return scope.count();
}

/// True when the interposer really sees this binary's mallocs (a sanitizer or a static link
/// could bypass it, which would make every "no allocation" test pass vacuously).
bool allocation_counting_works();

}  // namespace corniche::test
