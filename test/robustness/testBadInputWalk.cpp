/*
 * Walk over the public setters and control-law entry points of vpSphereSO3, vpFeatureSphereSO3 and vpServoNMPC
 * with non-finite and out-of-range input. Each bad call must throw a vpException-derived exception, leave the
 * object's observable state unchanged, and the next valid call must behave exactly as if the bad call never
 * happened (compared with a twin object that never saw it). Finite but extreme input (1e200, 1e-200) must either be
 * rejected the same way or produce finite output.
 */
#include "robustnessHelpers.h"

#include <visp3/core/vpException.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpPoint.h>
#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/sphere/vpSphereSO3.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <gtest/gtest.h>

#include <functional>
#include <sstream>
#include <string>
#include <vector>

using namespace robust;

namespace {
struct BadCall
{
  std::string name;
  std::function<void()> call;
};

bool finiteSphere(const vpSphereSO3 &q)
{
  const vpColVector n = q.bearing();
  return allFinite(n) && std::abs(n.frobeniusNorm() - 1.0) < 1e-9 && allFinite(q.tangentBasis());
}

std::string featureState(const vpFeatureSphereSO3 &s)
{
  std::ostringstream o;
  o.precision(17);
  const vpColVector v = const_cast<vpFeatureSphereSO3 &>(s).get_s();
  const vpQuaternionVector q = s.getSphereElement().quaternion();
  o << v.t() << " | " << q.t() << " | " << s.getRange();
  return o.str();
}
} // namespace

// ---------------------------------------------------------------- vpSphereSO3 (value type: factories, boxplus)
TEST(BadInputWalk, SphereSO3FactoriesRejectNonFinite)
{
  const vpSphereSO3 good = vpSphereSO3::fromBearing(vec(0.2, -0.1, 1.0));
  vpSphereSO3 target = good;
  vpRotationMatrix Rnan;
  Rnan[0][0] = kNaN;
  // (A camera with px = 0 cannot even be built: vpCameraParameters throws itself.)
  vpCameraParameters camNaN;
  camNaN.initPersProjWithoutDistortion(kNaN, 376, 376, 240);
  const std::vector<BadCall> calls = {
      {"quaternion NaN", [&] { target = vpSphereSO3(vpQuaternionVector(kNaN, 0, 0, 1)); }},
      {"quaternion inf", [&] { target = vpSphereSO3(vpQuaternionVector(0, kInf, 0, 1)); }},
      {"quaternion zero", [&] { target = vpSphereSO3(vpQuaternionVector(0, 0, 0, 0)); }},
      {"rotation NaN", [&] { target = vpSphereSO3(Rnan); }},
      {"fromBearing NaN", [&] { target = vpSphereSO3::fromBearing(vec(kNaN, 0, 1)); }},
      {"fromBearing inf", [&] { target = vpSphereSO3::fromBearing(vec(0, 0, kInf)); }},
      {"fromBearing zero", [&] { target = vpSphereSO3::fromBearing(vec(0, 0, 0)); }},
      {"fromBearing size 2",
       [&] {
         target = vpSphereSO3::fromBearing(vpColVector({0.0, 1.0}));
       }},
      {"fromImagePoint NaN", [&] { target = vpSphereSO3::fromImagePoint(kNaN, 0); }},
      {"fromImagePoint inf", [&] { target = vpSphereSO3::fromImagePoint(0, -kInf); }},
      {"fromPixel NaN", [&] { target = vpSphereSO3::fromPixel(vpImagePoint(kNaN, 3), vpCameraParameters()); }},
      {"fromPixel px NaN", [&] { target = vpSphereSO3::fromPixel(vpImagePoint(10, 3), camNaN); }},
      {"boxplus NaN",
       [&] {
         target = good.boxplus(vpColVector({kNaN, 0.0}));
       }},
      {"boxplus inf",
       [&] {
         target = good.boxplus(vpColVector({0.0, kInf}));
       }},
      {"boxplus size 3", [&] { target = good.boxplus(vec(0, 0, 0)); }},
  };
  for (const BadCall &c : calls) {
    EXPECT_THROW(c.call(), vpException) << c.name;
    EXPECT_EQ(target.quaternion().t(), good.quaternion().t()) << c.name;
  }
  // Still usable.
  EXPECT_TRUE(finiteSphere(target.boxplus(vpColVector({0.1, 0.2}))));
}

