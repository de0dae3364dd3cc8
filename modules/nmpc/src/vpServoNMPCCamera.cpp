#include <visp3/nmpc/vpServoNMPCCamera.h>
#include <visp3/vs/vpServoException.h>

#include "vpNMPCCameraOcp.h"
#include "vpNMPCCeresOptions.h"
#include "vpNMPCConversions.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

using namespace vpNMPCCameraInternal;

namespace {
[[noreturn]] void fail(const char *what)
{
  throw vpServoException(vpServoException::servoError, "vpServoNMPCCamera: %s", what);
}

//! Bearing (unit) and range of a feature, validated.
void readFeature(const vpFeatureSphereSO3 &f, const char *which, Vec3 &n, double &r)
{
  const vpColVector b = f.getBearing();
  if (b.size() != 3)
    fail("a feature has no bearing");
  n = Vec3(b[0], b[1], b[2]);
  const double nn = n.norm();
  if (!std::isfinite(nn) || nn < 1e-9)
    throw vpServoException(vpServoException::servoError, "vpServoNMPCCamera: the %s feature has an invalid bearing",
                           which);
  n /= nn;
  r = f.getRange();
  if (!std::isfinite(r) || r < 1e-6 || r > 1e6)
    throw vpServoException(vpServoException::servoError,
                           "vpServoNMPCCamera: the %s feature's range %g is outside [1e-6, 1e6] m", which, r);
}
} // namespace

struct vpServoNMPCCamera::Impl
{
  vpServoNMPCCameraConfig cfg;
  std::vector<std::pair<vpFeatureSphereSO3 *, vpFeatureSphereSO3 *>> features;
  CameraOcpSolver solver;
  bool dirty = true;    // the problem must be rebuilt from cfg / the feature count
  bool hasPlan = false; // the solver's controls hold the last plan
  Vec6 lastTwist = Vec6::Zero();
  std::vector<double> backup;  // the shifted previous plan (fallback), preallocated
  std::vector<PointRef> input; // scratch: the input of the current call while it is validated
  std::vector<PointRef> refs;  // validated input of the last call
  vpServoNMPCSummary summary;

  void rebuildProblem()
  {
    CameraProblem s;
    s.N = static_cast<int>(cfg.horizon);
    s.dt = cfg.dt;
    s.sTangent = std::sqrt(2 * cfg.weightTangent);
    s.sRange = std::sqrt(2 * cfg.weightRange);
    s.terminal = std::sqrt(cfg.terminalWeight);
    s.sImage = std::sqrt(2 * cfg.weightImageBound);
    s.sDist = std::sqrt(2 * cfg.weightDistance);
    for (int j = 0; j < 3; ++j) {
      s.sEffort[j] = std::sqrt(2 * cfg.weightTranslation);
      s.sEffort[j + 3] = std::sqrt(2 * cfg.weightRotation);
      s.sChange[j] = std::sqrt(2 * cfg.weightTranslationChange);
      s.sChange[j + 3] = std::sqrt(2 * cfg.weightRotationChange);
    }
    const double px = cfg.cam.get_px(), py = cfg.cam.get_py(), u0 = cfg.cam.get_u0(), v0 = cfg.cam.get_v0();
    s.xMin = (cfg.boundUMin - u0) / px;
    s.xMax = (cfg.boundUMax - u0) / px;
    s.yMin = (cfg.boundVMin - v0) / py;
    s.yMax = (cfg.boundVMax - v0) / py;
    s.epsImage = cfg.imageBoundSmoothing;
    s.rMin = cfg.distanceMin;
    s.epsDist = cfg.distanceSmoothing;
    s.points.assign(features.size(), PointRef());
    for (int j = 0; j < 6; ++j)
      s.xiMax[j] = cfg.twistMax[static_cast<unsigned int>(j)];
    const bool newShape = solver.problem().N != s.N || solver.problem().M() != s.M() || !hasPlan;
    CameraSolverOptions o;
    o.maxIterations = static_cast<int>(cfg.maxIterations);
    o.maxTime = cfg.maxSolveTime;
    solver.setup(s, o);
    if (newShape) {
      solver.resetPlan();
      hasPlan = false;
    }
    backup.assign(solver.controls().size(), 0.0);
    dirty = false;
  }
};

