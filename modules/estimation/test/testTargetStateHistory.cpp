// The history of vpTargetMotionEstimator (vpTargetStateHistory.h): a ring buffer that keeps the last steps in order
// through the wrap-around, and forgets them on clear().
#include <algorithm>

#include <gtest/gtest.h>

#include "vpTargetStateHistory.h"

using namespace vpTargetEstimation;

TEST(TargetStateHistory, KeepsTheLastStepsInOrder)
{
  const unsigned int capacity = 4;
  StateHistory h(capacity);
  EXPECT_EQ(h.capacity(), capacity);
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.kept(), 0u);
  EXPECT_EQ(h.step(), -1);
  EXPECT_EQ(h.current(), nullptr);
  for (int k = 0; k < 11; ++k) {
    StepRecord &e = h.advance();
    EXPECT_FALSE(e.hasState);
    e.vW[0] = k; // tag the step
    e.hasState = k % 2 == 0;
    EXPECT_EQ(&e, &h.at(0));
    EXPECT_EQ(h.step(), k);
    EXPECT_EQ(h.count(), std::min<unsigned int>(k + 1, capacity));
    EXPECT_EQ(h.kept(), h.count() - 1);
    for (unsigned int ago = 0; ago < h.count(); ++ago)
      EXPECT_EQ(h.at(ago).vW[0], k - static_cast<int>(ago)) << k << " " << ago;
    EXPECT_EQ(h.current(), e.hasState ? &e : nullptr);
  }
  // A recorded step keeps its contents until its slot comes round, one step after it left the kept steps: the
  // buffer holds the previous step while the latest one is predicted from it.
  h.at(capacity - 1).P(0, 0) = 7.0;
  h.advance();
  EXPECT_EQ(h.at(capacity).P(0, 0), 7.0);
  h.advance();
  EXPECT_EQ(h.at(0).P(0, 0), 7.0); // advance() only clears hasState, the caller overwrites the rest
  EXPECT_FALSE(h.at(0).hasState);
}

TEST(TargetStateHistory, OneStepKeepsThePreviousStepWhileAdvancing)
{
  // Capacity 1 (no delayed measurement): the latest step only is kept, yet the previous one survives advance().
  StateHistory h(1);
  for (int k = 0; k < 5; ++k) {
    StepRecord &e = h.advance();
    EXPECT_EQ(h.count(), 1u);
    EXPECT_EQ(h.kept(), 0u);
    if (k > 0) {
      EXPECT_NE(&h.at(1), &e);
      EXPECT_EQ(h.at(1).vW[0], k - 1);
      EXPECT_TRUE(h.at(1).hasState);
    }
    e.vW[0] = k;
    e.hasState = true;
  }
}

TEST(TargetStateHistory, ClearForgetsEveryStep)
{
  StateHistory h(3);
  for (int k = 0; k < 5; ++k) {
    StepRecord &e = h.advance();
    e.x.setConstant(k);
    e.mu[0] = 0.25;
    e.hasState = true;
  }
  h.clear();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.step(), -1);
  EXPECT_EQ(h.current(), nullptr);
  const StepRecord &e = h.advance();
  EXPECT_EQ(h.step(), 0);
  EXPECT_EQ(e.x, Vec12::Zero());
  EXPECT_EQ(e.mu[0], 1.0); // a fresh record: one model at probability 1
  // swap() exchanges the buffers and their positions.
  StateHistory other(5);
  other.swap(h);
  EXPECT_EQ(other.capacity(), 3u);
  EXPECT_EQ(other.count(), 1u);
  EXPECT_EQ(h.capacity(), 5u);
  EXPECT_EQ(h.count(), 0u);
}