TEST(BadInputWalk, SphereSO3ExtremeFiniteInputGivesFiniteElements)
{
  const vpSphereSO3 good = vpSphereSO3::fromBearing(vec(0.2, -0.1, 1.0));
  const std::vector<std::pair<std::string, std::function<vpSphereSO3()>>> calls = {
      {"quaternion 1e200", [] { return vpSphereSO3(vpQuaternionVector(1e200, 0, 0, 1)); }},
      {"quaternion 1e-200", [] { return vpSphereSO3(vpQuaternionVector(1e-200, 0, 0, 1e-200)); }},
      {"fromBearing 1e200", [] { return vpSphereSO3::fromBearing(vec(1e200, 1e200, 1e200)); }},
      {"fromBearing 1e-200", [] { return vpSphereSO3::fromBearing(vec(1e-200, 0, 1e-200)); }},
      {"fromBearing -e_z", [] { return vpSphereSO3::fromBearing(vec(0, 0, -1)); }},
      {"fromImagePoint 1e200", [] { return vpSphereSO3::fromImagePoint(1e200, -1e200); }},
      {"boxplus 1e150",
       [good] {
         return good.boxplus(vpColVector({1e150, 0.0}));
       }},
      {"boxplus 1e-300",
       [good] {
         return good.boxplus(vpColVector({1e-300, 0.0}));
       }},
  };
  for (const auto &c : calls) {
    try {
      const vpSphereSO3 q = c.second();
      EXPECT_TRUE(finiteSphere(q)) << c.first << ": " << q;
    } catch (const vpException &) {
      SUCCEED(); // rejected cleanly
    }
  }
}

// Regression (found here, fixed in visp_sphere 6d59205): boxplus with a finite tangent vector whose squared norm
// overflows used to return a NaN element (angle = w.norm() = inf in expSO3()).
TEST(BadInputWalk, SphereSO3BoxplusOverflowingTangentVector)
{
  const vpSphereSO3 good = vpSphereSO3::fromBearing(vec(0.2, -0.1, 1.0));
  try {
    const vpSphereSO3 q = good.boxplus(vpColVector({1e200, 1e200}));
    EXPECT_TRUE(finiteSphere(q)) << q;
  } catch (const vpException &) {
    SUCCEED();
  }
}

