// Per-stage target prediction of vpServoNMPC (setTargetPrediction) against independent truths: superposition of the
// relative-position kinematics, the constant-velocity special case, and the closed loop against a truth plant whose
// target accelerates.
#include "../../../apps/nmpc-closed-loop/nmpcClosedLoop.h"
#include "nmpcSolverParam.h"
#include "vpNMPCModel.h"
#include "vpNMPCOcp.h"

#include <gtest/gtest.h>
#include <visp3/vs/vpServoException.h>

#include <cmath>
#include <iostream>

using namespace vpNMPCInternal;

namespace {
// A target on a circle of radius a (angular rate w) seen from the start: displacement and velocity at time t.
Vec3 circleDisplacement(double t, double a, double w)
{
  return Vec3(a * std::sin(w * t), a * (1 - std::cos(w * t)), 0);
}
Vec3 circleVelocity(double t, double a, double w)
{
  return Vec3(a * w * std::cos(w * t), a * w * std::sin(w * t), 0);
}

vpMatrix circlePrediction(unsigned int N, double dt, double t0, double a, double w)
{
  vpMatrix D(N + 1, 6);
  const Vec3 d0 = circleDisplacement(t0, a, w);
  for (unsigned int k = 0; k <= N; ++k) {
    const Vec3 d = circleDisplacement(t0 + k * dt, a, w) - d0, v = circleVelocity(t0 + k * dt, a, w);
    for (unsigned int j = 0; j < 3; ++j) {
      D[k][j] = d[static_cast<int>(j)];
      D[k][3 + j] = v[static_cast<int>(j)];
    }
  }
  return D;
}

vpMatrix constantPrediction(unsigned int N, double dt, const vpColVector &v)
{
  vpMatrix D(N + 1, 6);
  for (unsigned int k = 0; k <= N; ++k)
    for (unsigned int j = 0; j < 3; ++j) {
      D[k][j] = k * dt * v[j];
      D[k][3 + j] = v[j];
    }
  return D;
}

OcpProblem someSettings(int N)
{
  OcpProblem s;
  s.N = N;
  s.pRef.assign(static_cast<size_t>(N), Vec3(2.1, 0, 0));
  return s;
}

State someState()
{
  State x;
  x.v = Vec3(2.0, 0.3, -0.1);
  x.R = expSO3(Vec3(0.05, -0.2, 0.1));
  x.rho = Vec3(6.0, 0.5, 0.2);
  return x;
}

std::vector<double> someControls(int N)
{
  std::vector<double> U(static_cast<size_t>(4 * N));
  for (int k = 0; k < N; ++k) {
    U[static_cast<size_t>(4 * k)] = vpStandardGravity + 0.3 * std::sin(0.3 * k);
    U[static_cast<size_t>(4 * k + 1)] = 0.2 * std::cos(0.2 * k);
    U[static_cast<size_t>(4 * k + 2)] = -0.3 + 0.05 * k;
    U[static_cast<size_t>(4 * k + 3)] = 0.1;
  }
  return U;
}
} // namespace

TEST(NMPCTargetPredictionOcp, RolloutIsTheStaticRolloutPlusTheTargetDisplacement)
{
  // rho = p_T - p_B: the body trajectory does not depend on the target, so with any target motion the predicted
  // relative position must be the static-target one shifted by the target's displacement, and v, R unchanged.
  const int N = 20;
  OcpProblem s = someSettings(N);
  const double dt = s.model.dt;
  std::vector<Vec3> D(static_cast<size_t>(N + 1));
  for (int k = 0; k <= N; ++k)
    D[static_cast<size_t>(k)] = circleDisplacement(k * dt, 1.5, 2.0) + Vec3(0, 0, 0.3 * k * dt * k * dt);
  s.uMin = Vec4::Constant(-100);
  s.uMax = Vec4::Constant(100);
  OcpSolverOptions o;
  o.maxIterations = 1;
  o.maxTime = 1.0;
  OcpSolver still, moving;
  still.setup(s, o);
  for (int k = 0; k < N; ++k) {
    s.targetStep.push_back(D[static_cast<size_t>(k + 1)] - D[static_cast<size_t>(k)]);
    s.targetVel.push_back(Vec3::Zero()); // not used by the rollout
  }
  s.targetVel.push_back(Vec3::Zero());
  moving.setup(s, o);
  const State x0 = someState();
  const std::vector<double> U = someControls(N);
  std::vector<State> a, b;
  still.rollout(x0, U, a);
  moving.rollout(x0, U, b);
  for (int k = 0; k <= N; ++k) {
    const size_t i = static_cast<size_t>(k);
    EXPECT_LT((b[i].rho - (a[i].rho + D[i])).norm(), 1e-12) << "stage " << k;
    EXPECT_LT((b[i].v - a[i].v).norm(), 1e-15);
    EXPECT_LT((b[i].R - a[i].R).norm(), 1e-15);
  }
}

