/*
 * vpNMPCSolver: the optimal control problem of the model predictive spherical IBVS (Ceres), and vpNMPCPlan.
 * GPL-2.0-or-later.
 */
#include <visp3/nmpc/vpNMPCSolver.h>
#include <visp3/sphere/vpSphereSO3.h>
#include <visp3/vs/vpServoException.h>

#include "vpNMPCOcp.h"

#include <algorithm>
#include <array>
#include <cmath>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

using namespace vpNMPCInternal;

namespace {
[[noreturn]] void fail(const char *what)
{
  throw vpServoException(vpServoException::servoError, "vpNMPCSolver: %s", what);
}

// Physical plausibility limits of the inputs: beyond them the rollout can overflow (a finite command with a
// non-finite predicted trajectory), so they are rejected like non-finite values.
constexpr double kMaxSpeed = 1e3;  // m/s, velocities (vehicle, target)
constexpr double kMaxLength = 1e6; // m, ranges and reference positions
constexpr double kMinRange = 1e-6; // m

Vec3 toVec3(const vpColVector &v, const char *name, double maxNorm = kMaxLength)
{
  if (v.size() != 3)
    throw vpServoException(vpServoException::servoError, "vpNMPCSolver: %s must have 3 elements", name);
  const Vec3 e(v[0], v[1], v[2]);
  if (!e.allFinite())
    throw vpServoException(vpServoException::servoError, "vpNMPCSolver: %s must be finite", name);
  if (e.norm() > maxNorm)
    throw vpServoException(vpServoException::servoError, "vpNMPCSolver: |%s| must not exceed %g", name, maxNorm);
  return e;
}

Eigen::Quaterniond toQuat(const vpQuaternionVector &q, const char *name)
{
  const Eigen::Quaterniond e(q.w(), q.x(), q.y(), q.z());
  if (!e.coeffs().allFinite())
    throw vpServoException(vpServoException::servoError, "vpNMPCSolver: %s must be finite", name);
  if (std::abs(e.norm() - 1.0) > 1e-3)
    throw vpServoException(vpServoException::servoError, "vpNMPCSolver: %s must be a unit quaternion (|q| = %g)", name,
                           e.norm());
  return e.normalized();
}

vpColVector toVp(const Vec3 &v)
{
  return vpColVector({v.x(), v.y(), v.z()});
}

double tiltOf(const Mat3 &R)
{
  return std::atan2(std::hypot(R(0, 2), R(1, 2)), R(2, 2));
}
} // namespace

// ---------------------------------------------------------------------------------------------------------------
// vpNMPCPlan

const double *vpNMPCPlan::stage(unsigned int k) const
{
  if (m_stage.empty() || k > m_N)
    throw vpException(vpException::dimensionError, "vpNMPCPlan: stage %u of a plan with %u stages", k,
                      m_stage.empty() ? 0u : m_N + 1);
  return m_stage.data() + static_cast<size_t>(k) * kStride;
}

vpColVector vpNMPCPlan::velocity(unsigned int k) const
{
  const double *s = stage(k) + kV;
  return vpColVector({s[0], s[1], s[2]});
}

vpQuaternionVector vpNMPCPlan::attitude(unsigned int k) const
{
  const double *s = stage(k) + kQ;
  return vpQuaternionVector(s[0], s[1], s[2], s[3]);
}

vpRotationMatrix vpNMPCPlan::rotation(unsigned int k) const
{
  const double *s = stage(k) + kRot;
  vpRotationMatrix R;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      R[i][j] = s[3 * i + j];
  return R;
}

double vpNMPCPlan::tilt(unsigned int k) const
{
  return stage(k)[kTilt];
}

vpColVector vpNMPCPlan::relativePosition(unsigned int k) const
{
  const double *s = stage(k) + kP;
  return vpColVector({s[0], s[1], s[2]});
}

vpColVector vpNMPCPlan::bearing(unsigned int k) const
{
  const double *s = stage(k) + kN;
  return vpColVector({s[0], s[1], s[2]});
}

double vpNMPCPlan::range(unsigned int k) const
{
  return stage(k)[kR];
}