// ---------------------------------------------------------------- vpFeatureSphereSO3
TEST(BadInputWalk, FeatureSphereSO3BuildersRejectBadInputAndKeepState)
{
  vpPoint Pnan, Pzero;
  Pnan.set_X(kNaN);
  Pnan.set_Y(0);
  Pnan.set_Z(1);
  Pzero.set_X(0);
  Pzero.set_Y(0);
  Pzero.set_Z(0);
  const vpSphereSO3 q = vpSphereSO3::fromBearing(vec(0, 0.3, 1));
  vpFeatureSphereSO3 s, twin;
  s.buildFrom(vec(0.1, -0.2, 1.0), 2.5);
  twin.buildFrom(vec(0.1, -0.2, 1.0), 2.5);
  vpFeaturePoint notSphere;
  vpCameraParameters camNaN;
  camNaN.initPersProjWithoutDistortion(kNaN, 376, 376, 240);
  const std::vector<BadCall> calls = {
      {"buildFrom(P) NaN", [&] { s.buildFrom(Pnan); }},
      {"buildFrom(P) zero", [&] { s.buildFrom(Pzero); }},
      {"buildFrom(x,y,Z) x NaN", [&] { s.buildFrom(kNaN, 0.0, 1.0); }},
      {"buildFrom(x,y,Z) y inf", [&] { s.buildFrom(0.0, kInf, 1.0); }},
      {"buildFrom(x,y,Z) Z = 0", [&] { s.buildFrom(0.0, 0.0, 0.0); }},
      {"buildFrom(x,y,Z) Z < 0", [&] { s.buildFrom(0.0, 0.0, -1.0); }},
      {"buildFrom(x,y,Z) Z inf", [&] { s.buildFrom(0.0, 0.0, kInf); }},
      {"buildFrom(n,r) n NaN", [&] { s.buildFrom(vec(kNaN, 0, 1), 1.0); }},
      {"buildFrom(n,r) n inf", [&] { s.buildFrom(vec(kInf, 0, 1), 1.0); }},
      {"buildFrom(n,r) n zero", [&] { s.buildFrom(vec(0, 0, 0), 1.0); }},
      {"buildFrom(n,r) n size 2",
       [&] {
         s.buildFrom(vpColVector({0.0, 1.0}), 1.0);
       }},
      {"buildFrom(n,r) r = 0", [&] { s.buildFrom(vec(0, 0, 1), 0.0); }},
      {"buildFrom(n,r) r < 0", [&] { s.buildFrom(vec(0, 0, 1), -2.0); }},
      {"buildFrom(n,r) r NaN", [&] { s.buildFrom(vec(0, 0, 1), kNaN); }},
      {"buildFrom(n,r) r inf", [&] { s.buildFrom(vec(0, 0, 1), kInf); }},
      {"buildFrom(q,r) r NaN", [&] { s.buildFrom(q, kNaN); }},
      {"buildFrom(q,r) r = 0", [&] { s.buildFrom(q, 0.0); }},
      {"buildFrom(ip,cam,r) ip NaN", [&] { s.buildFrom(vpImagePoint(kNaN, 1), vpCameraParameters(), 1.0); }},
      {"buildFrom(ip,cam,r) r < 0", [&] { s.buildFrom(vpImagePoint(10, 1), vpCameraParameters(), -1.0); }},
      {"buildFrom(ip,cam,r) px NaN", [&] { s.buildFrom(vpImagePoint(10, 1), camNaN, 1.0); }},
      {"error(non-sphere s*)", [&] { s.error(notSphere); }},
  };
  const std::string ref = featureState(s);
  for (const BadCall &c : calls) {
    EXPECT_THROW(c.call(), vpException) << c.name;
    EXPECT_EQ(featureState(s), ref) << c.name;
  }
  // The next valid call behaves as on a feature that never saw the bad calls.
  s.buildFrom(vec(-0.3, 0.1, 1.0), 1.7);
  twin.buildFrom(vec(-0.3, 0.1, 1.0), 1.7);
  EXPECT_EQ(featureState(s), featureState(twin));
  vpFeatureSphereSO3 sStar;
  sStar.buildFrom(vec(0, 0, 1), 1.0);
  const vpColVector e = s.error(sStar), eTwin = twin.error(sStar);
  const vpMatrix L = s.interaction(), LTwin = twin.interaction();
  ASSERT_TRUE(allFinite(e));
  ASSERT_TRUE(allFinite(L));
  for (unsigned i = 0; i < e.size(); ++i)
    EXPECT_EQ(e[i], eTwin[i]);
  EXPECT_EQ((L - LTwin).frobeniusNorm(), 0.0);
}

TEST(BadInputWalk, FeatureSphereSO3ExtremeFiniteInputGivesFiniteFeature)
{
  const std::vector<std::pair<std::string, std::function<void(vpFeatureSphereSO3 &)>>> calls = {
      {"bearing 1e200", [](vpFeatureSphereSO3 &s) { s.buildFrom(vec(1e200, -1e200, 1e200), 1.0); }},
      {"bearing 1e-200", [](vpFeatureSphereSO3 &s) { s.buildFrom(vec(1e-200, 0, 1e-200), 1.0); }},
      {"range 1e300", [](vpFeatureSphereSO3 &s) { s.buildFrom(vec(0, 0, 1), 1e300); }},
      {"range 1e-300", [](vpFeatureSphereSO3 &s) { s.buildFrom(vec(0, 0, 1), 1e-300); }},
      {"x,y 1e200", [](vpFeatureSphereSO3 &s) { s.buildFrom(1e200, 1e200, 1.0); }},
      {"Z 1e300", [](vpFeatureSphereSO3 &s) { s.buildFrom(0.5, 0.5, 1e300); }},
  };
  for (const auto &c : calls) {
    vpFeatureSphereSO3 s;
    try {
      c.second(s);
    } catch (const vpException &) {
      continue; // rejected cleanly
    }
    EXPECT_TRUE(allFinite(s.getBearing())) << c.first;
    EXPECT_TRUE(std::isfinite(s.getRange()) && s.getRange() > 0) << c.first;
    EXPECT_TRUE(allFinite(s.interaction())) << c.first;
    vpFeatureSphereSO3 sStar;
    EXPECT_TRUE(allFinite(s.error(sStar))) << c.first;
  }
}

