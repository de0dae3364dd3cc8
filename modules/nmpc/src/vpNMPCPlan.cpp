/*
 * vpNMPCPlan: the predicted trajectory of one vpNMPCSolver solve, with named accessors.
 * GPL-2.0-or-later.
 */
#include <visp3/nmpc/vpNMPCPlan.h>
#include <visp3/sphere/vpSphereSO3.h>

#include "vpNMPCConversions.h"

namespace {
vpColVector column(const double (&a)[3])
{
  return vpColVector({a[0], a[1], a[2]});
}
} // namespace

const vpNMPCPlan::Stage &vpNMPCPlan::stage(unsigned int k) const
{
  if (m_stages.empty() || k > m_N)
    throw vpException(vpException::dimensionError, "vpNMPCPlan: stage %u of a plan with %u stages", k,
                      m_stages.empty() ? 0u : m_N + 1);
  return m_stages[k];
}

void vpNMPCPlan::clear()
{
  m_N = 0;
  m_stages.clear();
  m_input.clear();
}

vpColVector vpNMPCPlan::velocity(unsigned int k) const
{
  return column(stage(k).v);
}

vpQuaternionVector vpNMPCPlan::attitude(unsigned int k) const
{
  const double *q = stage(k).q;
  return vpQuaternionVector(q[0], q[1], q[2], q[3]);
}

vpRotationMatrix vpNMPCPlan::rotation(unsigned int k) const
{
  const Stage &s = stage(k);
  vpRotationMatrix R;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      R[i][j] = s.R[3 * i + j];
  return R;
}

double vpNMPCPlan::tilt(unsigned int k) const
{
  return stage(k).tilt;
}

vpColVector vpNMPCPlan::relativePosition(unsigned int k) const
{
  return column(stage(k).p);
}

vpColVector vpNMPCPlan::bearing(unsigned int k) const
{
  return column(stage(k).n);
}

double vpNMPCPlan::range(unsigned int k) const
{
  return stage(k).r;
}

vpFeatureSphereSO3 vpNMPCPlan::feature(unsigned int k) const
{
  const Stage &s = stage(k);
  vpFeatureSphereSO3 f;
  f.buildFrom(vpSphereSO3(vpQuaternionVector(s.feature[0], s.feature[1], s.feature[2], s.feature[3])), s.r);
  return f;
}

vpColVector vpNMPCPlan::input(unsigned int k) const
{
  if (k >= m_N)
    throw vpException(vpException::dimensionError, "vpNMPCPlan: input %u of a plan with %u inputs", k, m_N);
  const double *u = m_input.data() + 4 * static_cast<size_t>(k);
  return vpColVector({u[0], u[1], u[2], u[3]});
}

vpMatrix vpNMPCPlan::getStates() const
{
  const unsigned int n = static_cast<unsigned int>(m_stages.size());
  vpMatrix X(n, 12);
  for (unsigned int k = 0; k < n; ++k) {
    const Stage &s = m_stages[k];
    for (unsigned int j = 0; j < 3; ++j)
      X[k][j] = s.v[j];
    for (unsigned int j = 0; j < 4; ++j) {
      X[k][3 + j] = s.q[j];
      X[k][7 + j] = s.feature[j];
    }
    X[k][11] = s.r;
  }
  return X;
}

vpMatrix vpNMPCPlan::getRelativePositions() const
{
  const unsigned int n = static_cast<unsigned int>(m_stages.size());
  vpMatrix X(n, 3);
  for (unsigned int k = 0; k < n; ++k)
    for (unsigned int j = 0; j < 3; ++j)
      X[k][j] = m_stages[k].p[j];
  return X;
}

vpMatrix vpNMPCPlan::getInputs() const
{
  return vpNMPCInternal::toVpMatrix(m_input.data(), m_N, 4);
}
