#include "vpTargetStateHistory.h"

namespace vpTargetEstimation {
void StateHistory::clear()
{
  for (StepRecord &e : m_ring)
    e = StepRecord();
  m_head = 0;
  m_count = 0;
  m_step = -1;
}

StepRecord &StateHistory::advance()
{
  const unsigned int n = static_cast<unsigned int>(m_ring.size());
  m_head = m_count == 0 ? 0 : (m_head + 1) % n;
  if (m_count < n)
    ++m_count;
  ++m_step;
  StepRecord &e = m_ring[m_head];
  e.hasState = false;
  return e;
}
} // namespace vpTargetEstimation
