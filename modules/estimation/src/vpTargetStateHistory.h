/*
 * Internal to visp_estimation (not installed): the history of vpTargetMotionEstimator, a ring buffer of the last
 * control steps (estimate and vehicle inputs), in which a delayed measurement is fused at its own step.
 * GPL-2.0-or-later.
 */
#ifndef VP_TARGET_STATE_HISTORY_H
#define VP_TARGET_STATE_HISTORY_H

#include <algorithm>
#include <utility>
#include <vector>

#include "vpTargetEstimationTypes.h"

namespace vpTargetEstimation {
/*!
  Ring buffer of the last capacity() steps. advance() records a new step; at(ago) is the step \e ago steps before
  the latest one. The buffer holds one step more than capacity(), so that the step before the latest one is kept
  while the latest one is predicted from it, even with capacity() 1 (no delayed measurements). Only the constructor
  allocates.
*/
class StateHistory
{
public:
  //! A buffer of \p capacity >= 1 steps, empty. Allocates; the caller swaps it in once everything else succeeded.
  explicit StateHistory(unsigned int capacity = 1) : m_ring(capacity + 1) {}
  void swap(StateHistory &other)
  {
    m_ring.swap(other.m_ring);
    std::swap(m_head, other.m_head);
    std::swap(m_count, other.m_count);
    std::swap(m_step, other.m_step);
  }

  //! Forgets every step.
  void clear();
  /*!
    Records a new step (the oldest one is overwritten once full) with no state, and returns it; the previous latest
    step is at(1) unless this is the first step.
  */
  StepRecord &advance();

  unsigned int capacity() const { return static_cast<unsigned int>(m_ring.size()) - 1; }
  //! Steps recorded, at most capacity().
  unsigned int count() const { return std::min(m_count, capacity()); }
  //! Steps a measurement may be old: count() - 1 (0 when empty).
  unsigned int kept() const { return m_count > 0 ? count() - 1 : 0; }
  //! Absolute index of the latest step (0 = the first advance(), -1 before).
  long long step() const { return m_step; }
  //! The step \p ago steps before the latest one, \p ago < count() (or 1 while predicting the latest step).
  StepRecord &at(unsigned int ago) { return m_ring[index(ago)]; }
  const StepRecord &at(unsigned int ago) const { return m_ring[index(ago)]; }
  //! The latest step if it holds an estimate, else nullptr.
  const StepRecord *current() const { return (m_count > 0 && m_ring[m_head].hasState) ? &m_ring[m_head] : nullptr; }

private:
  unsigned int index(unsigned int ago) const
  {
    const unsigned int n = static_cast<unsigned int>(m_ring.size());
    return (m_head + n - ago) % n;
  }
  std::vector<StepRecord> m_ring; // capacity() + 1 steps
  unsigned int m_head = 0;        // index of the latest step
  unsigned int m_count = 0;       // steps recorded (<= capacity() + 1)
  long long m_step = -1;          // absolute index of the latest step
};
} // namespace vpTargetEstimation

#endif
