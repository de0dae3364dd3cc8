/*
 * Internal (not installed): what both stage-wise Levenberg-Marquardt solvers share (vpNMPCHorizonLM.cpp for the
 * quadrotor, vpNMPCCameraLM.cpp for the camera): their options, termination and summary, and Ceres 2.1's projected
 * Armijo line search with cubic interpolation, written out so that the solvers take the same steps as ceres::Solve.
 */
#ifndef VP_NMPC_LINE_SEARCH_INTERNAL_H
#define VP_NMPC_LINE_SEARCH_INTERNAL_H

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vpNMPCLineSearch {

//! Options of a stage-wise LM solve; the OCP's setup() fills every field from its ceres::Solver::Options
//! (setStagewiseLMOptions() in vpNMPCCeresOptions.h).
struct StagewiseLMOptions
{
  int maxIterations = 10;
  double maxTime = 0.04;            //!< s, checked between iterations
  double functionTolerance = 1e-4;  //!< |cost change| <= tol * cost: converged
  double gradientTolerance = 1e-8;  //!< max |x - P(x - g)| <= tol: converged
  double parameterTolerance = 1e-6; //!< |step| <= tol (|x| + tol): converged
  double initialRadius = 1e3;       //!< trust region radius (LM damping 1 / radius)
  double maxRadius = 1e16, minRadius = 1e-32;
  double minDiagonal = 1e-6, maxDiagonal = 1e32; //!< clamp of the (scaled) LM diagonal
  double minRelativeDecrease = 1e-3;             //!< step accepted when actual / model decrease exceeds it
  int maxConsecutiveInvalidSteps = 5;
  bool jacobiScaling = true;
  int maxLineSearchIterations = 20; //!< projected Armijo line search on each step (0: off)
  double sufficientDecrease = 1e-4, maxStepContraction = 1e-3, minStepContraction = 0.6, minStepSize = 1e-9;
};

enum class StagewiseLMTermination
{
  Convergence,
  NoConvergence,
  Failure
};

struct StagewiseLMSummary
{
  StagewiseLMTermination termination = StagewiseLMTermination::Failure;
  const char *message = ""; //!< static text
  int iterations = 0;       //!< completed iterations (Ceres' iterations.size() - 1)
  int successfulSteps = 0, lineSearchSteps = 0, costEvaluations = 0, jacobianEvaluations = 0;
  double initialCost = 0, finalCost = 0;
  double totalTime = 0, jacobianTime = 0, residualTime = 0, linearSolverTime = 0; //!< s
};

//! The fields an OCP's solve report shares with a stage-wise summary (the report types of both OCPs have them).
template <typename Report> void copySummary(const StagewiseLMSummary &ls, Report &rep)
{
  rep.usable = ls.termination != StagewiseLMTermination::Failure;
  rep.iterations = ls.iterations;
  rep.initialCost = ls.initialCost;
  rep.finalCost = ls.finalCost;
  rep.totalTime = ls.totalTime;
  rep.jacobianTime = ls.jacobianTime;
  rep.residualTime = ls.residualTime;
  rep.linearSolverTime = ls.linearSolverTime;
  rep.termination = ls.termination == StagewiseLMTermination::Convergence     ? "CONVERGENCE"
                    : ls.termination == StagewiseLMTermination::NoConvergence ? "NO_CONVERGENCE"
                                                                              : "FAILURE";
  rep.message = ls.message;
}

inline double norm(const std::vector<double> &v)
{
  double s = 0;
  for (double e : v)
    s += e * e;
  return std::sqrt(s);
}

// A line-search sample: step size x, cost f and directional derivative g (each may be invalid).
struct Sample
{
  double x = 0, f = 0, g = 0;
  bool fValid = false, gValid = false;
};

using Poly = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>; // coefficients, highest degree first

inline double evalPoly(const Poly &p, double x)
{
  double v = 0;
  for (int i = 0; i < p.size(); ++i)
    v = v * x + p[i];
  return v;
}

// Real parts of the roots of p (Ceres' FindPolynomialRoots: leading zeros dropped, closed forms up to degree 2, the
// eigenvalues of the companion matrix beyond). At most 5 roots.
inline int polyRootsRealParts(Poly p, double *roots)
{
  int i = 0;
  while (i < p.size() - 1 && p[i] == 0.0)
    ++i;
  const Poly q = p.tail(p.size() - i);
  const int degree = static_cast<int>(q.size()) - 1;
  if (degree <= 0)
    return 0;
  if (degree == 1) {
    roots[0] = -q[1] / q[0];
    return 1;
  }
  if (degree == 2) {
    const double a = q[0], b = q[1], c = q[2], D = b * b - 4 * a * c, sq = std::sqrt(std::abs(D));
    if (D >= 0) {
      roots[0] = b >= 0 ? (-b - sq) / (2 * a) : (2 * c) / (-b + sq);
      roots[1] = b >= 0 ? (2 * c) / (-b - sq) : (-b + sq) / (2 * a);
    } else {
      roots[0] = roots[1] = -b / (2 * a);
    }
    return 2;
  }
  using Companion = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 5, 5>;
  Companion C = Companion::Zero(degree, degree);
  for (int r = 1; r < degree; ++r)
    C(r, r - 1) = 1;
  for (int r = 0; r < degree; ++r)
    C(r, degree - 1) = -q[degree - r] / q[0];
  Eigen::EigenSolver<Companion> es(C, false);
  if (es.info() != Eigen::Success)
    return 0;
  for (int r = 0; r < degree; ++r)
    roots[r] = es.eigenvalues()[r].real();
  return degree;
}

// Ceres' LineSearch::InterpolatingPolynomialMinimizingStepSize for CUBIC interpolation: the polynomial through every
// valid value and derivative of the samples, minimised over [lo, hi] (the midpoint, the ends, the stationary points,
// the samples); half the step when the current value is invalid.
inline double interpolatedStep(const Sample &lower, const Sample &previous, const Sample &current, double lo, double hi)
{
  if (!current.fValid)
    return std::min(std::max(0.5 * current.x, lo), hi);
  const Sample *samples[3] = {&lower, &current, &previous};
  const int ns = previous.fValid ? 3 : 2;
  int nc = 0;
  for (int i = 0; i < ns; ++i)
    nc += samples[i]->fValid + samples[i]->gValid;
  const int degree = nc - 1;
  using Mat6 = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  Mat6 lhs = Mat6::Zero(nc, nc);
  Poly rhs = Poly::Zero(nc);
  int row = 0;
  for (int i = 0; i < ns; ++i) {
    const Sample &sm = *samples[i];
    if (sm.fValid) {
      for (int j = 0; j <= degree; ++j)
        lhs(row, j) = std::pow(sm.x, degree - j);
      rhs[row++] = sm.f;
    }
    if (sm.gValid) {
      for (int j = 0; j < degree; ++j)
        lhs(row, j) = (degree - j) * std::pow(sm.x, degree - j - 1);
      rhs[row++] = sm.g;
    }
  }
  Eigen::FullPivLU<Mat6> lu(lhs);
  const Poly p = lu.setThreshold(0.0).solve(rhs);
  double best = 0.5 * (lo + hi), vb = evalPoly(p, best);
  auto consider = [&](double t) {
    const double v = evalPoly(p, t);
    if (v < vb) {
      best = t;
      vb = v;
    }
  };
  consider(lo);
  consider(hi);
  if (p.size() > 2) {
    Poly d(p.size() - 1);
    for (int i = 0; i < d.size(); ++i)
      d[i] = p[i] * static_cast<double>(p.size() - 1 - i);
    double roots[5];
    const int nr = polyRootsRealParts(d, roots);
    for (int i = 0; i < nr; ++i)
      if (roots[i] >= lo && roots[i] <= hi)
        consider(roots[i]);
  }
  for (int i = 0; i < ns; ++i)
    if (samples[i]->x >= lo && samples[i]->x <= hi)
      consider(samples[i]->x);
  return best;
}

} // namespace vpNMPCLineSearch
#endif