class NMPCTargetPrediction : public nmpcSolverTest
{
};
NMPC_INSTANTIATE_SOLVERS(NMPCTargetPrediction);

TEST_P(NMPCTargetPrediction, ConstantPredictionFliesLikeAConstantVelocity)
{
  // A per-stage prediction of a constant velocity is the constant-velocity model: same commands, same plan. (The
  // disturbance estimate off: b's estimate would integrate the rounding-level differences of a's commands, which fly
  // the plant.)
  vpServoNMPCConfig cfg = nmpcTestConfig(GetParam());
  cfg.disturbanceTimeConstant = 0;
  vpServoNMPC a(cfg), b(cfg);
  const vpColVector vT{1.5, -0.8, 0.2};
  a.setTargetVelocity(vT);
  b.setTargetPrediction(constantPrediction(cfg.horizon, cfg.dt, vT));
  nmpcTestPlant plant;
  plant.pT = vpColVector{8.0, 1.0, 1.0};
  plant.vT = vT;
  for (int i = 0; i < 30; ++i) {
    vpFeatureSphereSO3 s;
    s.buildFrom(plant.bearing(), plant.range());
    const vpColVector ua = a.computeControlLaw(s, plant.v, plant.q());
    const vpColVector ub = b.computeControlLaw(s, plant.v, plant.q());
    for (unsigned j = 0; j < 4; ++j)
      ASSERT_NEAR(ua[j], ub[j], 1e-6) << "step " << i << " input " << j;
    plant.step(ua, cfg.dt);
  }
  const vpMatrix Pa = a.getPredictedRelativePositions(), Pb = b.getPredictedRelativePositions();
  for (unsigned k = 0; k < Pa.getRows(); ++k)
    for (unsigned j = 0; j < 3; ++j)
      EXPECT_NEAR(Pa[k][j], Pb[k][j], 1e-6);
}

TEST_P(NMPCTargetPrediction, PlanMatchesTheTruthPlantUnderThePredictedTargetMotion)
{
  // Independent truth: the 1 kHz plant flying the planned inputs while its target follows the S path. With the
  // target's true future motion as the prediction, the plan's relative positions must be where the plant puts them.
  vpServoNMPC task(nmpcTestConfig(GetParam()));
  const unsigned N = task.getConfig().horizon;
  const double dt = task.getConfig().dt;
  nmpcTestPlant plant;
  plant.moving = true;
  plant.pT = vpColVector{3.0, 0.0, 1.0};
  plant.p = vpColVector{-0.1, 0.0, 1.0};
  plant.step(vpColVector{vpStandardGravity, 0, 0, 0}, 1.2); // target well into its turn (lateral acceleration)
  const vpMatrix D = plant.futureTargetMotion(N, dt);
  task.setTargetPrediction(D);
  vpFeatureSphereSO3 s;
  s.buildFrom(plant.bearing(), plant.range());
  task.computeControlLaw(s, plant.v, plant.q());
  const vpMatrix P = task.getPredictedRelativePositions(), U = task.getPredictedInputs();
  nmpcTestPlant truth = plant;
  double worst = 0, moved = 0;
  for (unsigned k = 0; k <= N; ++k) {
    const vpColVector rho = truth.pT - truth.p;
    for (unsigned j = 0; j < 3; ++j)
      worst = std::max(worst, std::abs(P[k][j] - rho[j]));
    moved = std::max(moved, std::abs(D[k][1]));
    if (k < N)
      truth.step(vpColVector{U[k][0], U[k][1], U[k][2], U[k][3]}, dt);
  }
  ASSERT_GT(moved, 1.0) << "the target must move laterally over the horizon for the test to mean anything";
  EXPECT_LT(worst, 2e-3) << "largest plan-vs-truth relative-position error (m)";
}

TEST_P(NMPCTargetPrediction, BadPredictionThrowsAndLeavesTheTaskUnchanged)
{
  vpServoNMPCConfig cfg = nmpcTestConfig(GetParam());
  vpServoNMPC task(cfg), ref(cfg);
  const vpMatrix good = circlePrediction(cfg.horizon, cfg.dt, 0, 1, 1);
  task.setTargetPrediction(good);
  ref.setTargetPrediction(good);
  vpMatrix wrongRows(cfg.horizon, 6), wrongCols(cfg.horizon + 1, 3), nan = good, huge = good, fast = good;
  nan[3][1] = std::nan("");
  huge[2][0] = 2e6;
  fast[5][4] = 2e3;
  for (const vpMatrix *bad : {&wrongRows, &wrongCols, &nan, &huge, &fast})
    EXPECT_THROW(task.setTargetPrediction(*bad), vpServoException);
  nmpcTestPlant plant;
  plant.pT = vpColVector{6.0, 0.5, 1.0};
  vpFeatureSphereSO3 s;
  s.buildFrom(plant.bearing(), plant.range());
  const vpColVector u = task.computeControlLaw(s, plant.v, plant.q()),
                    uRef = ref.computeControlLaw(s, plant.v, plant.q());
  for (unsigned j = 0; j < 4; ++j)
    EXPECT_DOUBLE_EQ(u[j], uRef[j]);
}

