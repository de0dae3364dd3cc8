/*
 * vpServoNMPC: the flight policy (outage, failed solve, tilt guard, safe hover) around vpNMPCSolver.
 * GPL-2.0-or-later.
 */
#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/vs/vpServoException.h>

#include "vpNMPCConversions.h"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace {
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;

using vpNMPCInternal::tiltOf;
using vpNMPCInternal::toVp;

constexpr double kMaxSpeed = 1e3; // m/s

Vec3 toVec3(const vpColVector &v, const char *name, double maxNorm)
{
  return vpNMPCInternal::toVec3(v, "vpServoNMPC", name, maxNorm);
}

Mat3 toRotation(const vpQuaternionVector &q, const char *name)
{
  return vpNMPCInternal::toQuat(q, "vpServoNMPC", name).toRotationMatrix();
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
  vpNMPCSolver solver;
  // Last known relative position and velocity (measured, or propagated during an outage), for the propagation.
  double rho[3] = {0, 0, 0}, vPrev[3] = {0, 0, 0};
  double nextTargetStep[3] = {0, 0, 0}; // target displacement over the step after the last solve
  double outage = 0;
  vpServoNMPCSummary summary;
  // Offset-free tracking (vpServoNMPCConfig::disturbanceTimeConstant): the previous call's velocity, attitude and
  // issued command, and the disturbance estimate.
  bool haveObservation = false, haveIssued = false;
  Vec3 vObs = Vec3::Zero(), dHat = Vec3::Zero();
  Mat3 RObs = Mat3::Identity();
  Vec4 uIssued = Vec4::Zero();

  explicit Impl(const vpServoNMPCConfig &c) : solver(c) {}

  const vpServoNMPCConfig &cfg() const { return solver.getConfig(); }

  // Remember the state the solver now holds and the target step in force, for an outage that may follow.
  void rememberState()
  {
    const vpColVector p = solver.getRelativePosition(), v = solver.getVelocity(), d = solver.getTargetDisplacement();
    for (unsigned int i = 0; i < 3; ++i) {
      rho[i] = p[i];
      vPrev[i] = v[i];
      nextTargetStep[i] = d[i];
    }
  }

  // Safe hover: brake to rest and level. The desired acceleration is a = -v / 1 s, each of its horizontal and
  // vertical parts capped at 3 m/s^2 (about 17 deg of tilt), so the body z axis is turned towards the specific force
  // f = a - g at 5 rad/s per rad (within the rate limits; at 2 rad/s per rad a vehicle handed over at 45 deg of tilt
  // kept accelerating sideways for 0.6 s), about the horizontal axis e_z x f_B, and the thrust gives the vertical part
  // of a at the current tilt; at rest (v = 0) this is the levelling hover: rates towards level, thrust g /
  // cos(tilt). The axis does not vanish near upside down (then any horizontal axis is taken). Beyond ~80 deg the thrust
  // would mostly push sideways or down, so it drops to the minimum until the vehicle is upright again. No yaw rate.
  Vec4 hoverCommand(const Mat3 &R, const Vec3 &v = Vec3::Zero()) const
  {
    const vpServoNMPCConfig &c = cfg();
    const Vec4 uMin(c.thrustMin, -c.rateXYMax, -c.rateXYMax, -c.rateZMax);
    const Vec4 uMax(c.thrustMax, c.rateXYMax, c.rateXYMax, c.rateZMax);
    constexpr double kBrakeTime = 1.0, kBrakeAccel = 3.0, kTurnGain = 5.0;
    Vec3 a = -v / kBrakeTime;
    const double h = std::hypot(a.x(), a.y());
    if (h > kBrakeAccel)
      a.head<2>() *= kBrakeAccel / h;
    a.z() = std::min(std::max(a.z(), -kBrakeAccel), kBrakeAccel);
    const Vec3 f = (a + Vec3(0, 0, vpStandardGravity) - dHat).normalized();
    const Vec3 fB = R.transpose() * f;
    const Vec3 axis = Vec3::UnitZ().cross(fB);
    const double s = axis.norm();
    const double tilt = std::atan2(s, fB.z());
    const Vec3 dir = s > 1e-6 ? Vec3(axis / s) : Vec3::UnitX();
    const double upZ = R(2, 2);
    const double cmd = upZ > 0.2 ? (vpStandardGravity + a.z() - dHat.z()) / std::max(upZ, 0.5) : uMin[0];
    Vec4 u(cmd, kTurnGain * tilt * dir.x(), kTurnGain * tilt * dir.y(), 0.0);
    return u.cwiseMax(uMin).cwiseMin(uMax);
  }

  // The command handed out: the solver plans its actuation lag from it.
  vpColVector issue(const Vec4 &u)
  {
    const vpColVector c = toVp(u);
    solver.setCommandInForce(c);
    uIssued = u;
    haveIssued = true;
    return c;
  }

  // The measured vehicle state of this call (validated by the caller): updates the disturbance estimate from the
  // velocity change since the previous call and hands it to the solver.
  void observeVehicle(const Vec3 &v, const Mat3 &R)
  {
    const vpServoNMPCConfig &c = cfg();
    if (c.disturbanceTimeConstant > 0 && haveObservation && haveIssued) {
      const double dt = c.dt;
      Vec3 zB = RObs.col(2) + R.col(2);
      zB = zB.norm() > 1e-6 ? Vec3(zB.normalized()) : Vec3(R.col(2));
      const Vec3 D(c.drag[0], c.drag[1], c.drag[2]);
      const Vec3 aDrag = -RObs * D.asDiagonal() * RObs.transpose() * vObs;
      const Vec3 e = (v - vObs) / dt - (Vec3(0, 0, -vpStandardGravity) + uIssued[0] * zB + aDrag);
      dHat += dt / (c.disturbanceTimeConstant + dt) * (e - dHat);
      if (dHat.norm() > c.disturbanceMax)
        dHat *= c.disturbanceMax / dHat.norm();
      solver.setDisturbanceAcceleration(toVp(dHat));
    }
    vObs = v;
    RObs = R;
    haveObservation = true;
  }

  void resetObservation()
  {
    haveObservation = haveIssued = false;
    dHat.setZero();
  }

  // The safe hover handed out, with its status and reason in the summary.
  vpColVector issueHover(const Mat3 &R, const Vec3 &v, const char *why, std::chrono::steady_clock::time_point t0)
  {
    summary.status = vpServoNMPCSummary::STATUS_HOVER;
    summary.message = why;
    summary.solveTime = seconds(t0);
    return issue(hoverCommand(R, v));
  }

  // Solve from the state set in the solver; the solver keeps the shifted previous plan when Ceres fails
  // (STATUS_FALLBACK, flown as it is). Safety net: never fly a plan (or keep flying a state) beyond the safety tilt.
  // The plan is then reset to hover so the next warm start does not carry it, and the command levels the vehicle.
  vpColVector solveAndIssue(const Mat3 &R, vpServoNMPCSummary::vpStatus statusIfSolved)
  {
    summary = solver.solve();
    const vpNMPCPlan &plan = solver.getPlan();
    double maxTilt = tiltOf(R);
    for (unsigned int k = 0; k <= plan.getHorizon(); ++k)
      maxTilt = std::max(maxTilt, plan.tilt(k));
    if (maxTilt > cfg().tiltSafety) {
      solver.resetPlanToHover();
      summary.status = vpServoNMPCSummary::STATUS_TILT_GUARD;
      summary.message = "measured or predicted tilt beyond tiltSafety: levelling command, plan reset to hover";
      return issue(hoverCommand(R));
    }
    if (summary.status != vpServoNMPCSummary::STATUS_FALLBACK)
      summary.status = statusIfSolved == vpServoNMPCSummary::STATUS_NONE ? summary.status : statusIfSolved;
    return issue(firstInput());
  }

  // The end of the entry points that solve from a bearing and range the solver now holds (validated): the outage
  // duration becomes \e outageNow (0 after a measurement), the state is remembered for a later outage, the horizon
  // is solved and its first input issued (\e statusIfSolved as in solveAndIssue()).
  vpColVector solveFromState(const vpColVector &v_W, const vpQuaternionVector &q_WB,
                             std::chrono::steady_clock::time_point t0, double outageNow,
                             vpServoNMPCSummary::vpStatus statusIfSolved)
  {
    const Mat3 R = toRotation(q_WB, "q_WB");
    observeVehicle(toVec3(v_W, "v_W", kMaxSpeed), R);
    outage = outageNow;
    rememberState();
    const vpColVector u = solveAndIssue(R, statusIfSolved);
    summary.outageDuration = outage;
    summary.solveTime = seconds(t0);
    return u;
  }

  vpColVector solveMeasured(const vpColVector &v_W, const vpQuaternionVector &q_WB,
                            std::chrono::steady_clock::time_point t0)
  {
    return solveFromState(v_W, q_WB, t0, 0.0, vpServoNMPCSummary::STATUS_NONE);
  }

  // The start of the entry points without a measurement (outage, hover): the measured velocity and attitude are
  // validated (vpException on bad input) before anything changes, then this call's summary starts empty.
  std::pair<Vec3, Mat3> beginWithoutMeasurement(const vpColVector &v_W, const vpQuaternionVector &q_WB)
  {
    const Vec3 v = toVec3(v_W, "v_W", kMaxSpeed);
    const Mat3 R = toRotation(q_WB, "q_WB");
    observeVehicle(v, R);
    summary = vpServoNMPCSummary();
    return {v, R};
  }

  Vec4 firstInput() const
  {
    const vpColVector u = solver.getPlan().input(0);
    return Vec4(u[0], u[1], u[2], u[3]);
  }
};

