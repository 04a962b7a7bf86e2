#pragma once
// Heap-allocation counter for tests (tests/support/counting_malloc.cpp). FLEXARM_COUNTING_MALLOC
// is defined where it is linked in (not in sanitizer builds).
namespace test_support {
extern thread_local bool count_allocations;
extern thread_local long allocations;

/// Number of heap allocations `f()` makes on this thread.
template <class F>
long allocations_in(F&& f)
{
  allocations = 0;
  count_allocations = true;
  f();
  count_allocations = false;
  return allocations;
}
}  // namespace test_support
