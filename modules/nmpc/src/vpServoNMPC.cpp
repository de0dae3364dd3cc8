#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/vs/vpServoException.h>

#include "vpNMPCOcp.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

using namespace vpNMPCInternal;

namespace {
[[noreturn]] void fail(const char *what)
{
  throw vpServoException(vpServoException::servoError, "vpServoNMPC: %s", what);
}

// Physical plausibility limits of the inputs: beyond them the rollout can overflow (a finite command with a
// non-finite predicted trajectory), so they are rejected like non-finite values.
constexpr double kMaxSpeed = 1e3;  // m/s, velocities (vehicle, target)
constexpr double kMaxLength = 1e6; // m, ranges and reference positions
constexpr double kMinRange = 1e-6; // m

Vec3 toVec3(const vpColVector &v, const char *name, double maxNorm = kMaxLength)
{
  if (v.size() != 3)
    throw vpServoException(vpServoException::servoError, "vpServoNMPC: %s must have 3 elements", name);
  const Vec3 e(v[0], v[1], v[2]);
  if (!e.allFinite())
    throw vpServoException(vpServoException::servoError, "vpServoNMPC: %s must be finite", name);
  if (e.norm() > maxNorm)
    throw vpServoException(vpServoException::servoError, "vpServoNMPC: |%s| must not exceed %g", name, maxNorm);
  return e;
}

Eigen::Quaterniond toQuat(const vpQuaternionVector &q, const char *name)
{
  const Eigen::Quaterniond e(q.w(), q.x(), q.y(), q.z());
  if (!e.coeffs().allFinite())
    throw vpServoException(vpServoException::servoError, "vpServoNMPC: %s must be finite", name);
  if (std::abs(e.norm() - 1.0) > 1e-3)
    throw vpServoException(vpServoException::servoError, "vpServoNMPC: %s must be a unit quaternion (|q| = %g)", name,
                           e.norm());
  return e.normalized();
}

vpColVector toVp(const Vec4 &u)
{
  vpColVector v(4);
  for (unsigned int i = 0; i < 4; ++i)
    v[i] = u[static_cast<int>(i)];
  return v;
}

// The setters: copy the configuration, change it, and set it as a whole (validated, the task untouched on error).
template <typename Edit> void editConfig(vpServoNMPC &task, Edit edit)
{
  vpServoNMPCConfig c = task.getConfig();
  edit(c);
  task.setConfig(c);
}

double seconds(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

struct vpServoNMPC::Impl
{
  vpServoNMPCConfig cfg;
  OcpSolver solver;
  Vec4 uMin, uMax;
  Vec3 vT = Vec3::Zero();
  std::vector<Vec3> targetStep, targetVel; // per-stage target prediction (empty: constant vT)
  Vec3 nextTargetStep = Vec3::Zero();      // target displacement over the step after the last call
  std::vector<Vec3> pRefHorizon;           // empty: constant reference
  bool planValid = false;
  State x0;                             // state of the last call
  // Actuation lag (vpServoNMPCConfig::actuationDelay): the solve starts from xStart, x0 predicted actuationDelay
  // ahead with the command in force (lastCommand) and the target's displacement over that time (delayStep).
  State xStart;
  Vec4 lastCommand = Vec4(9.81, 0, 0, 0);
  bool lastCommandValid = false;
  Vec3 delayStep = Vec3::Zero();
  Eigen::Quaterniond feat0{1, 0, 0, 0}; // SO(3) feature representation of the last call
  std::vector<State> predicted;
  std::vector<Eigen::Quaterniond> predictedFeat;
  double outage = 0;
  bool tiltGuard = false; // the last solve was rejected by the tilt safety net
  vpServoNMPCSummary summary;

  explicit Impl(const vpServoNMPCConfig &c) { apply(c); }

  // Translate the public configuration into the internal settings (the caller validated it).
  void apply(const vpServoNMPCConfig &c)
  {
    const bool newN = c.horizon != cfg.horizon || c.shooting != cfg.shooting || !planValid;
    cfg = c;
    OcpSettings s;
    s.N = static_cast<int>(c.horizon);
    s.model.dt = c.dt;
    s.model.vT = vT;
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
    s.multipleShooting = c.shooting == vpServoNMPCConfig::SHOOTING_MULTIPLE;
    s.structuredSolve = c.solver == vpServoNMPCConfig::SOLVER_STRUCTURED;
    s.sDefect = std::sqrt(c.continuityWeight);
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
    s.cHover = 9.81;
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

  // Per-stage target motion (both empty: the constant vT) into the task and the solver settings.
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

  // Drop the applied first control: u_k <- u_{k+1}, last one repeated.
  void shiftPlan() { solver.shiftPlan(); }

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

  Vec4 firstInput() const { return Eigen::Map<const Vec4>(solver.controls().data()); }

  // Safe hover: brake to rest and level. The desired acceleration is a = -v / 1 s, each of its horizontal and
  // vertical parts capped at 3 m/s^2 (about 17 deg of tilt), so the body z axis is turned towards the specific force
  // f = a - g at 2 rad/s per rad about the horizontal axis e_z x f_B, and the thrust gives the vertical part of a at
  // the current tilt; at rest (v = 0) this is the levelling hover: rates towards level, thrust 9.81 / cos(tilt). The
  // axis does not vanish near upside down (then any horizontal axis is taken). Beyond ~80 deg the thrust would
  // mostly push sideways or down, so it drops to the minimum until the vehicle is upright again. No yaw rate.
  Vec4 hoverCommand(const Mat3 &R, const Vec3 &v = Vec3::Zero()) const
  {
    constexpr double kBrakeTime = 1.0, kBrakeAccel = 3.0;
    Vec3 a = -v / kBrakeTime;
    const double h = std::hypot(a.x(), a.y());
    if (h > kBrakeAccel)
      a.head<2>() *= kBrakeAccel / h;
    a.z() = std::min(std::max(a.z(), -kBrakeAccel), kBrakeAccel);
    const Vec3 f = (a + Vec3(0, 0, 9.81)).normalized();
    const Vec3 fB = R.transpose() * f;
    const Vec3 axis = Vec3::UnitZ().cross(fB);
    const double s = axis.norm();
    const double tilt = std::atan2(s, fB.z());
    const Vec3 dir = s > 1e-6 ? Vec3(axis / s) : Vec3::UnitX();
    const double upZ = R(2, 2);
    const double c = upZ > 0.2 ? (9.81 + a.z()) / std::max(upZ, 0.5) : uMin[0];
    Vec4 u(c, 2.0 * tilt * dir.x(), 2.0 * tilt * dir.y(), 0.0);
    return u.cwiseMax(uMin).cwiseMin(uMax);
  }

  // Largest tilt angle of the measured state and of the predicted stages.
  double maxPredictedTilt() const
  {
    double m = std::atan2(std::hypot(x0.R(0, 2), x0.R(1, 2)), x0.R(2, 2));
    for (const State &x : predicted)
      m = std::max(m, std::atan2(std::hypot(x.R(0, 2), x.R(1, 2)), x.R(2, 2)));
    return m;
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

  // The command handed out: remembered as the one in force during the next actuation lag.
  Vec4 issue(const Vec4 &u)
  {
    lastCommand = u;
    lastCommandValid = true;
    return u;
  }

  // The safe hover handed out, with its status and reason in the summary.
  Vec4 issueHover(const Mat3 &R, const Vec3 &v, const char *why, std::chrono::steady_clock::time_point t0)
  {
    summary.status = vpServoNMPCSummary::STATUS_HOVER;
    summary.message = why;
    summary.solveTime = seconds(t0);
    return issue(hoverCommand(R, v));
  }

  void updatePrediction()
  {
    solver.rollout(xStart, solver.controls(), predicted);
    predictedFeat.resize(predicted.size());
    predictedFeat[0] = feat0;
    Vec3 nPrev, n;
    double r;
    featureOf(solver.settings().model, predicted[0], nPrev, r);
    for (size_t k = 1; k < predicted.size(); ++k) {
      featureOf(solver.settings().model, predicted[k], n, r);
      // Minimal rotation taking the previous bearing to the new one, applied on the left (q [+] a form).
      predictedFeat[k] = (Eigen::Quaterniond::FromTwoVectors(nPrev, n) * predictedFeat[k - 1]).normalized();
      nPrev = n;
    }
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

  // Solve from x0 with the (already shifted) warm start; falls back to the warm start on failure.
  void solveNow()
  {
    clampPlan();
    const std::vector<double> warm = solver.controls();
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
    summary.continuityDefect = rep.maxDefect;
    summary.termination = rep.termination;
    summary.message = rep.message;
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
    updatePrediction();
    reportTermCosts();
    // Safety net: never fly a plan (or keep flying a state) beyond the safety tilt. The plan is reset to hover so the
    // next warm start does not carry it; the command levels the vehicle.
    tiltGuard = maxPredictedTilt() > cfg.tiltSafety;
    if (tiltGuard) {
      resetPlan();
      updatePrediction();
      summary.status = vpServoNMPCSummary::STATUS_TILT_GUARD;
      summary.message = "measured or predicted tilt beyond tiltSafety: levelling command, plan reset to hover";
    }
  }

  // The command of this step: the first planned control, or the levelling command when the tilt guard fired.
  Vec4 command() const { return tiltGuard ? hoverCommand(x0.R) : firstInput(); }
};

vpServoNMPC::vpServoNMPC() : vpServoNMPC(vpServoNMPCConfig()) {}

vpServoNMPC::vpServoNMPC(const vpServoNMPCConfig &cfg)
{
  cfg.validate();
  // Eigen products in this library must not spawn OpenMP threads (ViSP's flags enable -fopenmp): the problem is far
  // too small, and the task is specified single threaded.
  Eigen::setNbThreads(1);
#if defined(__GLIBC__)
  if (cfg.tuneAllocator) {
    // Every Ceres Solve() allocates its Jacobian and linear-solver buffers (> 128 KB from N = 20 on); with glibc's
    // defaults these come from fresh mmap/sbrk pages and are returned to the OS on free, so each control step paid
    // the page faults again (measured: 25 ms -> 4.6 ms of linear-solver time on a cold N = 20 solve). Keep freed
    // memory in the process instead. Process-wide; opt out with vpServoNMPCConfig::tuneAllocator = false.
    mallopt(M_MMAP_THRESHOLD, 64 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
    mallopt(M_TOP_PAD, 16 * 1024 * 1024);
  }
#endif
  m_impl = std::make_unique<Impl>(cfg);
}

vpServoNMPC::~vpServoNMPC() = default;
vpServoNMPC::vpServoNMPC(vpServoNMPC &&) noexcept = default;
vpServoNMPC &vpServoNMPC::operator=(vpServoNMPC &&) noexcept = default;

void vpServoNMPC::setConfig(const vpServoNMPCConfig &cfg)
{
  cfg.validate();
  m_impl->apply(cfg);
}

const vpServoNMPCConfig &vpServoNMPC::getConfig() const
{
  return m_impl->cfg;
}

void vpServoNMPC::setCameraExtrinsics(const vpColVector &p_BC, const vpRotationMatrix &R_BC)
{
  editConfig(*this, [&](vpServoNMPCConfig &c) {
    c.p_BC = p_BC;
    c.R_BC = R_BC;
  });
}

void vpServoNMPC::setCameraParameters(const vpCameraParameters &cam)
{
  editConfig(*this, [&](vpServoNMPCConfig &c) { c.cam = cam; });
}

void vpServoNMPC::setImageBound(double uMin, double uMax, double vMin, double vMax)
{
  editConfig(*this, [&](vpServoNMPCConfig &c) {
    c.boundUMin = uMin;
    c.boundUMax = uMax;
    c.boundVMin = vMin;
    c.boundVMax = vMax;
  });
}

void vpServoNMPC::setHorizon(unsigned int N, double dt)
{
  editConfig(*this, [&](vpServoNMPCConfig &c) {
    c.horizon = N;
    c.dt = dt;
  });
}

void vpServoNMPC::setLimits(double thrustMin, double thrustMax, double rateXYMax, double rateZMax)
{
  editConfig(*this, [&](vpServoNMPCConfig &c) {
    c.thrustMin = thrustMin;
    c.thrustMax = thrustMax;
    c.rateXYMax = rateXYMax;
    c.rateZMax = rateZMax;
  });
}

void vpServoNMPC::setWeights(const vpColVector &Qp, const vpColVector &Qv, double tilt, double perception,
                             double thrust, const vpColVector &rates)
{
  editConfig(*this, [&](vpServoNMPCConfig &c) {
    c.weightPosition = Qp;
    c.weightVelocity = Qv;
    c.weightTilt = tilt;
    c.weightPerception = perception;
    c.weightThrust = thrust;
    c.weightRates = rates;
  });
}

void vpServoNMPC::setPenaltyWeights(double visibility, double ttc, double distance)
{
  editConfig(*this, [&](vpServoNMPCConfig &c) {
    c.weightVisibility = visibility;
    c.weightTtc = ttc;
    c.weightDistance = distance;
  });
}

void vpServoNMPC::setConstraint(vpServoNMPCConfig::vpConstraintType type, double value)
{
  editConfig(*this, [&](vpServoNMPCConfig &c) {
    c.constraint = type;
    if (type == vpServoNMPCConfig::CONSTRAINT_TTC)
      c.tcMin = value;
    else if (type == vpServoNMPCConfig::CONSTRAINT_DISTANCE)
      c.distanceMin = value;
  });
}

void vpServoNMPC::setVisibility(vpServoNMPCConfig::vpVisibilityType type)
{
  editConfig(*this, [&](vpServoNMPCConfig &c) { c.visibility = type; });
}

void vpServoNMPC::setDesiredRelativePosition(const vpColVector &p_star)
{
  toVec3(p_star, "p_star");
  editConfig(*this, [&](vpServoNMPCConfig &c) {
    c.desiredRelativePosition = p_star;
    m_impl->pRefHorizon.clear();
  });
}

void vpServoNMPC::setDesiredRelativePositionHorizon(const vpMatrix &P_star)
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

void vpServoNMPC::setTargetVelocity(const vpColVector &v_T_W)
{
  m_impl->vT = toVec3(v_T_W, "v_T_W", kMaxSpeed);
  m_impl->delayStep = m_impl->cfg.actuationDelay * m_impl->vT;
  m_impl->setTargetMotion({}, {});
}

void vpServoNMPC::setTargetPrediction(const vpMatrix &D_T)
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

void vpServoNMPC::resetTargetVelocity()
{
  m_impl->vT.setZero();
  m_impl->delayStep.setZero();
  m_impl->setTargetMotion({}, {});
}

vpColVector vpServoNMPC::computeControlLaw(const vpFeatureSphereSO3 &s, const vpColVector &v_W,
                                           const vpQuaternionVector &q_WB)
{
  return computeControlLaw(s, s.getRange(), v_W, q_WB);
}

vpColVector vpServoNMPC::computeControlLaw(const vpFeatureSphereSO3 &s, double r, const vpColVector &v_W,
                                           const vpQuaternionVector &q_WB)
{
  const vpQuaternionVector qf = s.getSphereElement().quaternion();
  const Eigen::Quaterniond feat = Eigen::Quaterniond(qf.w(), qf.x(), qf.y(), qf.z()).normalized();
  vpColVector u = computeControlLawFromBearing(s.getBearing(), r, v_W, q_WB);
  m_impl->feat0 = feat;
  m_impl->updatePrediction();
  return u;
}

vpColVector vpServoNMPC::computeControlLawFromBearing(const vpColVector &n_C, double r, const vpColVector &v_W,
                                                      const vpQuaternionVector &q_WB)
{
  const auto t0 = std::chrono::steady_clock::now();
  // Validate everything before touching the task state.
  const Vec3 n = toVec3(n_C, "bearing");
  if (n.norm() < 1e-9)
    fail("the bearing must not be zero");
  if (!std::isfinite(r) || r < kMinRange || r > kMaxLength)
    fail("the range must be finite and within [1e-6, 1e6] m");
  const Vec3 v = toVec3(v_W, "v_W", kMaxSpeed);
  const Mat3 R = toQuat(q_WB, "q_WB").toRotationMatrix();

  Impl &m = *m_impl;
  m.summary = vpServoNMPCSummary();
  m.x0 = stateFromMeasurement(m.solver.settings().model, n.normalized(), r, v, R);
  // Keep the SO(3) representation continuous: rotate the previous one onto the new bearing (minimal rotation).
  m.feat0 = (Eigen::Quaterniond::FromTwoVectors(m.feat0 * Vec3::UnitZ(), n.normalized()) * m.feat0).normalized();
  if (m.planValid)
    m.shiftPlan();
  m.outage = 0;
  m.nextTargetStep = m.solver.settings().targetStepAt(0);
  m.solveNow();
  m.summary.outageDuration = 0;
  m.summary.solveTime = seconds(t0);
  return toVp(m.issue(m.command()));
}

vpColVector vpServoNMPC::computeControlLaw(const vpColVector &v_W, const vpQuaternionVector &q_WB)
{
  const auto t0 = std::chrono::steady_clock::now();
  const Vec3 v = toVec3(v_W, "v_W", kMaxSpeed);
  const Mat3 R = toQuat(q_WB, "q_WB").toRotationMatrix();
  Impl &m = *m_impl;
  m.summary = vpServoNMPCSummary();
  if (!m.planValid) {
    return toVp(m.issueHover(R, v, "no measurement yet", t0));
  }
  m.outage += m.cfg.dt;
  m.summary.outageDuration = m.outage;
  // Relative position propagated with the measured velocity (trapezoid), feature re-derived with the new attitude.
  State x = m.x0;
  x.rho += m.nextTargetStep - m.cfg.dt * 0.5 * (m.x0.v + v);
  x.v = v;
  x.R = R;
  Vec3 nNew;
  double rNew;
  featureOf(m.solver.settings().model, x, nNew, rNew);
  if (m.outage > m.cfg.outageTimeout + 1e-9 || !(rNew > 1e-6) || !x.rho.allFinite()) {
    m.x0 = x;
    return toVp(m.issueHover(R, v, "measurement outage longer than the timeout: safe hover (braking to rest)", t0));
  }
  Vec3 nOld;
  double rOld;
  featureOf(m.solver.settings().model, m.x0, nOld, rOld);
  m.feat0 = (Eigen::Quaterniond::FromTwoVectors(nOld, nNew) * m.feat0).normalized();
  m.x0 = x;
  m.nextTargetStep = m.solver.settings().targetStepAt(0);
  m.shiftPlan();
  if (m.cfg.outageMode == vpServoNMPCConfig::OUTAGE_REPLAY) {
    m.tiltGuard = false;
    m.clampPlan();
    m.updateStart();
    m.updatePrediction();
    m.summary.status = vpServoNMPCSummary::STATUS_OUTAGE_REPLAY;
  } else {
    m.solveNow();
    if (m.summary.status != vpServoNMPCSummary::STATUS_FALLBACK &&
        m.summary.status != vpServoNMPCSummary::STATUS_TILT_GUARD)
      m.summary.status = vpServoNMPCSummary::STATUS_OUTAGE_PROPAGATED;
  }
  m.summary.outageDuration = m.outage;
  m.summary.solveTime = seconds(t0);
  return toVp(m.issue(m.command()));
}

vpColVector vpServoNMPC::computeSafeHover(const vpColVector &v_W, const vpQuaternionVector &q_WB)
{
  const auto t0 = std::chrono::steady_clock::now();
  const Vec3 v = toVec3(v_W, "v_W", kMaxSpeed);
  const Mat3 R = toQuat(q_WB, "q_WB").toRotationMatrix();
  Impl &m = *m_impl;
  m.summary = vpServoNMPCSummary();
  return toVp(m.issueHover(R, v, "safe hover requested (braking to rest)", t0));
}

void vpServoNMPC::reset()
{
  m_impl->planValid = false;
  m_impl->tiltGuard = false;
  m_impl->lastCommandValid = false;
  m_impl->outage = 0;
  m_impl->resetPlan();
  m_impl->predicted.clear();
  m_impl->predictedFeat.clear();
  m_impl->summary = vpServoNMPCSummary();
}

vpMatrix vpServoNMPC::getPredictedStates() const
{
  const auto &P = m_impl->predicted;
  vpMatrix X(static_cast<unsigned>(P.size()), 12);
  for (size_t k = 0; k < P.size(); ++k) {
    const unsigned i = static_cast<unsigned>(k);
    const Eigen::Quaterniond q(P[k].R);
    const Eigen::Quaterniond &f = m_impl->predictedFeat[k];
    Vec3 n;
    double r;
    featureOf(m_impl->solver.settings().model, P[k], n, r);
    const double row[12] = {P[k].v.x(), P[k].v.y(), P[k].v.z(), q.x(), q.y(), q.z(),
                            q.w(),      f.x(),      f.y(),      f.z(), f.w(), r};
    for (unsigned j = 0; j < 12; ++j)
      X[i][j] = row[j];
  }
  return X;
}

vpMatrix vpServoNMPC::getPredictedRelativePositions() const
{
  const auto &P = m_impl->predicted;
  vpMatrix X(static_cast<unsigned>(P.size()), 3);
  for (size_t k = 0; k < P.size(); ++k)
    for (unsigned j = 0; j < 3; ++j)
      X[static_cast<unsigned>(k)][j] = P[k].rho[static_cast<int>(j)];
  return X;
}

vpMatrix vpServoNMPC::getPredictedInputs() const
{
  const std::vector<double> &U = m_impl->solver.controls();
  const unsigned N = static_cast<unsigned>(U.size() / 4);
  vpMatrix M(N, 4);
  for (unsigned k = 0; k < N; ++k)
    for (unsigned j = 0; j < 4; ++j)
      M[k][j] = U[4 * k + j];
  return M;
}

const vpServoNMPCSummary &vpServoNMPC::getLastSolveSummary() const
{
  return m_impl->summary;
}

vpServoNMPCSummary::vpStatus vpServoNMPC::getLastSolveStatus() const
{
  return m_impl->summary.status;
}