// ---------------------------------------------------------------- vpServoNMPC
namespace {
vpServoNMPCConfig walkConfig()
{
  vpServoNMPCConfig cfg;
  cfg.horizon = 10;
  cfg.maxSolveTime = 10.0; // no wall-time cap: the twin comparison must be deterministic (sanitizer builds are slow)
  return cfg;
}

std::string nmpcState(const vpServoNMPC &t)
{
  const vpServoNMPCConfig &c = t.getConfig();
  std::ostringstream o;
  o.precision(17);
  o << c.horizon << ' ' << c.dt << ' ' << c.cam.get_px() << ' ' << c.cam.get_py() << ' ' << c.cam.get_u0() << ' '
    << c.cam.get_v0() << ' ' << c.boundUMin << ' ' << c.boundUMax << ' ' << c.boundVMin << ' ' << c.boundVMax << ' '
    << c.p_BC.t() << ' ' << vpColVector(vpQuaternionVector(c.R_BC)).t() << ' ' << c.weightPosition.t() << ' '
    << c.weightVelocity.t() << ' ' << c.weightTilt << ' ' << c.weightPerception << ' ' << c.weightThrust << ' '
    << c.weightRates.t() << ' ' << c.weightVisibility << ' ' << c.weightTtc << ' ' << c.weightDistance << ' '
    << c.terminalWeight << ' ' << c.constraint << ' ' << c.visibility << ' ' << c.tcMin << ' ' << c.distanceMin << ' '
    << c.thrustMin << ' ' << c.thrustMax << ' ' << c.rateXYMax << ' ' << c.rateZMax << ' ' << c.maxIterations << ' '
    << c.maxSolveTime << ' ' << c.outageMode << ' ' << c.outageTimeout << ' ' << c.desiredRelativePosition.t() << " | "
    << t.getPredictedInputs() << " | " << t.getPredictedStates() << " | " << t.getLastSolveStatus();
  return o.str();
}

vpFeatureSphereSO3 feature(double dy)
{
  vpColVector n;
  double r;
  trueFeature(vec(8, 1 + dy, 1.5), vec(0, 0, 1), attitude(0, 0, 0), vec(0.1, 0, 0), n, r);
  vpFeatureSphereSO3 s;
  s.buildFrom(n, r);
  return s;
}

using TaskCall = std::function<void(vpServoNMPC &)>;

// Applies \e bad to a task after one valid solve and checks: vpException, unchanged observable state, and the next
// valid solve equal to the one of a twin task that never saw the bad call.
void checkRejected(const std::string &name, const TaskCall &bad, const TaskCall &before = TaskCall())
{
  SCOPED_TRACE(name);
  vpServoNMPC task(walkConfig()), twin(walkConfig());
  for (vpServoNMPC *t : {&task, &twin}) {
    if (before)
      before(*t);
    t->setTargetVelocity(vec(0.5, 0, 0));
    t->computeControlLaw(feature(0), vec(0.2, 0, 0), attitude(0, 0, 0));
  }
  const std::string ref = nmpcState(task);
  EXPECT_THROW(bad(task), vpException);
  EXPECT_EQ(nmpcState(task), ref);
  const vpColVector u = task.computeControlLaw(feature(0.05), vec(0.3, 0, 0), attitude(0.01, 0, 0));
  const vpColVector uTwin = twin.computeControlLaw(feature(0.05), vec(0.3, 0, 0), attitude(0.01, 0, 0));
  ASSERT_TRUE(allFinite(u));
  for (unsigned i = 0; i < 4; ++i)
    EXPECT_NEAR(u[i], uTwin[i], 1e-12) << "input " << i;
  EXPECT_EQ(nmpcState(task), nmpcState(twin));
}
} // namespace