vpFeatureSphereSO3 vpNMPCPlan::feature(unsigned int k) const
{
  const double *s = stage(k);
  vpFeatureSphereSO3 f;
  f.buildFrom(vpSphereSO3(vpQuaternionVector(s[kF], s[kF + 1], s[kF + 2], s[kF + 3])), s[kR]);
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
  const unsigned int n = m_stage.empty() ? 0 : m_N + 1;
  vpMatrix X(n, 12);
  for (unsigned int k = 0; k < n; ++k) {
    const double *s = m_stage.data() + static_cast<size_t>(k) * kStride;
    for (unsigned int j = 0; j < 12; ++j)
      X[k][j] = s[j];
  }
  return X;
}

vpMatrix vpNMPCPlan::getRelativePositions() const
{
  const unsigned int n = m_stage.empty() ? 0 : m_N + 1;
  vpMatrix X(n, 3);
  for (unsigned int k = 0; k < n; ++k)
    for (unsigned int j = 0; j < 3; ++j)
      X[k][j] = m_stage[static_cast<size_t>(k) * kStride + kP + j];
  return X;
}

vpMatrix vpNMPCPlan::getInputs() const
{
  vpMatrix M(m_N, 4);
  for (unsigned int k = 0; k < m_N; ++k)
    for (unsigned int j = 0; j < 4; ++j)
      M[k][j] = m_input[4 * static_cast<size_t>(k) + j];
  return M;
}

// ---------------------------------------------------------------------------------------------------------------
// vpNMPCSolver

struct vpNMPCSolver::Impl
{
  vpServoNMPCConfig cfg;
  OcpSolver solver;
  Vec4 uMin, uMax;
  Vec3 vT = Vec3::Zero();
  Vec3 disturbance = Vec3::Zero(); // external acceleration of the vehicle, world axes (setDisturbanceAcceleration())
  std::vector<Vec3> targetStep, targetVel; // per-stage target prediction (empty: constant vT)
  std::vector<Vec3> pRefHorizon;           // empty: constant reference
  bool planValid = false;
  bool stateValid = false;
  State x0; // the current state
  // Actuation lag (vpServoNMPCConfig::actuationDelay): the solve starts from xStart, x0 predicted actuationDelay
  // ahead with the command in force (lastCommand) and the target's displacement over that time (delayStep).
  State xStart;
  Vec4 lastCommand = Vec4(9.81, 0, 0, 0);
  bool lastCommandValid = false;
  Vec3 delayStep = Vec3::Zero();
  Eigen::Quaterniond feat0{1, 0, 0, 0}; // SO(3) feature representation of the current state
  std::vector<State> predicted;
  std::vector<double> warm; // warm start kept for a failed solve
  vpNMPCPlan plan;
  vpServoNMPCSummary summary;

  explicit Impl(const vpServoNMPCConfig &c) { apply(c); }

