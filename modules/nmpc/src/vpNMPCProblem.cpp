/*
 * The optimal control problem of vpNMPCSolver from its public configuration (vpNMPCProblem.h).
 * GPL-2.0-or-later.
 */
#include "vpNMPCProblem.h"

#include <visp3/nmpc/vpServoNMPCConfig.h>

#include <algorithm>
#include <cmath>

namespace vpNMPCInternal {
OcpProblem problemFromConfig(const vpServoNMPCConfig &c)
{
  OcpProblem s;
  s.N = static_cast<int>(c.horizon);
  s.model.dt = c.dt;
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
  s.sSafety = std::sqrt(c.weightSafetyDistance);
  s.safetyMargin = c.safetyDistanceMargin;
  s.pRef.assign(c.horizon,
                Vec3(c.desiredRelativePosition[0], c.desiredRelativePosition[1], c.desiredRelativePosition[2]));
  s.uMin = Vec4(c.thrustMin, -c.rateXYMax, -c.rateXYMax, -c.rateZMax);
  s.uMax = Vec4(c.thrustMax, c.rateXYMax, c.rateXYMax, c.rateZMax);
  return s;
}

void setDisturbance(OcpProblem &s, const Vec3 &a)
{
  s.model.g = Vec3(0, 0, -vpStandardGravity) + a;
  s.cHover = (-s.model.g).norm();
}

void updateFeedForward(OcpProblem &s, bool follow)
{
  s.tiltRefT.clear();
  s.thrustRef.clear();
  const int N = s.N;
  if (!follow || s.targetVel.size() != static_cast<size_t>(N + 1))
    return;
  const double maxTilt = 0.5 * s.tiltMax;
  const std::vector<Vec3> &targetVel = s.targetVel;
  auto force = [&](int j) { // specific force matching the target's acceleration over step j -> j+1
    Vec3 f = (targetVel[static_cast<size_t>(j + 1)] - targetVel[static_cast<size_t>(j)]) / s.model.dt - s.model.g;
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
    s.thrustRef[static_cast<size_t>(k - 1)] = std::min(std::max(force(k - 1).norm(), s.uMin[0]), s.uMax[0]);
  }
}

void retimeTargetPrediction(const std::vector<Vec3> &d, const std::vector<Vec3> &v, double a, std::vector<Vec3> &steps,
                            std::vector<Vec3> &vel, Vec3 &delayStep)
{
  const unsigned int N = static_cast<unsigned int>(d.size()) - 1;
  auto at = [N](const std::vector<Vec3> &y, double x) {
    const unsigned int k = std::min(static_cast<unsigned int>(x), N - 1);
    return Vec3(y[k] + (x - k) * (y[k + 1] - y[k]));
  };
  std::vector<Vec3> pos(N + 1);
  vel.resize(N + 1);
  for (unsigned int k = 0; k <= N; ++k) {
    pos[k] = a > 0 ? at(d, k + a) : d[k];
    vel[k] = a > 0 ? at(v, k + a) : v[k];
  }
  steps.resize(N);
  for (unsigned int k = 0; k < N; ++k)
    steps[k] = pos[k + 1] - pos[k];
  delayStep = pos[0] - d[0];
}
} // namespace vpNMPCInternal
