/*
 * Internal (not installed): the Ceres options every horizon solve of the module shares: Levenberg-Marquardt in a
 * trust region, dense normal Cholesky (Eigen), one thread, silent, Jacobi scaling, initial radius 1e3, relative cost
 * change 1e-4 to stop, and the iteration and wall-time caps of the caller. The gradient and parameter tolerances and
 * any other linear solver are set by the caller; and the copies of the solvers' summaries into the OCPs' reports and
 * of those into the public summary.
 */
#ifndef VP_NMPC_CERES_OPTIONS_INTERNAL_H
#define VP_NMPC_CERES_OPTIONS_INTERNAL_H

#include "vpNMPCLevenbergMarquardt.h"

#include <ceres/ceres.h>

namespace vpNMPCInternal {
inline void setHorizonSolverOptions(ceres::Solver::Options &o, int maxIterations, double maxTime)
{
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  o.dense_linear_algebra_library_type = ceres::EIGEN;
  o.num_threads = 1;
  o.max_num_iterations = maxIterations;
  o.max_solver_time_in_seconds = maxTime;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.function_tolerance = 1e-4;
  o.initial_trust_region_radius = 1e3;
  o.jacobi_scaling = true;
}

//! The stage-wise LM solvers run the iteration ceres::Solve would run with \e o: every option copied.
inline void setStagewiseLMOptions(const ceres::Solver::Options &o, vpNMPCLevenbergMarquardt::StagewiseLMOptions &l)
{
  l.maxIterations = o.max_num_iterations;
  l.maxTime = o.max_solver_time_in_seconds;
  l.functionTolerance = o.function_tolerance;
  l.gradientTolerance = o.gradient_tolerance;
  l.parameterTolerance = o.parameter_tolerance;
  l.initialRadius = o.initial_trust_region_radius;
  l.maxRadius = o.max_trust_region_radius;
  l.minRadius = o.min_trust_region_radius;
  l.minDiagonal = o.min_lm_diagonal;
  l.maxDiagonal = o.max_lm_diagonal;
  l.minRelativeDecrease = o.min_relative_decrease;
  l.maxConsecutiveInvalidSteps = o.max_num_consecutive_invalid_steps;
  l.jacobiScaling = o.jacobi_scaling;
  l.maxLineSearchIterations = o.max_num_line_search_step_size_iterations;
  l.sufficientDecrease = o.line_search_sufficient_function_decrease;
  l.maxStepContraction = o.max_line_search_step_contraction;
  l.minStepContraction = o.min_line_search_step_contraction;
  l.minStepSize = o.min_line_search_step_size;
}
//! The fields of an OCP's solve report taken from a ceres::Solver::Summary (the report types of both OCPs have them);
//! the iteration count, whose convention differs, is the caller's.
template <typename Report> void copyCeresSummary(const ceres::Solver::Summary &sum, Report &rep)
{
  rep.usable = sum.IsSolutionUsable();
  rep.initialCost = sum.initial_cost;
  rep.finalCost = sum.final_cost;
  rep.totalTime = sum.total_time_in_seconds;
  rep.preprocessorTime = sum.preprocessor_time_in_seconds;
  rep.jacobianTime = sum.jacobian_evaluation_time_in_seconds;
  rep.residualTime = sum.residual_evaluation_time_in_seconds;
  rep.linearSolverTime = sum.linear_solver_time_in_seconds;
  rep.termination = ceres::TerminationTypeToString(sum.termination_type);
  rep.message = sum.message;
}

//! The statistics of an OCP's solve report (either OCP's) into the public vpServoNMPCSummary: iterations, initial
//! cost, times and termination.
template <typename Report, typename Summary> void copyReportStatistics(const Report &rep, Summary &sum)
{
  sum.iterations = rep.iterations;
  sum.initialCost = rep.initialCost;
  sum.ceresTime = rep.totalTime;
  sum.preprocessorTime = rep.preprocessorTime;
  sum.jacobianTime = rep.jacobianTime;
  sum.residualTime = rep.residualTime;
  sum.linearSolverTime = rep.linearSolverTime;
  sum.termination = rep.termination;
}

//! The term slots i = 0..n-1 that have a name (name(i) not null), in order, with their costs into the summary.
template <typename Summary, typename Name> void copyTermCosts(Summary &sum, int n, Name name, const double *cost)
{
  sum.nbTerms = 0;
  for (int i = 0; i < n; ++i)
    if (name(i) != nullptr) {
      sum.terms[sum.nbTerms].name = name(i);
      sum.terms[sum.nbTerms].cost = cost[i];
      ++sum.nbTerms;
    }
}

} // namespace vpNMPCInternal

#endif