  // Translate the public configuration into the internal settings (the caller validated it).
  void apply(const vpServoNMPCConfig &c)
  {
    const bool newN = c.horizon != cfg.horizon || !planValid;
    cfg = c;
    OcpSettings s;
    s.N = static_cast<int>(c.horizon);
    s.model.dt = c.dt;
    s.model.vT = vT;
    setDisturbance(s);
    if (targetVel.size() != c.horizon + 1) {
      // A prediction of another horizon length does not apply: hold its current velocity constant.
      if (!targetVel.empty())
        vT = targetVel.front();
      s.model.vT = vT;
      targetStep.clear();
      targetVel.clear();
    }
    if (targetVel.empty())
      delayStep = c.actuationDelay * vT;
    s.targetStep = targetStep;
    s.targetVel = targetVel;
    s.model.p_BC = Vec3(c.p_BC[0], c.p_BC[1], c.p_BC[2]);
    s.model.drag = Vec3(c.drag[0], c.drag[1], c.drag[2]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        s.model.R_BC(i, j) = c.R_BC[static_cast<unsigned>(i)][static_cast<unsigned>(j)];
    for (int i = 0; i < 3; ++i) {
      s.sPos[i] = std::sqrt(c.weightPosition[static_cast<unsigned>(i)]);
      s.sVel[i] = std::sqrt(c.weightVelocity[static_cast<unsigned>(i)]);
      s.sRate[i] = std::sqrt(c.weightRates[static_cast<unsigned>(i)]);
    }
    s.sTilt = std::sqrt(c.weightTilt);
    s.sPerc = std::sqrt(c.weightPerception);
    s.sThrust = std::sqrt(c.weightThrust);
    s.sVis = std::sqrt(c.weightVisibility);
    s.sTtc = std::sqrt(c.weightTtc);
    s.sDist = std::sqrt(c.weightDistance);
    s.terminal = std::sqrt(c.terminalWeight);
    s.sTiltLimit = std::sqrt(c.weightTiltLimit);
    s.tiltMax = c.tiltMax;
    s.structuredSolve = c.solver == vpServoNMPCConfig::SOLVER_STRUCTURED;
    s.constraint = c.constraint == vpServoNMPCConfig::CONSTRAINT_TTC        ? Constraint::Ttc
                   : c.constraint == vpServoNMPCConfig::CONSTRAINT_DISTANCE ? Constraint::Distance
                                                                            : Constraint::None;
    s.visibility = c.visibility == vpServoNMPCConfig::VISIBILITY_ACTUAL    ? Visibility::Actual
                   : c.visibility == vpServoNMPCConfig::VISIBILITY_VIRTUAL ? Visibility::Virtual
                                                                           : Visibility::Off;
    s.xMin = (c.boundUMin - c.cam.get_u0()) / c.cam.get_px();
    s.xMax = (c.boundUMax - c.cam.get_u0()) / c.cam.get_px();
    s.yMin = (c.boundVMin - c.cam.get_v0()) / c.cam.get_py();
    s.yMax = (c.boundVMax - c.cam.get_v0()) / c.cam.get_py();
    s.tcMin = c.tcMin;
    s.rMin = c.distanceMin;
    if (pRefHorizon.size() != c.horizon)
      pRefHorizon.clear();
    s.pRef.assign(c.horizon,
                  Vec3(c.desiredRelativePosition[0], c.desiredRelativePosition[1], c.desiredRelativePosition[2]));
    if (!pRefHorizon.empty())
      s.pRef = pRefHorizon;
    uMin = Vec4(c.thrustMin, -c.rateXYMax, -c.rateXYMax, -c.rateZMax);
    uMax = Vec4(c.thrustMax, c.rateXYMax, c.rateXYMax, c.rateZMax);
    updateFeedForward(s);
    solver.setup(s, uMin, uMax, static_cast<int>(c.maxIterations), c.maxSolveTime);
    if (newN) {
      planValid = false;
      resetPlan();
    }
  }

  // A constant external acceleration enters the model exactly as a change of gravity (both are world-frame
  // accelerations added to the thrust and the drag); the hover thrust and the thrust references follow.
  void setDisturbance(OcpSettings &s) const
  {
    s.model.g = Vec3(0, 0, -9.81) + disturbance;
    s.cHover = (-s.model.g).norm();
  }

  void applyDisturbance()
  {
    OcpSettings &s = solver.settings();
    setDisturbance(s);
    updateFeedForward(s);
  }

  // Per-stage target motion (both empty: the constant vT) into the solver settings.
  void setTargetMotion(std::vector<Vec3> steps, std::vector<Vec3> vel)
  {
    targetStep = std::move(steps);
    targetVel = std::move(vel);
    OcpSettings &s = solver.settings();
    s.model.vT = vT;
    s.targetStep = targetStep;
    s.targetVel = targetVel;
    updateFeedForward(s);
  }

  // Tilt and thrust references of each stage from the predicted target acceleration (see
  // vpServoNMPCConfig::followTargetAcceleration).
  void updateFeedForward(OcpSettings &s) const
  {
    s.tiltRefT.clear();
    s.thrustRef.clear();
    if (!cfg.followTargetAcceleration || targetVel.size() != cfg.horizon + 1)
      return;
    const int N = static_cast<int>(cfg.horizon);
    const double maxTilt = 0.5 * cfg.tiltMax;
    auto force = [&](int j) { // specific force matching the target's acceleration over step j -> j+1
      Vec3 f = (targetVel[static_cast<size_t>(j + 1)] - targetVel[static_cast<size_t>(j)]) / cfg.dt - s.model.g;
      f.z() = std::max(f.z(), 1e-3);
      const double h = std::hypot(f.x(), f.y()), hMax = f.z() * std::tan(maxTilt);
      if (h > hMax) {
        f.x() *= hMax / h;
        f.y() *= hMax / h;
      }
      return f;
    };
    s.tiltRefT.resize(static_cast<size_t>(N));
    s.thrustRef.resize(static_cast<size_t>(N));
    for (int k = 1; k <= N; ++k) {
      // The attitude of stage k acts over step k -> k+1 (the last stage repeats the last step); the input of stage k
      // is the control of step k-1 -> k.
      const Vec3 f = force(std::min(k, N - 1));
      s.tiltRefT[static_cast<size_t>(k - 1)] =
          Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), f).toRotationMatrix().transpose();
      s.thrustRef[static_cast<size_t>(k - 1)] = std::min(std::max(force(k - 1).norm(), uMin[0]), uMax[0]);
    }
  }

  Vec4 hoverInput() const
  {
    Vec4 u(9.81, 0, 0, 0);
    return u.cwiseMax(uMin).cwiseMin(uMax);
  }

  void resetPlan() { solver.setControls(hoverInput()); }

  void clampPlan()
  {
    std::vector<double> &U = solver.controls();
    for (size_t k = 0; k < U.size() / 4; ++k) {
      Eigen::Map<Vec4> u(U.data() + 4 * k);
      for (int i = 0; i < 4; ++i)
        if (!std::isfinite(u[i]))
          u[i] = hoverInput()[i];
      u = u.cwiseMax(uMin).cwiseMin(uMax);
    }
  }

  // xStart from x0: the state when the next command starts to act.
  void updateStart()
  {
    xStart = x0;
    if (cfg.actuationDelay > 0 && lastCommandValid) {
      ModelParams p = solver.settings().model;
      p.dt = cfg.actuationDelay;
      step(p, x0, lastCommand, delayStep, xStart);
    }
  }

  // The plan from the rollout of the current controls from xStart.
  void updatePlan()
  {
    solver.rollout(xStart, solver.controls(), predicted);
    const unsigned int n = static_cast<unsigned int>(predicted.size());
    plan.m_N = n > 0 ? n - 1 : 0;
    plan.m_stage.resize(static_cast<size_t>(n) * vpNMPCPlan::kStride);
    Eigen::Quaterniond f = feat0;
    Vec3 nPrev = Vec3::Zero(), nk;
    for (unsigned int k = 0; k < n; ++k) {
      const State &x = predicted[k];
      double r;
      featureOf(solver.settings().model, x, nk, r);
      // Minimal rotation taking the previous bearing to the new one, applied on the left (q [+] a form).
      if (k > 0)
        f = (Eigen::Quaterniond::FromTwoVectors(nPrev, nk) * f).normalized();
      nPrev = nk;
      const Eigen::Quaterniond q(x.R);
      double *s = plan.m_stage.data() + static_cast<size_t>(k) * vpNMPCPlan::kStride;
      const double head[12] = {x.v.x(), x.v.y(), x.v.z(), q.x(), q.y(), q.z(), q.w(), f.x(), f.y(), f.z(), f.w(), r};
      std::copy(head, head + 12, s);
      for (int i = 0; i < 3; ++i) {
        s[vpNMPCPlan::kP + i] = x.rho[i];
        s[vpNMPCPlan::kN + i] = nk[i];
        for (int j = 0; j < 3; ++j)
          s[vpNMPCPlan::kRot + 3 * i + j] = x.R(i, j);
      }
      s[vpNMPCPlan::kTilt] = tiltOf(x.R);
    }
    const std::vector<double> &U = solver.controls();
    plan.m_input.assign(U.begin(), U.begin() + 4 * static_cast<std::ptrdiff_t>(plan.m_N));
  }

  // The cost of each active term in the current plan, by name, into the summary.
  void reportTermCosts()
  {
    static_assert(kTermSlots <= static_cast<int>(vpServoNMPCSummary::MAX_TERMS), "vpServoNMPCSummary::MAX_TERMS");
    std::array<double, kTermSlots> cost;
    solver.termCosts(xStart, solver.controls(), cost.data());
    const std::array<TermSlot, kTermSlots> slots = termSlots(solver.settings());
    summary.nbTerms = 0;
    for (size_t i = 0; i < slots.size(); ++i)
      if (slots[i].name != nullptr) {
        summary.terms[summary.nbTerms].name = slots[i].name;
        summary.terms[summary.nbTerms].cost = cost[i];
        ++summary.nbTerms;
      }
  }

  // Solve from x0 with the (shifted) warm start; keeps the warm start on failure.
  void solveNow()
  {
    if (planValid)
      solver.shiftPlan();
    summary = vpServoNMPCSummary();
    clampPlan();
    warm = solver.controls();
    updateStart();
    const SolveReport rep = solver.solve(xStart);
    summary.iterations = rep.iterations;
    summary.initialCost = rep.initialCost;
    summary.finalCost = rep.finalCost;
    summary.ceresTime = rep.totalTime;
    summary.preprocessorTime = rep.preprocessorTime;
    summary.jacobianTime = rep.jacobianTime;
    summary.residualTime = rep.residualTime;
    summary.linearSolverTime = rep.linearSolverTime;
    summary.termination = rep.termination;
    summary.message = rep.message;
    summary.ceresFallback = rep.ceresFallback;
    if (rep.ceresFallback)
      summary.message =
          "stage-wise step failed (" + rep.stagewiseMessage + "): ceres::Solve() result (" + rep.message + ")";
    bool finite = true;
    for (double v : solver.controls())
      finite = finite && std::isfinite(v);
    if (!rep.usable || !finite) {
      solver.setControls(warm);
      summary.status = vpServoNMPCSummary::STATUS_FALLBACK;
      summary.message = "solver failed (" + rep.termination + ": " + rep.message + "), shifted previous plan used";
    } else {
      summary.status = rep.termination == "CONVERGENCE" ? vpServoNMPCSummary::STATUS_CONVERGED
                                                        : vpServoNMPCSummary::STATUS_ITERATION_LIMIT;
    }
    clampPlan();
    planValid = true;
    updatePlan();
    reportTermCosts();
  }
};

