#include "vpAllocationCounter.h"

#include <atomic>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define VP_ALLOCATION_COUNTER_INTERPOSED 1
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
#ifdef VP_ALLOCATION_COUNTER_INTERPOSED
void count()
{
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
#endif
} // namespace

vpAllocationCounter::vpAllocationCounter()
{
  g_allocations = 0;
  g_counting = true;
}

vpAllocationCounter::~vpAllocationCounter()
{
  g_counting = false;
}

long vpAllocationCounter::stop()
{
  g_counting = false;
  return g_allocations.load();
}

bool vpAllocationCounter::available()
{
#ifdef VP_ALLOCATION_COUNTER_INTERPOSED
  return true;
#else
  return false;
#endif
}

void vpExpectAllocationCounterSeesAllocations()
{
  if (!vpAllocationCounter::available())
    return;
  vpAllocationCounter a;
  std::vector<double> *v = new std::vector<double>(100);
  const long n = a.stop();
  delete v;
  EXPECT_GE(n, 2);
}

#ifdef VP_ALLOCATION_COUNTER_INTERPOSED
extern "C" void *__libc_malloc(size_t);
extern "C" void *__libc_calloc(size_t, size_t);
extern "C" void *__libc_realloc(void *, size_t);
extern "C" void *__libc_memalign(size_t, size_t);
extern "C" void *malloc(size_t n)
{
  count();
  return __libc_malloc(n);
}
extern "C" void *calloc(size_t a, size_t b)
{
  count();
  return __libc_calloc(a, b);
}
extern "C" void *realloc(void *p, size_t n)
{
  count();
  return __libc_realloc(p, n);
}
extern "C" void *memalign(size_t a, size_t n)
{
  count();
  return __libc_memalign(a, n);
}
extern "C" void *aligned_alloc(size_t a, size_t n)
{
  count();
  return __libc_memalign(a, n);
}
extern "C" int posix_memalign(void **p, size_t a, size_t n)
{
  count();
  *p = __libc_memalign(a, n);
  return *p ? 0 : 12; // ENOMEM
}
#endif
