/*
 * Closed loop vpServoNMPC + nmpcTestPlant (tests, tuning and the benchmark). Metrics follow doc/simulator.md.
 */
#ifndef NMPC_CLOSED_LOOP_H
#define NMPC_CLOSED_LOOP_H

#include "nmpcTestPlant.h"

#include <visp3/nmpc/vpServoNMPC.h>

#include <chrono>
#include <ctime>
#include <string>
#include <vector>

// The tests' task configuration: a generous time cap (the tests must not depend on the machine load) and the
// solver under test (nmpcSolverParam.h runs the behaviour tests on both).
inline vpServoNMPCConfig nmpcTestConfig(vpServoNMPCConfig::vpSolverType solver = vpServoNMPCConfig::SOLVER_STRUCTURED)
{
  vpServoNMPCConfig c;
  c.maxSolveTime = 1.0;
  c.solver = solver;
  return c;
}

struct nmpcLoopResult
{
  double maxPitchDeg = 0, maxRollDeg = 0, maxSpeed = 0, overshoot = 0, inBoundFraction = 0, finalRangeError = 0;
  double minRange = 1e9;
  int nanCommands = 0, steps = 0, fallbacks = 0;
  std::vector<double> solveMs, cpuMs, rangeHistory, pitchHistory, speedHistory, inBoundHistory, thrustHistory, ceresMs,
      preMs, jacMs, resMs, linMs, cost;
  std::vector<int> iterations;
};

struct nmpcLoopOptions
{
  double duration = 15.0;
  double rStar = 2.0;
  bool moving = false;
  bool giveTargetVelocity = true;        // feed the true target velocity as the estimate (moving scenario)
  bool predictTarget = false;            // moving: feed the target's true future motion per stage instead
  double startDistance = 20.0;           // stationary: target this far ahead
  double startSpeed = 0.0;               // stationary: initial forward speed (shortened approach)
  int outageStart = -1, outageSteps = 0; // drop the measurement for these steps
};

inline nmpcLoopResult nmpcRunClosedLoop(vpServoNMPC &task, const nmpcLoopOptions &opt)
{
  nmpcTestPlant plant;
  const double dt = task.getConfig().dt;
  if (opt.moving) {
    plant.moving = true;
    plant.pT = vpColVector{3.0, 0.0, 1.0};
    plant.p = vpColVector{3.0 - opt.rStar - task.getConfig().p_BC[0], 0.0, 1.0}; // camera range r*
  } else {
    plant.pT = vpColVector{opt.startDistance, 0.0, 1.0};
    plant.v[0] = opt.startSpeed;
  }
  task.setDesiredRelativePosition(
      vpColVector{opt.rStar + task.getConfig().p_BC[0], 0.0, 0.0}); // camera range r* (camera 0.1 m ahead)
  nmpcLoopResult res;
  const int steps = static_cast<int>(std::lround(opt.duration / dt));
  int inBound = 0, lastSecond = 0;
  double lastSecondErr = 0;
  for (int i = 0; i < steps; ++i) {
    vpFeatureSphereSO3 s;
    s.buildFrom(plant.bearing(), plant.range());
    if (opt.moving && opt.predictTarget) {
      task.setTargetPrediction(plant.futureTargetMotion(task.getConfig().horizon, dt));
    } else if (opt.moving && opt.giveTargetVelocity) {
      task.setTargetVelocity(plant.vT);
    }
    timespec c0, c1;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    const auto t0 = std::chrono::steady_clock::now();
    const bool dropped = i >= opt.outageStart && i < opt.outageStart + opt.outageSteps;
    vpColVector u = dropped ? task.computeControlLawWithoutMeasurement(plant.v, plant.q())
                            : task.computeControlLaw(s, plant.v, plant.q());
    res.solveMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    res.cpuMs.push_back(1e3 * (c1.tv_sec - c0.tv_sec) + 1e-6 * (c1.tv_nsec - c0.tv_nsec));
    const vpServoNMPCSummary &sum = task.getLastSolveSummary();
    res.iterations.push_back(sum.iterations);
    res.ceresMs.push_back(1e3 * sum.ceresTime);
    res.preMs.push_back(1e3 * sum.preprocessorTime);
    res.jacMs.push_back(1e3 * sum.jacobianTime);
    res.resMs.push_back(1e3 * sum.residualTime);
    res.linMs.push_back(1e3 * sum.linearSolverTime);
    res.cost.push_back(sum.finalCost);
    if (task.getLastSolveStatus() == vpServoNMPCSummary::STATUS_FALLBACK)
      ++res.fallbacks;
    bool finite = true;
    for (unsigned j = 0; j < u.size(); ++j)
      finite = finite && std::isfinite(u[j]);
    if (!finite) {
      ++res.nanCommands;
      u = vpColVector{vpStandardGravity, 0, 0, 0};
    }
    inBound += plant.inBound() ? 1 : 0;
    plant.step(u, dt);
    const double r = plant.range();
    res.rangeHistory.push_back(r);
    res.pitchHistory.push_back(plant.pitchDeg());
    res.speedHistory.push_back(plant.v.frobeniusNorm());
    res.inBoundHistory.push_back(plant.inBound() ? 1.0 : 0.0);
    res.thrustHistory.push_back(u[0]);
    res.minRange = std::min(res.minRange, r);
    res.overshoot = std::max(res.overshoot, opt.rStar - r);
    res.maxPitchDeg = std::max(res.maxPitchDeg, std::abs(plant.pitchDeg()));
    res.maxRollDeg = std::max(res.maxRollDeg, std::abs(plant.rollDeg()));
    res.maxSpeed = std::max(res.maxSpeed, plant.v.frobeniusNorm());
    if (i >= steps - static_cast<int>(std::lround(1.0 / dt))) {
      lastSecondErr += std::abs(r - opt.rStar);
      ++lastSecond;
    }
  }
  res.steps = steps;
  res.inBoundFraction = static_cast<double>(inBound) / steps;
  res.finalRangeError = lastSecond ? lastSecondErr / lastSecond : 0;
  return res;
}

#endif