vpNMPCSolver::vpNMPCSolver() : vpNMPCSolver(vpServoNMPCConfig()) {}

vpNMPCSolver::vpNMPCSolver(const vpServoNMPCConfig &cfg)
{
  cfg.validate();
  m_impl = std::make_unique<Impl>(cfg);
}

vpNMPCSolver::~vpNMPCSolver() = default;
vpNMPCSolver::vpNMPCSolver(vpNMPCSolver &&) noexcept = default;
vpNMPCSolver &vpNMPCSolver::operator=(vpNMPCSolver &&) noexcept = default;

void vpNMPCSolver::tuneProcessForRealTime()
{
  // Eigen products in this library must not spawn OpenMP threads (ViSP's flags enable -fopenmp): the problem is far
  // too small, and the solver is specified single threaded.
  Eigen::setNbThreads(1);
#if defined(__GLIBC__)
  // Every Ceres Solve() allocates its Jacobian and linear-solver buffers (> 128 KB from N = 20 on); with glibc's
  // defaults these come from fresh mmap/sbrk pages and are returned to the OS on free, so each control step paid the
  // page faults again. Keep freed memory in the process instead.
  mallopt(M_MMAP_THRESHOLD, 64 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TOP_PAD, 16 * 1024 * 1024);
#endif
}