TEST_P(NMPCTargetPrediction, PredictionOfAnAcceleratingTargetTracksCloser)
{
  // Truth plant, S-path target (lateral acceleration up to ~7 m/s^2): feeding the horizon the target's true future
  // motion must track the standoff better than holding its true current velocity constant over the horizon.
  auto fly = [](bool perStage) {
    vpServoNMPC task(nmpcTestConfig(GetParam()));
    nmpcTestPlant plant;
    plant.moving = true;
    plant.pT = vpColVector{3.0, 0.0, 1.0};
    const double rStar = 3.0, dt = task.getConfig().dt;
    const unsigned N = task.getConfig().horizon;
    plant.p = vpColVector{3.0 - rStar - task.getConfig().p_BC[0], 0.0, 1.0};
    task.setDesiredRelativePosition(vpColVector{rStar + task.getConfig().p_BC[0], 0.0, 0.0});
    const int steps = 300;
    double err = 0;
    int n = 0;
    for (int i = 0; i < steps; ++i) {
      if (perStage) {
        task.setTargetPrediction(plant.futureTargetMotion(N, dt));
      } else {
        task.setTargetVelocity(plant.vT);
      }
      vpFeatureSphereSO3 s;
      s.buildFrom(plant.bearing(), plant.range());
      const vpColVector u = task.computeControlLaw(s, plant.v, plant.q());
      plant.step(u, dt);
      if (i >= steps / 2) {
        err += std::abs(plant.range() - rStar);
        ++n;
      }
    }
    return err / n;
  };
  const double constant = fly(false), perStage = fly(true);
  std::cout << "S path, mean |r - r*| over the second half: constant velocity " << constant << " m, per-stage "
            << perStage << " m" << std::endl;
  EXPECT_LT(perStage, 0.7 * constant);
}

TEST_P(NMPCTargetPrediction, FollowingTheTargetAccelerationKeepsTheStandoff)
{
  // Truth plant, target accelerating sideways and forward at a constant 3 m/s^2 for 2.5 s, its exact future motion
  // given to the horizon. Keeping up needs a steady tilt; with the tilt and thrust references following the target's
  // acceleration it costs nothing, with level references the plan trades standoff for tilt (measured with the
  // default weights: mean |r - r*| 0.17 vs 0.28 m).
  auto fly = [](bool follow) {
    vpServoNMPCConfig cfg = nmpcTestConfig(GetParam());
    cfg.followTargetAcceleration = follow;
    vpServoNMPC task(cfg);
    const double dt = cfg.dt, rStar = 3.0;
    const unsigned N = cfg.horizon;
    const vpColVector a{2.0, 2.2, 0.0}, p0{3.0, 0.0, 1.0};
    auto targetAt = [&](double t, vpColVector &p, vpColVector &v) {
      p = p0 + 0.5 * t * t * a;
      v = t * a;
    };
    nmpcTestPlant plant;
    plant.p = vpColVector{3.0 - rStar - cfg.p_BC[0], 0.0, 1.0};
    task.setDesiredRelativePosition(vpColVector{rStar + cfg.p_BC[0], 0.0, 0.0});
    double err = 0;
    int n = 0;
    const int steps = 50;
    for (int i = 0; i < steps; ++i) {
      const double t = i * dt;
      targetAt(t, plant.pT, plant.vT);
      vpMatrix D(N + 1, 6);
      for (unsigned k = 0; k <= N; ++k) {
        vpColVector p, v;
        targetAt(t + k * dt, p, v);
        for (unsigned j = 0; j < 3; ++j) {
          D[k][j] = p[j] - plant.pT[j];
          D[k][3 + j] = v[j];
        }
      }
      task.setTargetPrediction(D);
      vpFeatureSphereSO3 s;
      s.buildFrom(plant.bearing(), plant.range());
      plant.step(task.computeControlLaw(s, plant.v, plant.q()), dt);
      targetAt(t + dt, plant.pT, plant.vT);
      if (i >= steps / 2) {
        err += std::abs(plant.range() - rStar);
        ++n;
      }
    }
    return err / n;
  };
  const double level = fly(false), follow = fly(true);
  std::cout << "constant 3 m/s^2 target, mean |r - r*| over the second half: level references " << level
            << " m, references following the target " << follow << " m" << std::endl;
  EXPECT_LT(follow, 0.75 * level);
}