vpServoNMPC::vpServoNMPC() : vpServoNMPC(vpServoNMPCConfig()) {}

vpServoNMPC::vpServoNMPC(const vpServoNMPCConfig &cfg) : m_impl(std::make_unique<Impl>(cfg)) {}

vpServoNMPC::~vpServoNMPC() = default;
vpServoNMPC::vpServoNMPC(vpServoNMPC &&) noexcept = default;
vpServoNMPC &vpServoNMPC::operator=(vpServoNMPC &&) noexcept = default;

void vpServoNMPC::setConfig(const vpServoNMPCConfig &cfg)
{
  m_impl->solver.setConfig(cfg);
  if (cfg.disturbanceTimeConstant <= 0) { // offset-free tracking off: no estimate left in the model
    m_impl->resetObservation();
    m_impl->solver.setDisturbanceAcceleration(vpColVector(3, 0.0));
  }
}

const vpServoNMPCConfig &vpServoNMPC::getConfig() const
{
  return m_impl->solver.getConfig();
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
  m_impl->solver.setDesiredRelativePosition(p_star);
}

void vpServoNMPC::setDesiredRelativePositionHorizon(const vpMatrix &P_star)
{
  m_impl->solver.setDesiredRelativePositionHorizon(P_star);
}

void vpServoNMPC::setTargetVelocity(const vpColVector &v_T_W)
{
  m_impl->solver.setTargetVelocity(v_T_W);
}