void vpNMPCSolver::setConfig(const vpServoNMPCConfig &cfg)
{
  cfg.validate();
  m_impl->apply(cfg);
  if (!m_impl->planValid)
    m_impl->plan.clear();
}

const vpServoNMPCConfig &vpNMPCSolver::getConfig() const
{
  return m_impl->cfg;
}

void vpNMPCSolver::setDesiredRelativePosition(const vpColVector &p_star)
{
  toVec3(p_star, "p_star");
  vpServoNMPCConfig c = m_impl->cfg;
  c.desiredRelativePosition = p_star;
  c.validate();
  m_impl->pRefHorizon.clear();
  m_impl->apply(c);
}

void vpNMPCSolver::setDesiredRelativePositionHorizon(const vpMatrix &P_star)
{
  if (P_star.getRows() != m_impl->cfg.horizon || P_star.getCols() != 3)
    fail("the reference horizon must be an N x 3 matrix");
  std::vector<Vec3> ref(P_star.getRows());
  for (unsigned int k = 0; k < P_star.getRows(); ++k) {
    ref[k] = Vec3(P_star[k][0], P_star[k][1], P_star[k][2]);
    if (!ref[k].allFinite() || ref[k].norm() > kMaxLength)
      fail("the reference horizon must be finite (and below 1e6 m)");
  }
  m_impl->pRefHorizon = ref;
  m_impl->solver.settings().pRef = ref;
}

