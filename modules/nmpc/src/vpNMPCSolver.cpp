/*
 * vpNMPCSolver: the optimal control problem of the model predictive spherical IBVS, solved from a held state.
 * GPL-2.0-or-later.
 */
#include <visp3/nmpc/vpNMPCSolver.h>
#include <visp3/vs/vpServoException.h>

#include "vpNMPCCeresOptions.h"
#include "vpNMPCConversions.h"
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
  return vpNMPCInternal::toVec3(v, "vpNMPCSolver", name, maxNorm);
}
} // namespace

struct vpNMPCSolver::Impl
{
  vpServoNMPCConfig cfg;
  OcpSolver solver;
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
  Vec4 lastCommand = Vec4(vpStandardGravity, 0, 0, 0);
  bool lastCommandValid = false;
  Vec3 delayStep = Vec3::Zero();
  Eigen::Quaterniond feat0{1, 0, 0, 0}; // SO(3) feature representation of the current state
  std::vector<State> predicted;
  std::vector<double> warm; // warm start kept for a failed solve
  vpNMPCPlan plan;
  vpServoNMPCSummary summary;

  explicit Impl(const vpServoNMPCConfig &c) { apply(c); }

  const OcpProblem &problem() const { return solver.problem(); }

  // The problem of the public configuration (the caller validated it) with the target motion, reference horizon and
  // disturbance held here.
  void apply(const vpServoNMPCConfig &c)
  {
    const bool newN = c.horizon != cfg.horizon || !planValid;
    cfg = c;
    OcpProblem s = problemFromConfig(c);
    s.model.vT = vT;
    setDisturbance(s, disturbance);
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
    if (pRefHorizon.size() != c.horizon)
      pRefHorizon.clear();
    if (!pRefHorizon.empty())
      s.pRef = pRefHorizon;
    updateFeedForward(s, cfg.followTargetAcceleration);
    OcpSolverOptions o;
    o.maxIterations = static_cast<int>(c.maxIterations);
    o.maxTime = c.maxSolveTime;
    o.structuredSolve = c.solver == vpServoNMPCConfig::SOLVER_STRUCTURED;
    solver.setup(s, o);
    if (newN) {
      planValid = false;
      resetPlan();
    }
  }

  void applyDisturbance()
  {
    OcpProblem &s = solver.problem();
    setDisturbance(s, disturbance);
    updateFeedForward(s, cfg.followTargetAcceleration);
  }

  // Per-stage target motion (both empty: the constant vT) into the problem.
  void setTargetMotion(std::vector<Vec3> steps, std::vector<Vec3> vel)
  {
    targetStep = std::move(steps);
    targetVel = std::move(vel);
    OcpProblem &s = solver.problem();
    s.model.vT = vT;
    s.targetStep = targetStep;
    s.targetVel = targetVel;
    updateFeedForward(s, cfg.followTargetAcceleration);
  }