vpServoNMPCCamera::vpServoNMPCCamera() : vpServoNMPCCamera(vpServoNMPCCameraConfig()) {}

vpServoNMPCCamera::vpServoNMPCCamera(const vpServoNMPCCameraConfig &cfg) : m_impl(std::make_unique<Impl>())
{
  cfg.validate();
  m_impl->cfg = cfg;
}

vpServoNMPCCamera::~vpServoNMPCCamera() = default;
vpServoNMPCCamera::vpServoNMPCCamera(vpServoNMPCCamera &&) noexcept = default;
vpServoNMPCCamera &vpServoNMPCCamera::operator=(vpServoNMPCCamera &&) noexcept = default;

void vpServoNMPCCamera::setConfig(const vpServoNMPCCameraConfig &cfg)
{
  cfg.validate();
  if (cfg.horizon != m_impl->cfg.horizon)
    m_impl->hasPlan = false;
  m_impl->cfg = cfg;
  m_impl->dirty = true;
}

const vpServoNMPCCameraConfig &vpServoNMPCCamera::getConfig() const
{
  return m_impl->cfg;
}

void vpServoNMPCCamera::addFeature(vpFeatureSphereSO3 &s, vpFeatureSphereSO3 &s_star)
{
  if (m_impl->features.size() >= 1000)
    fail("at most 1000 features");
  m_impl->features.emplace_back(&s, &s_star);
  m_impl->hasPlan = false;
  m_impl->dirty = true;
}

unsigned int vpServoNMPCCamera::getNumberOfFeatures() const
{
  return static_cast<unsigned int>(m_impl->features.size());
}

void vpServoNMPCCamera::clearFeatures()
{
  m_impl->features.clear();
  m_impl->hasPlan = false;
  m_impl->dirty = true;
}

void vpServoNMPCCamera::setCameraParameters(const vpCameraParameters &cam)
{
  vpServoNMPCCameraConfig c = m_impl->cfg;
  c.cam = cam;
  setConfig(c);
}

void vpServoNMPCCamera::setImageBound(double uMin, double uMax, double vMin, double vMax)
{
  vpServoNMPCCameraConfig c = m_impl->cfg;
  c.boundUMin = uMin;
  c.boundUMax = uMax;
  c.boundVMin = vMin;
  c.boundVMax = vMax;
  setConfig(c);
}

void vpServoNMPCCamera::setVelocityLimits(double vMax, double wMax)
{
  vpServoNMPCCameraConfig c = m_impl->cfg;
  c.twistMax = vpColVector({vMax, vMax, vMax, wMax, wMax, wMax});
  setConfig(c);
}

void vpServoNMPCCamera::setVelocityLimits(const vpColVector &v_max)
{
  vpServoNMPCCameraConfig c = m_impl->cfg;
  c.twistMax = v_max;
  setConfig(c);
}

void vpServoNMPCCamera::setHorizon(unsigned int N, double dt)
{
  vpServoNMPCCameraConfig c = m_impl->cfg;
  c.horizon = N;
  c.dt = dt;
  setConfig(c);
}