void vpNMPCSolver::setTargetVelocity(const vpColVector &v_T_W)
{
  m_impl->vT = toVec3(v_T_W, "v_T_W", kMaxSpeed);
  m_impl->delayStep = m_impl->cfg.actuationDelay * m_impl->vT;
  m_impl->setTargetMotion({}, {});
}

void vpNMPCSolver::setTargetPrediction(const vpMatrix &D_T)
{
  const unsigned int N = m_impl->cfg.horizon;
  if (D_T.getRows() != N + 1 || D_T.getCols() != 6)
    fail("the target prediction must be an (N+1) x 6 matrix [d_k, v_T,k]");
  std::vector<Vec3> d(N + 1), v(N + 1);
  for (unsigned int k = 0; k <= N; ++k) {
    d[k] = Vec3(D_T[k][0], D_T[k][1], D_T[k][2]);
    v[k] = Vec3(D_T[k][3], D_T[k][4], D_T[k][5]);
    if (!d[k].allFinite() || !v[k].allFinite())
      fail("the target prediction must be finite");
    if (d[k].norm() > kMaxLength || v[k].norm() > kMaxSpeed)
      fail("the target prediction must stay below 1e6 m and 1e3 m/s");
  }
  // Re-timed by the actuation lag: stage k of the plan is at t + tau + k dt (linear interpolation between the given
  // stages, the last interval extended beyond stage N).
  const double a = m_impl->cfg.actuationDelay / m_impl->cfg.dt;
  auto at = [N](const std::vector<Vec3> &y, double x) {
    const unsigned int k = std::min(static_cast<unsigned int>(x), N - 1);
    return Vec3(y[k] + (x - k) * (y[k + 1] - y[k]));
  };
  std::vector<Vec3> pos(N + 1), vel(N + 1);
  for (unsigned int k = 0; k <= N; ++k) {
    pos[k] = a > 0 ? at(d, k + a) : d[k];
    vel[k] = a > 0 ? at(v, k + a) : v[k];
  }
  std::vector<Vec3> steps(N);
  for (unsigned int k = 0; k < N; ++k)
    steps[k] = pos[k + 1] - pos[k];
  m_impl->delayStep = pos[0] - d[0];
  m_impl->vT = v[0];
  m_impl->setTargetMotion(steps, vel);
}

void vpNMPCSolver::resetTargetVelocity()
{
  m_impl->vT.setZero();
  m_impl->delayStep.setZero();
  m_impl->setTargetMotion({}, {});
}

vpColVector vpNMPCSolver::getTargetDisplacement() const
{
  return toVp(m_impl->solver.settings().targetStepAt(0));
}

void vpNMPCSolver::setState(const vpColVector &n_C, double r, const vpColVector &v_W, const vpQuaternionVector &q_WB)
{
  // Validate everything before touching the solver state.
  const Vec3 n = toVec3(n_C, "bearing");
  if (n.norm() < 1e-9)
    fail("the bearing must not be zero");
  if (!std::isfinite(r) || r < kMinRange || r > kMaxLength)
    fail("the range must be finite and within [1e-6, 1e6] m");
  const Vec3 v = toVec3(v_W, "v_W", kMaxSpeed);
  const Mat3 R = toQuat(q_WB, "q_WB").toRotationMatrix();
  Impl &m = *m_impl;
  m.x0 = stateFromMeasurement(m.solver.settings().model, n.normalized(), r, v, R);
  // Keep the SO(3) representation continuous: rotate the previous one onto the new bearing (minimal rotation).
  m.feat0 = (Eigen::Quaterniond::FromTwoVectors(m.feat0 * Vec3::UnitZ(), n.normalized()) * m.feat0).normalized();
  m.stateValid = true;
}

void vpNMPCSolver::setState(const vpFeatureSphereSO3 &s, double r, const vpColVector &v_W,
                            const vpQuaternionVector &q_WB)
{
  setState(s.getBearing(), r, v_W, q_WB);
  const vpQuaternionVector qf = s.getSphereElement().quaternion();
  m_impl->feat0 = Eigen::Quaterniond(qf.w(), qf.x(), qf.y(), qf.z()).normalized();
}