  Vec4 hoverInput() const
  {
    Vec4 u(vpStandardGravity, 0, 0, 0);
    return u.cwiseMax(problem().uMin).cwiseMin(problem().uMax);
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
      u = u.cwiseMax(problem().uMin).cwiseMin(problem().uMax);
    }
  }

  // xStart from x0: the state when the next command starts to act.
  void updateStart()
  {
    xStart = x0;
    if (cfg.actuationDelay > 0 && lastCommandValid) {
      ModelParams p = problem().model;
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
    plan.m_stages.resize(n);
    Eigen::Quaterniond f = feat0;
    Vec3 nPrev = Vec3::Zero(), nk;
    for (unsigned int k = 0; k < n; ++k) {
      const State &x = predicted[k];
      vpNMPCPlan::Stage &s = plan.m_stages[k];
      featureOf(problem().model, x, nk, s.r);
      // Minimal rotation taking the previous bearing to the new one, applied on the left (q [+] a form).
      if (k > 0)
        f = (Eigen::Quaterniond::FromTwoVectors(nPrev, nk) * f).normalized();
      nPrev = nk;
      const Eigen::Quaterniond q(x.R);
      const double qa[4] = {q.x(), q.y(), q.z(), q.w()}, fa[4] = {f.x(), f.y(), f.z(), f.w()};
      std::copy(qa, qa + 4, s.q);
      std::copy(fa, fa + 4, s.feature);
      for (int i = 0; i < 3; ++i) {
        s.v[i] = x.v[i];
        s.p[i] = x.rho[i];
        s.n[i] = nk[i];
        for (int j = 0; j < 3; ++j)
          s.R[3 * i + j] = x.R(i, j);
      }
      s.tilt = tiltOf(x.R);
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
    const std::array<TermSlot, kTermSlots> slots = termSlots(problem());
    copyTermCosts(
        summary, kTermSlots, [&](int i) { return slots[static_cast<size_t>(i)].name; }, cost.data());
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
    copyReportStatistics(rep, summary);
    summary.finalCost = rep.finalCost;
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
  cfg.checkSafetyFloor(cfg.desiredRelativePosition);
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
  cfg.checkSafetyFloor(cfg.desiredRelativePosition);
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
  // Checked as validate() checks it (finite, below kMaxLength) and beyond the safety floor; only p* changes, so no
  // rebuild of the problem and no allocation: vpServoNMPCTracking sets it every period.
  const Vec3 p = toVec3(p_star, "p_star");
  m_impl->cfg.checkSafetyFloor(p_star);
  for (unsigned int i = 0; i < 3; ++i)
    m_impl->cfg.desiredRelativePosition[i] = p[static_cast<int>(i)];
  m_impl->pRefHorizon.clear();
  m_impl->solver.problem().pRef.assign(m_impl->cfg.horizon, p);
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
    m_impl->cfg.checkSafetyFloor(vpColVector({ref[k].x(), ref[k].y(), ref[k].z()}));
  }
  m_impl->pRefHorizon = ref;
  m_impl->solver.problem().pRef = ref;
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
  std::vector<Vec3> steps, vel;
  retimeTargetPrediction(d, v, m_impl->cfg.actuationDelay / m_impl->cfg.dt, steps, vel, m_impl->delayStep);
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
  return toVp(m_impl->solver.problem().targetStepAt(0));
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
  const Mat3 R = toQuat(q_WB, "vpNMPCSolver", "q_WB").toRotationMatrix();
  Impl &m = *m_impl;
  m.x0 = stateFromMeasurement(m.solver.problem().model, n.normalized(), r, v, R);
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
  const Mat3 R = toQuat(q_WB, "vpNMPCSolver", "q_WB").toRotationMatrix();
  Impl &m = *m_impl;
  State x;
  x.rho = Vec3(p_W[0], p_W[1], p_W[2]);
  x.v = v;
  x.R = R;
  if (!x.rho.allFinite())
    return false;
  Vec3 nNew;
  double rNew;
  featureOf(m.solver.problem().model, x, nNew, rNew);
  if (!(rNew > kMinRange))
    return false;
  if (m.stateValid) {
    Vec3 nOld;
    double rOld;
    featureOf(m.solver.problem().model, m.x0, nOld, rOld);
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
  if (!a.allFinite() || a.norm() > vpStandardGravity)
    throw vpServoException(vpServoException::servoError,
                           "vpNMPCSolver: the disturbance acceleration must be finite and at most %g m/s^2 in norm",
                           vpStandardGravity);
  m_impl->disturbance = a;
  m_impl->applyDisturbance();
}

vpColVector vpNMPCSolver::getDisturbanceAcceleration() const
{
  return toVp(m_impl->disturbance);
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
  return toVpMatrix(U.data(), static_cast<unsigned int>(U.size() / 4), 4);
}

const vpServoNMPCSummary &vpNMPCSolver::getLastSolveSummary() const
{
  return m_impl->summary;
}