TEST(BadInputWalk, NMPCConfigSettersRejectBadInput)
{
  auto cfgWith = [](const std::function<void(vpServoNMPCConfig &)> &f) {
    return [f](vpServoNMPC &t) {
      vpServoNMPCConfig c = t.getConfig();
      f(c);
      t.setConfig(c);
    };
  };
  vpRotationMatrix Rnan = R_BC();
  Rnan[1][1] = kNaN;
  const std::vector<std::pair<std::string, TaskCall>> calls = {
      {"setConfig horizon 0", cfgWith([](vpServoNMPCConfig &c) { c.horizon = 0; })},
      {"setConfig dt NaN", cfgWith([](vpServoNMPCConfig &c) { c.dt = kNaN; })},
      {"setConfig terminalWeight -1", cfgWith([](vpServoNMPCConfig &c) { c.terminalWeight = -1; })},
      {"setConfig maxIterations 0", cfgWith([](vpServoNMPCConfig &c) { c.maxIterations = 0; })},
      {"setConfig maxSolveTime inf", cfgWith([](vpServoNMPCConfig &c) { c.maxSolveTime = kInf; })},
      {"setConfig outageTimeout NaN", cfgWith([](vpServoNMPCConfig &c) { c.outageTimeout = kNaN; })},
      {"setConfig p* NaN", cfgWith([](vpServoNMPCConfig &c) { c.desiredRelativePosition[1] = kNaN; })},
      {"setCameraExtrinsics p_BC NaN", [](vpServoNMPC &t) { t.setCameraExtrinsics(vec(kNaN, 0, 0), R_BC()); }},
      {"setCameraExtrinsics p_BC size 2",
       [](vpServoNMPC &t) {
         t.setCameraExtrinsics(vpColVector({0.1, 0.0}), R_BC());
       }},
      {"setCameraExtrinsics R_BC NaN", [Rnan](vpServoNMPC &t) { t.setCameraExtrinsics(vec(0.1, 0, 0), Rnan); }},
      {"setCameraParameters px NaN",
       [](vpServoNMPC &t) {
         vpCameraParameters c;
         c.initPersProjWithoutDistortion(kNaN, 376, 376, 240);
         t.setCameraParameters(c);
       }},
      {"setCameraParameters u0 inf",
       [](vpServoNMPC &t) {
         vpCameraParameters c;
         c.initPersProjWithoutDistortion(376, 376, kInf, 240);
         t.setCameraParameters(c);
       }},
      {"setImageBound NaN", [](vpServoNMPC &t) { t.setImageBound(kNaN, 600, 50, 400); }},
      {"setImageBound empty", [](vpServoNMPC &t) { t.setImageBound(500, 400, 50, 400); }},
      {"setImageBound inf", [](vpServoNMPC &t) { t.setImageBound(100, 600, -kInf, 400); }},
      {"setHorizon N = 0", [](vpServoNMPC &t) { t.setHorizon(0, 0.05); }},
      {"setHorizon dt = 0", [](vpServoNMPC &t) { t.setHorizon(10, 0.0); }},
      {"setHorizon dt < 0", [](vpServoNMPC &t) { t.setHorizon(10, -0.05); }},
      {"setHorizon dt NaN", [](vpServoNMPC &t) { t.setHorizon(10, kNaN); }},
      {"setLimits NaN", [](vpServoNMPC &t) { t.setLimits(kNaN, 20, 6, 2); }},
      {"setLimits min > max", [](vpServoNMPC &t) { t.setLimits(15, 10, 6, 2); }},
      {"setLimits rate < 0", [](vpServoNMPC &t) { t.setLimits(2, 20, -1, 2); }},
      {"setLimits rate inf", [](vpServoNMPC &t) { t.setLimits(2, 20, 6, kInf); }},
      {"setWeights Qp NaN", [](vpServoNMPC &t) { t.setWeights(vec(kNaN, 1, 1), vec(1, 1, 1), 1, 1, 1, vec(1, 1, 1)); }},
      {"setWeights Qv size 2",
       [](vpServoNMPC &t) {
         t.setWeights(vec(1, 1, 1), vpColVector({1.0, 1.0}), 1, 1, 1, vec(1, 1, 1));
       }},
      {"setWeights tilt < 0", [](vpServoNMPC &t) { t.setWeights(vec(1, 1, 1), vec(1, 1, 1), -1, 1, 1, vec(1, 1, 1)); }},
      {"setWeights perception inf",
       [](vpServoNMPC &t) { t.setWeights(vec(1, 1, 1), vec(1, 1, 1), 1, kInf, 1, vec(1, 1, 1)); }},
      {"setWeights thrust NaN",
       [](vpServoNMPC &t) { t.setWeights(vec(1, 1, 1), vec(1, 1, 1), 1, 1, kNaN, vec(1, 1, 1)); }},
      {"setWeights rates < 0",
       [](vpServoNMPC &t) { t.setWeights(vec(1, 1, 1), vec(1, 1, 1), 1, 1, 1, vec(1, -1, 1)); }},
      {"setPenaltyWeights NaN", [](vpServoNMPC &t) { t.setPenaltyWeights(kNaN, 1, 1); }},
      {"setPenaltyWeights < 0", [](vpServoNMPC &t) { t.setPenaltyWeights(1, -1, 1); }},
      {"setPenaltyWeights inf", [](vpServoNMPC &t) { t.setPenaltyWeights(1, 1, kInf); }},
      {"setConstraint TTC NaN", [](vpServoNMPC &t) { t.setConstraint(vpServoNMPCConfig::CONSTRAINT_TTC, kNaN); }},
      {"setConstraint TTC 0", [](vpServoNMPC &t) { t.setConstraint(vpServoNMPCConfig::CONSTRAINT_TTC, 0.0); }},
      {"setConstraint distance < 0",
       [](vpServoNMPC &t) { t.setConstraint(vpServoNMPCConfig::CONSTRAINT_DISTANCE, -1.0); }},
      {"setDesiredRelativePosition NaN", [](vpServoNMPC &t) { t.setDesiredRelativePosition(vec(2, kNaN, 0)); }},
      {"setDesiredRelativePosition size 2",
       [](vpServoNMPC &t) {
         t.setDesiredRelativePosition(vpColVector({2.0, 0.0}));
       }},
      {"setDesiredRelativePositionHorizon NaN",
       [](vpServoNMPC &t) {
         vpMatrix P(t.getConfig().horizon, 3, 1.0);
         P[3][1] = kNaN;
         t.setDesiredRelativePositionHorizon(P);
       }},
      {"setDesiredRelativePositionHorizon wrong rows",
       [](vpServoNMPC &t) { t.setDesiredRelativePositionHorizon(vpMatrix(t.getConfig().horizon + 1, 3, 1.0)); }},
      {"setTargetVelocity NaN", [](vpServoNMPC &t) { t.setTargetVelocity(vec(kNaN, 0, 0)); }},
      {"setTargetVelocity inf", [](vpServoNMPC &t) { t.setTargetVelocity(vec(0, kInf, 0)); }},
      {"setTargetVelocity size 4", [](vpServoNMPC &t) { t.setTargetVelocity(vpColVector(4, 0.0)); }},
  };
  for (const auto &c : calls)
    checkRejected(c.first, c.second);
}