void vpServoNMPC::setTargetPrediction(const vpMatrix &D_T)
{
  m_impl->solver.setTargetPrediction(D_T);
}

void vpServoNMPC::resetTargetVelocity()
{
  m_impl->solver.resetTargetVelocity();
}

vpColVector vpServoNMPC::computeControlLaw(const vpFeatureSphereSO3 &s, const vpColVector &v_W,
                                           const vpQuaternionVector &q_WB)
{
  return computeControlLaw(s, s.getRange(), v_W, q_WB);
}

vpColVector vpServoNMPC::computeControlLaw(const vpFeatureSphereSO3 &s, double r, const vpColVector &v_W,
                                           const vpQuaternionVector &q_WB)
{
  const auto t0 = std::chrono::steady_clock::now();
  Impl &m = *m_impl;
  m.solver.setState(s, r, v_W, q_WB); // validates everything before touching the task state
  return m.solveMeasured(v_W, q_WB, t0);
}

vpColVector vpServoNMPC::computeControlLawFromBearing(const vpColVector &n_C, double r, const vpColVector &v_W,
                                                      const vpQuaternionVector &q_WB)
{
  const auto t0 = std::chrono::steady_clock::now();
  Impl &m = *m_impl;
  m.solver.setState(n_C, r, v_W, q_WB); // validates everything before touching the task state
  return m.solveMeasured(v_W, q_WB, t0);
}