bool vpNMPCSolver::setStateFromRelativePosition(const vpColVector &p_W, const vpColVector &v_W,
                                                const vpQuaternionVector &q_WB)
{
  if (p_W.size() != 3)
    fail("p_W must have 3 elements");
  const Vec3 v = toVec3(v_W, "v_W", kMaxSpeed);
  const Mat3 R = toQuat(q_WB, "q_WB").toRotationMatrix();
  Impl &m = *m_impl;
  State x;
  x.rho = Vec3(p_W[0], p_W[1], p_W[2]);
  x.v = v;
  x.R = R;
  if (!x.rho.allFinite())
    return false;
  Vec3 nNew;
  double rNew;
  featureOf(m.solver.settings().model, x, nNew, rNew);
  if (!(rNew > kMinRange))
    return false;
  if (m.stateValid) {
    Vec3 nOld;
    double rOld;
    featureOf(m.solver.settings().model, m.x0, nOld, rOld);
    m.feat0 = (Eigen::Quaterniond::FromTwoVectors(nOld, nNew) * m.feat0).normalized();
  } else {
    m.feat0 = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), nNew).normalized();
  }
  m.x0 = x;
  m.stateValid = true;
  return true;
}

vpColVector vpNMPCSolver::getRelativePosition() const
{
  return toVp(m_impl->x0.rho);
}

vpColVector vpNMPCSolver::getVelocity() const
{
  return toVp(m_impl->x0.v);
}

bool vpNMPCSolver::hasState() const
{
  return m_impl->stateValid;
}

void vpNMPCSolver::setDisturbanceAcceleration(const vpColVector &a_W)
{
  if (a_W.size() != 3)
    fail("the disturbance acceleration must have 3 elements");
  const Vec3 a(a_W[0], a_W[1], a_W[2]);
  if (!a.allFinite() || a.norm() > 9.81)
    fail("the disturbance acceleration must be finite and at most 9.81 m/s^2 in norm");
  m_impl->disturbance = a;
  m_impl->applyDisturbance();
}

vpColVector vpNMPCSolver::getDisturbanceAcceleration() const
{
  vpColVector a(3);
  for (unsigned int i = 0; i < 3; ++i)
    a[i] = m_impl->disturbance[static_cast<int>(i)];
  return a;
}

void vpNMPCSolver::setCommandInForce(const vpColVector &u)
{
  if (u.size() != 4)
    fail("the command in force must have 4 elements");
  const Vec4 e(u[0], u[1], u[2], u[3]);
  if (!e.allFinite())
    fail("the command in force must be finite");
  m_impl->lastCommand = e;
  m_impl->lastCommandValid = true;
}

const vpServoNMPCSummary &vpNMPCSolver::solve()
{
  if (!m_impl->stateValid)
    fail("solve() needs a state (setState())");
  m_impl->solveNow();
  return m_impl->summary;
}

void vpNMPCSolver::advancePlan()
{
  if (!m_impl->stateValid)
    fail("advancePlan() needs a state (setState())");
  Impl &m = *m_impl;
  if (m.planValid)
    m.solver.shiftPlan();
  m.clampPlan();
  m.updateStart();
  m.updatePlan();
}

void vpNMPCSolver::resetPlanToHover()
{
  m_impl->resetPlan();
  if (m_impl->stateValid)
    m_impl->updatePlan();
}

void vpNMPCSolver::reset()
{
  m_impl->planValid = false;
  m_impl->stateValid = false;
  m_impl->lastCommandValid = false;
  m_impl->disturbance.setZero();
  m_impl->applyDisturbance();
  m_impl->resetPlan();
  m_impl->predicted.clear();
  m_impl->plan.clear();
  m_impl->summary = vpServoNMPCSummary();
}

bool vpNMPCSolver::hasPlan() const
{
  return m_impl->planValid;
}

const vpNMPCPlan &vpNMPCSolver::getPlan() const
{
  return m_impl->plan;
}

vpMatrix vpNMPCSolver::getControls() const
{
  const std::vector<double> &U = m_impl->solver.controls();
  const unsigned N = static_cast<unsigned>(U.size() / 4);
  vpMatrix M(N, 4);
  for (unsigned k = 0; k < N; ++k)
    for (unsigned j = 0; j < 4; ++j)
      M[k][j] = U[4 * k + j];
  return M;
}

const vpServoNMPCSummary &vpNMPCSolver::getLastSolveSummary() const
{
  return m_impl->summary;
}