TEST(BadInputWalk, NMPCControlLawRejectsBadInput)
{
  const vpQuaternionVector q0 = attitude(0, 0, 0);
  const std::vector<std::pair<std::string, TaskCall>> calls = {
      {"computeControlLaw(s) v_W NaN",
       [](vpServoNMPC &t) { t.computeControlLaw(feature(0), vec(kNaN, 0, 0), attitude(0, 0, 0)); }},
      {"computeControlLaw(s) v_W size 2",
       [](vpServoNMPC &t) {
         t.computeControlLaw(feature(0), vpColVector({0.0, 0.0}), attitude(0, 0, 0));
       }},
      {"computeControlLaw(s) q NaN",
       [](vpServoNMPC &t) { t.computeControlLaw(feature(0), vec(0, 0, 0), vpQuaternionVector(kNaN, 0, 0, 1)); }},
      {"computeControlLaw(s) q not unit",
       [](vpServoNMPC &t) { t.computeControlLaw(feature(0), vec(0, 0, 0), vpQuaternionVector(0, 0, 0, 2)); }},
      {"computeControlLaw(s) q zero",
       [](vpServoNMPC &t) { t.computeControlLaw(feature(0), vec(0, 0, 0), vpQuaternionVector(0, 0, 0, 0)); }},
      {"computeControlLaw(s, r) r NaN",
       [q0](vpServoNMPC &t) { t.computeControlLaw(feature(0), kNaN, vec(0, 0, 0), q0); }},
      {"computeControlLaw(s, r) r = 0",
       [q0](vpServoNMPC &t) { t.computeControlLaw(feature(0), 0.0, vec(0, 0, 0), q0); }},
      {"computeControlLaw(s, r) r < 0",
       [q0](vpServoNMPC &t) { t.computeControlLaw(feature(0), -3.0, vec(0, 0, 0), q0); }},
      {"computeControlLaw(s, r) r inf",
       [q0](vpServoNMPC &t) { t.computeControlLaw(feature(0), kInf, vec(0, 0, 0), q0); }},
      {"computeControlLawFromBearing n NaN",
       [q0](vpServoNMPC &t) { t.computeControlLawFromBearing(vec(kNaN, 0, 1), 2.0, vec(0, 0, 0), q0); }},
      {"computeControlLawFromBearing n zero",
       [q0](vpServoNMPC &t) { t.computeControlLawFromBearing(vec(0, 0, 0), 2.0, vec(0, 0, 0), q0); }},
      {"computeControlLawFromBearing n size 2",
       [q0](vpServoNMPC &t) {
         t.computeControlLawFromBearing(vpColVector({0.0, 1.0}), 2.0, vec(0, 0, 0), q0);
       }},
      {"computeControlLaw(outage) v_W inf",
       [q0](vpServoNMPC &t) { t.computeControlLawWithoutMeasurement(vec(0, kInf, 0), q0); }},
      {"computeControlLaw(outage) q not unit",
       [](vpServoNMPC &t) { t.computeControlLawWithoutMeasurement(vec(0, 0, 0), vpQuaternionVector(0.5, 0, 0, 0.5)); }},
  };
  for (const auto &c : calls)
    checkRejected(c.first, c.second);
}

