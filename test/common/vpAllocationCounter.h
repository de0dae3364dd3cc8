/*
 * Heap allocation counter of the allocation-free tests (library vispnmpc_test_allocation, test/common): glibc's
 * malloc family is interposed in every test binary that links the library. Every C++ allocation (operator new),
 * Eigen's aligned_malloc, ViSP's arrays and the C library end up there; counting is switched on only around the code
 * under test:
 *
 *   vpAllocationCounter a;
 *   estimator.propagate(v, q);
 *   EXPECT_EQ(a.stop(), 0);
 *
 * Not available (available() false, stop() returns 0) without glibc or under AddressSanitizer, which owns the
 * allocator; a test then skips with GTEST_SKIP() when available() is false.
 * GPL-2.0-or-later.
 */
#ifndef VP_ALLOCATION_COUNTER_H
#define VP_ALLOCATION_COUNTER_H

//! Counts the heap allocations of the process from its construction to stop() (one counter at a time).
class vpAllocationCounter
{
public:
  vpAllocationCounter();
  ~vpAllocationCounter();
  vpAllocationCounter(const vpAllocationCounter &) = delete;
  vpAllocationCounter &operator=(const vpAllocationCounter &) = delete;
  //! Stops counting and returns the allocations counted since the construction.
  long stop();
  //! True where the allocator is interposed (glibc, no AddressSanitizer).
  static bool available();
};

//! The counter sees heap allocations: a new std::vector of 100 doubles makes at least two (object and buffer).
//! Does nothing where the counter is not available.
void vpExpectAllocationCounterSeesAllocations();

#endif
