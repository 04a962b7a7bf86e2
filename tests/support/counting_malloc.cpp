// Counts heap allocations while test_support::count_allocations is on, by interposing the C
// allocator (operator new and Eigen both end in malloc). glibc exports its own entry points as
// __libc_*, so these forward there. Not built with the sanitizers, which interpose malloc too.
#include <cstddef>
#include <cstring>

#include "counting_malloc.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace test_support {
thread_local bool count_allocations = false;
thread_local long allocations = 0;
}  // namespace test_support

namespace {
void note()
{
  if (test_support::count_allocations) ++test_support::allocations;
}
}  // namespace

extern "C" {
void* malloc(std::size_t n)
{
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size)
{
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n)
{
  note();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n)
{
  note();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n)
{
  note();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n)
{
  note();
  *out = __libc_memalign(alignment, n);
  return *out ? 0 : 12;  // ENOMEM
}
void free(void* p) { __libc_free(p); }
}
