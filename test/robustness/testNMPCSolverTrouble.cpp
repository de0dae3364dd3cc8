/*
 * Solver trouble in vpServoNMPC: iteration cap, wall-time cap and a non-finite evaluation. vpServoNMPC has no hook
 * to inject a failing cost evaluation, so the non-finite case is provoked through the public API with finite but
 * overflowing inputs (range and velocity of 1e300): every residual of the horizon overflows to inf/NaN.
 * Documented behaviour: status reported, command finite and within the limits, fallback to the shifted plan.
 */
#include "robustnessHelpers.h"

#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>

#include <gtest/gtest.h>

using namespace robust;

namespace {
void expectWithinLimits(const vpColVector &u, const vpServoNMPCConfig &cfg)
{
  ASSERT_EQ(u.size(), 4u);
  ASSERT_TRUE(allFinite(u));
  EXPECT_GE(u[0], cfg.thrustMin);
  EXPECT_LE(u[0], cfg.thrustMax);
  EXPECT_LE(std::abs(u[1]), cfg.rateXYMax);
  EXPECT_LE(std::abs(u[2]), cfg.rateXYMax);
  EXPECT_LE(std::abs(u[3]), cfg.rateZMax);
}

vpFeatureSphereSO3 farTarget()
{
  vpColVector n;
  double r;
  trueFeature(vec(20, 3, 2), vec(0, 0, 1), attitude(0, 0, 0), vec(0.1, 0, 0), n, r);
  vpFeatureSphereSO3 s;
  s.buildFrom(n, r);
  return s;
}
} // namespace

TEST(NMPCSolverTrouble, IterationCapReported)
{
  vpServoNMPCConfig cfg;
  cfg.maxIterations = 1;
  vpServoNMPC task(cfg);
  const vpColVector u = task.computeControlLaw(farTarget(), vec(0, 0, 0), attitude(0, 0, 0));
  expectWithinLimits(u, cfg);
  EXPECT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_ITERATION_LIMIT)
      << task.getLastSolveSummary().termination << ": " << task.getLastSolveSummary().message;
  EXPECT_LE(task.getLastSolveSummary().iterations, 1);
  // One iteration must still improve on hover from 20 m away.
  EXPECT_LT(task.getLastSolveSummary().finalCost, task.getLastSolveSummary().initialCost);
}

TEST(NMPCSolverTrouble, TimeCapReported)
{
  vpServoNMPCConfig cfg;
  cfg.maxIterations = 100;
  cfg.maxSolveTime = 1e-7;
  vpServoNMPC task(cfg);
  const vpColVector u = task.computeControlLaw(farTarget(), vec(0, 0, 0), attitude(0, 0, 0));
  expectWithinLimits(u, cfg);
  const vpServoNMPCSummary &sum = task.getLastSolveSummary();
  EXPECT_TRUE(sum.status == vpServoNMPCSummary::STATUS_ITERATION_LIMIT ||
              sum.status == vpServoNMPCSummary::STATUS_FALLBACK)
      << sum.status << " " << sum.termination << ": " << sum.message;
  EXPECT_NE(sum.termination, "CONVERGENCE");
  EXPECT_LT(sum.iterations, 100);
}

TEST(NMPCSolverTrouble, NonFiniteEvaluationFallsBackToShiftedPlan)
{
  vpServoNMPCConfig cfg;
  vpServoNMPC task(cfg);
  task.computeControlLaw(farTarget(), vec(0, 0, 0), attitude(0, 0, 0));
  const vpMatrix plan = task.getPredictedInputs();
  ASSERT_NE(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_FALLBACK);

  const double huge = 1e300;
  vpColVector u;
  try {
    vpFeatureSphereSO3 s;
    s.buildFrom(vec(0, 0, 1), huge);
    u = task.computeControlLaw(s, vec(huge, -huge, huge), attitude(0, 0, 0));
  } catch (const vpException &e) {
    // Rejecting the overflowing input up front is also acceptable; then the plan must be untouched.
    SUCCEED() << "rejected: " << e.getMessage();
    const vpMatrix after = task.getPredictedInputs();
    for (unsigned k = 0; k < plan.getRows(); ++k)
      for (unsigned j = 0; j < 4; ++j)
        EXPECT_DOUBLE_EQ(after[k][j], plan[k][j]);
    return;
  }
  expectWithinLimits(u, cfg);
  EXPECT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_FALLBACK)
      << task.getLastSolveSummary().termination << ": " << task.getLastSolveSummary().message;
  EXPECT_FALSE(task.getLastSolveSummary().message.empty());
  for (unsigned j = 0; j < 4; ++j)
    EXPECT_DOUBLE_EQ(u[j], plan[1][j]) << "input " << j; // the previous plan shifted by one step
  EXPECT_TRUE(allFinite(task.getPredictedInputs()));

  // Back to a sane measurement: the task recovers.
  const vpColVector u2 = task.computeControlLaw(farTarget(), vec(0, 0, 0), attitude(0, 0, 0));
  expectWithinLimits(u2, cfg);
  EXPECT_NE(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_FALLBACK);
}
