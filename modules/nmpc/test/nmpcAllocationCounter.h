/*
 * Heap allocation checks of the allocation-free tests of the stage-wise solvers, on the project's allocation counter
 * (test/common/vpAllocationCounter.h, library vispnmpc_test_allocation):
 *
 *   nmpcAllocations a;
 *   solver.solve(...);
 *   EXPECT_EQ(a.stop(), 0);
 */
#ifndef NMPC_ALLOCATION_COUNTER_H
#define NMPC_ALLOCATION_COUNTER_H

#include <gtest/gtest.h>

#include "vpAllocationCounter.h"

namespace {
//! Counts the heap allocations from its construction to stop().
using nmpcAllocations = vpAllocationCounter;

//! The counter sees heap allocations: a new std::vector of 100 doubles makes at least two (object and buffer).
inline void nmpcExpectCounterSeesAllocations()
{
  vpExpectAllocationCounterSeesAllocations();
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

#endif