vpColVector vpServoNMPC::computeControlLawWithoutMeasurement(const vpColVector &v_W, const vpQuaternionVector &q_WB)
{
  const auto t0 = std::chrono::steady_clock::now();
  Impl &m = *m_impl;
  const auto [v, R] = m.beginWithoutMeasurement(v_W, q_WB);
  if (!m.solver.hasPlan())
    return m.issueHover(R, v, "no measurement yet", t0);
  const double dt = m.cfg().dt;
  m.outage += dt;
  m.summary.outageDuration = m.outage;
  // Relative position propagated with the measured velocity (trapezoid); the solver re-derives the feature with the
  // new attitude.
  vpColVector p(3);
  for (unsigned int i = 0; i < 3; ++i)
    p[i] = m.rho[i] + (m.nextTargetStep[i] - dt * 0.5 * (m.vPrev[i] + v[static_cast<int>(i)]));
  const bool timedOut = m.outage > m.cfg().outageTimeout + 1e-9;
  if (timedOut || !m.solver.setStateFromRelativePosition(p, v_W, q_WB)) {
    for (unsigned int i = 0; i < 3; ++i) {
      m.rho[i] = p[i];
      m.vPrev[i] = v[static_cast<int>(i)];
    }
    return m.issueHover(R, v, "measurement outage longer than the timeout: safe hover (braking to rest)", t0);
  }
  m.rememberState();
  vpColVector u;
  if (m.cfg().outageMode == vpServoNMPCConfig::OUTAGE_REPLAY) {
    m.solver.advancePlan();
    m.summary.status = vpServoNMPCSummary::STATUS_OUTAGE_REPLAY;
    u = m.issue(m.firstInput());
  } else {
    u = m.solveAndIssue(R, vpServoNMPCSummary::STATUS_OUTAGE_PROPAGATED);
  }
  m.summary.outageDuration = m.outage;
  m.summary.solveTime = seconds(t0);
  return u;
}

vpColVector vpServoNMPC::computeControlLawFromPrediction(const vpColVector &n_C, double r, const vpColVector &v_W,
                                                         const vpQuaternionVector &q_WB)
{
  const auto t0 = std::chrono::steady_clock::now();
  Impl &m = *m_impl;
  if (!m.solver.hasPlan() || m.outage + m.cfg().dt > m.cfg().outageTimeout + 1e-9) {
    const auto [v, R] = m.beginWithoutMeasurement(v_W, q_WB);
    if (!m.solver.hasPlan())
      return m.issueHover(R, v, "no measurement yet", t0);
    m.outage += m.cfg().dt;
    m.summary.outageDuration = m.outage;
    return m.issueHover(R, v, "measurement outage longer than the timeout: safe hover (braking to rest)", t0);
  }
  m.solver.setState(n_C, r, v_W, q_WB); // validates everything before touching the task state
  return m.solveFromState(v_W, q_WB, t0, m.outage + m.cfg().dt, vpServoNMPCSummary::STATUS_OUTAGE_PROPAGATED);
}

vpColVector vpServoNMPC::computeSafeHover(const vpColVector &v_W, const vpQuaternionVector &q_WB)
{
  const auto t0 = std::chrono::steady_clock::now();
  Impl &m = *m_impl;
  const auto [v, R] = m.beginWithoutMeasurement(v_W, q_WB);
  return m.issueHover(R, v, "safe hover requested (braking to rest)", t0);
}

void vpServoNMPC::reset()
{
  m_impl->solver.reset();
  m_impl->outage = 0;
  m_impl->resetObservation();
  m_impl->summary = vpServoNMPCSummary();
}

const vpNMPCPlan &vpServoNMPC::getPlan() const
{
  return m_impl->solver.getPlan();
}

const vpNMPCSolver &vpServoNMPC::getSolver() const
{
  return m_impl->solver;
}

vpMatrix vpServoNMPC::getPredictedStates() const
{
  return m_impl->solver.getPlan().getStates();
}

vpMatrix vpServoNMPC::getPredictedRelativePositions() const
{
  return m_impl->solver.getPlan().getRelativePositions();
}

vpMatrix vpServoNMPC::getPredictedInputs() const
{
  return m_impl->solver.getControls();
}

const vpServoNMPCSummary &vpServoNMPC::getLastSolveSummary() const
{
  return m_impl->summary;
}

vpServoNMPCSummary::vpStatus vpServoNMPC::getLastSolveStatus() const
{
  return m_impl->summary.status;
}