vpColVector vpServoNMPCCamera::computeControlLaw()
{
  const auto t0 = std::chrono::steady_clock::now();
  Impl &m = *m_impl;
  if (m.features.empty())
    fail("computeControlLaw(): no feature (addFeature())");
  // Validate every input before anything changes.
  m.input.resize(m.features.size());
  for (size_t i = 0; i < m.features.size(); ++i) {
    Vec3 n, nStar;
    double r, rStar;
    readFeature(*m.features[i].first, "current", n, r);
    readFeature(*m.features[i].second, "desired", nStar, rStar);
    PointRef &ref = m.input[i];
    ref.p0 = r * n;
    ref.nStar = nStar;
    ref.rStar = rStar;
    const vpMatrix Nq = m.features[i].second->getSphereElement().tangentBasis();
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = 0; b < 2; ++b)
        ref.NStar(a, b) = Nq[a][b];
    ref.fallback = ref.NStar.col(0);
  }
  if (m.dirty)
    m.rebuildProblem();
  m.refs.resize(m.input.size());
  std::copy(m.input.begin(), m.input.end(), m.refs.begin());
  CameraProblem &s = m.solver.problem();
  std::copy(m.refs.begin(), m.refs.end(), s.points.begin());
  s.xiPrev = m.lastTwist;

  std::vector<double> &U = m.solver.controls();
  if (m.hasPlan)
    m.solver.shiftPlan();
  else
    std::fill(U.begin(), U.end(), 0.0);
  std::copy(U.begin(), U.end(), m.backup.begin());

  const CameraSolveReport rep = m.solver.solve();
  vpServoNMPCSummary &sum = m.summary;
  sum = vpServoNMPCSummary();
  bool finite = true;
  for (size_t j = 0; j < U.size(); ++j) {
    finite = finite && std::isfinite(U[j]);
    if (finite)
      U[j] = std::clamp(U[j], -s.xiMax[static_cast<int>(j % 6)], s.xiMax[static_cast<int>(j % 6)]);
  }
  if (rep.usable && finite) {
    sum.status = rep.converged ? vpServoNMPCSummary::STATUS_CONVERGED : vpServoNMPCSummary::STATUS_ITERATION_LIMIT;
    sum.message = rep.message;
  } else {
    std::copy(m.backup.begin(), m.backup.end(), U.begin());
    bool ok = true;
    for (double v : U)
      ok = ok && std::isfinite(v);
    if (!ok)
      std::fill(U.begin(), U.end(), 0.0);
    sum.status = vpServoNMPCSummary::STATUS_FALLBACK;
    sum.message = std::string("solver failed (") + rep.termination + "): " + rep.message +
                  (ok ? "; the shifted previous plan is used" : "; zero twist");
  }
  vpNMPCInternal::copyReportStatistics(rep, sum);
  double termCost[kTermSlots];
  const double c = m.solver.cost(U, termCost);
  sum.finalCost = std::isfinite(c) ? c : rep.finalCost;
  const auto names = termNames();
  vpNMPCInternal::copyTermCosts(
      sum, kTermSlots, [&](int t) { return names[static_cast<size_t>(t)]; }, termCost);

  m.hasPlan = true;
  const vpColVector v = vpNMPCInternal::toVp(Eigen::Map<const Vec6>(U.data()));
  m.lastTwist = Eigen::Map<const Vec6>(U.data());
  sum.solveTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return v;
}

vpColVector vpServoNMPCCamera::getError() const
{
  if (m_impl->features.empty())
    fail("getError(): no feature (addFeature())");
  vpColVector e(3 * static_cast<unsigned int>(m_impl->features.size()));
  for (size_t i = 0; i < m_impl->features.size(); ++i) {
    const vpColVector ei = m_impl->features[i].first->error(*m_impl->features[i].second);
    for (unsigned int j = 0; j < 3; ++j)
      e[3 * static_cast<unsigned int>(i) + j] = ei[j];
  }
  return e;
}

vpMatrix vpServoNMPCCamera::getPredictedTwists() const
{
  const unsigned int N = m_impl->cfg.horizon;
  vpMatrix V(N, 6, 0.0);
  const std::vector<double> &U = m_impl->solver.controls();
  if (!m_impl->hasPlan || U.size() != 6 * N)
    return V;
  for (unsigned int k = 0; k < N; ++k)
    for (unsigned int j = 0; j < 6; ++j)
      V[k][j] = U[6 * k + j];
  return V;
}

vpMatrix vpServoNMPCCamera::getPredictedImagePoints() const
{
  const Impl &m = *m_impl;
  const unsigned int N = m.cfg.horizon, M = static_cast<unsigned int>(m.refs.size());
  vpMatrix X(N + 1, 2 * M, std::numeric_limits<double>::quiet_NaN());
  if (!m.hasPlan)
    return X;
  std::vector<Pose> T;
  m.solver.rollout(m.solver.controls(), T);
  for (unsigned int k = 0; k <= N; ++k)
    for (unsigned int i = 0; i < M; ++i) {
      const Vec3 p = T[k].apply(m.refs[i].p0);
      if (p.z() > 1e-9) {
        X[k][2 * i] = p.x() / p.z();
        X[k][2 * i + 1] = p.y() / p.z();
      }
    }
  return X;
}

const vpServoNMPCSummary &vpServoNMPCCamera::getLastSolveSummary() const
{
  return m_impl->summary;
}

void vpServoNMPCCamera::reset()
{
  m_impl->hasPlan = false;
  m_impl->lastTwist.setZero();
  m_impl->summary = vpServoNMPCSummary();
}
