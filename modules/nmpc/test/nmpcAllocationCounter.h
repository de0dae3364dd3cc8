/*
 * Heap allocation counter for the allocation-free tests of the stage-wise solvers: glibc's malloc family interposed
 * in the test binary that includes this header (include it in exactly one translation unit of that binary). Every
 * C++ allocation (operator new), Eigen's aligned_malloc and the C library end up here; counting is switched on only
 * around the code under test:
 *
 *   nmpcAllocations a;
 *   solver.solve(...);
 *   EXPECT_EQ(a.stop(), 0);
 */
#ifndef NMPC_ALLOCATION_COUNTER_H
#define NMPC_ALLOCATION_COUNTER_H

#include <atomic>
#include <cstdlib>
#include <malloc.h>
#include <vector>

#include <gtest/gtest.h>

extern "C" void *__libc_malloc(size_t);
extern "C" void *__libc_calloc(size_t, size_t);
extern "C" void *__libc_realloc(void *, size_t);
extern "C" void *__libc_memalign(size_t, size_t);
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void count()
{
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}

//! Counts the heap allocations from its construction to stop().
struct nmpcAllocations
{
  nmpcAllocations()
  {
    g_allocations = 0;
    g_counting = true;
  }
  long stop()
  {
    g_counting = false;
    return g_allocations.load();
  }
};

//! The counter sees heap allocations: a new std::vector of 100 doubles makes at least two (object and buffer).
inline void nmpcExpectCounterSeesAllocations()
{
  nmpcAllocations a;
  std::vector<double> *v = new std::vector<double>(100);
  const long n = a.stop();
  delete v;
  EXPECT_GE(n, 2);
}

//! A solve counted by nmpcAllocations: usable (not failure), did some work, and allocated nothing.
template <typename Summary, typename Termination>
void nmpcExpectAllocationFreeSolve(const Summary &sum, Termination failure, long allocations, int N)
{
  EXPECT_NE(sum.termination, failure);
  EXPECT_GE(sum.iterations + sum.costEvaluations, 1);
  EXPECT_EQ(allocations, 0) << "heap allocations in a warm-started solve, N = " << N;
}
} // namespace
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