// Out-of-range enumerators (e.g. a value cast from a config file) must be rejected too, not silently mapped.
// Found by this walk: vpServoNMPCConfig::validate() used to map unknown enumerators silently to NONE/OFF (fixed).
TEST(BadInputWalk, NMPCRejectsOutOfRangeEnumerators)
{
  checkRejected("setVisibility(42)",
                [](vpServoNMPC &t) { t.setVisibility(static_cast<vpServoNMPCConfig::vpVisibilityType>(42)); });
  checkRejected("setConstraint(42)",
                [](vpServoNMPC &t) { t.setConstraint(static_cast<vpServoNMPCConfig::vpConstraintType>(42), 1.0); });
  checkRejected("outageMode 42", [](vpServoNMPC &t) {
    vpServoNMPCConfig c = t.getConfig();
    c.outageMode = static_cast<vpServoNMPCConfig::vpOutageMode>(42);
    t.setConfig(c);
  });
}

// BUG (visp_nmpc, reported; found by the fuzzer): inputs that computeControlLaw accepts give a finite command but a
// non-finite predicted trajectory (getPredictedStates). Huge velocity: the rollout overflows. A tiny range
// (1.25e-149, after a previous solve; reproducer test/fuzz/corpus/known_nmpc_tiny_range_prediction, replay with
// -DVISPNMPC_FUZZ_REPORT_KNOWN_BUGS) gives NaN predicted feature quaternions: the bearing re-derived from the relative
// position in Impl::updatePrediction() (modules/nmpc/src/vpServoNMPC.cpp) is 0/0 below the precision of p_BC. Fixed:
// such input is rejected (|v| > 1e3 m/s, r outside [1e-6, 1e6] m) and the prediction stays finite.
namespace {
void expectFinitePredictionOrRejection(const vpColVector &n, double r, const vpColVector &v)
{
  vpServoNMPC task(walkConfig());
  try {
    const vpColVector u = task.computeControlLawFromBearing(n, r, v, attitude(0, 0, 0));
    EXPECT_TRUE(allFinite(u));
  } catch (const vpException &) {
    return;
  }
  EXPECT_TRUE(allFinite(task.getPredictedStates())) << task.getPredictedStates();
  EXPECT_TRUE(allFinite(task.getPredictedRelativePositions()));
}
} // namespace

TEST(BadInputWalk, NMPCPredictionFiniteForHugeVelocity)
{
  expectFinitePredictionOrRejection(vec(0, 0, 1), 3.0, vec(14, 8, -1.6e184));
}

// Regression (found by the fuzzer, fixed in visp_sphere 6d59205): a range whose inverse overflows (denormal, e.g.
// buildFrom(x, y, Z) with Z = 7.9e-323) used to be accepted, and interaction() then contained inf (1/r terms).
TEST(BadInputWalk, FeatureSphereSO3DenormalRange)
{
  for (double r : {4.9e-324, 7.9e-323, 1e-310}) {
    vpFeatureSphereSO3 s;
    try {
      s.buildFrom(vec(0.1, 0.2, 1.0), r);
    } catch (const vpException &) {
      continue;
    }
    EXPECT_TRUE(allFinite(s.interaction())) << "r = " << r;
  }
}
