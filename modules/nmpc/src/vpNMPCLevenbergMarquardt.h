/*
 * Internal (not installed): the projected Levenberg-Marquardt minimiser both stage-wise horizon solvers run
 * (vpNMPCHorizonLM.cpp for the quadrotor, vpNMPCCameraLM.cpp for the camera): its options, termination and summary,
 * the trust-region outer iteration (solveStagewiseLM()) with Ceres 2.1's projected Armijo line search and cubic
 * interpolation, written out so that the solvers take the same steps as ceres::Solve, the box of the inputs and the
 * workspace every stage-wise solver keeps (StagewiseLMWorkspace).
 */
#ifndef VP_NMPC_LEVENBERG_MARQUARDT_INTERNAL_H
#define VP_NMPC_LEVENBERG_MARQUARDT_INTERNAL_H

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

namespace vpNMPCLevenbergMarquardt {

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

inline bool allFinite(const std::vector<double> &v)
{
  for (double e : v)
    if (!std::isfinite(e))
      return false;
  return true;
}

// A line-search sample: step size x, cost f and directional derivative g (each may be invalid).
struct Sample
{
  double x = 0, f = 0, g = 0;
  bool fValid = false, gValid = false;
};

using Poly = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>; // coefficients, highest degree first

//! p(x), coefficients highest degree first.
double evalPoly(const Poly &p, double x);
//! Real parts of the roots of p (Ceres' FindPolynomialRoots: leading zeros dropped, closed forms up to degree 2, the
//! eigenvalues of the companion matrix beyond). At most 5 roots.
int polyRootsRealParts(Poly p, double *roots);
//! Ceres' LineSearch::InterpolatingPolynomialMinimizingStepSize for CUBIC interpolation: the polynomial through every
//! valid value and derivative of the samples, minimised over [lo, hi] (the midpoint, the ends, the stationary points,
//! the samples); half the step when the current value is invalid.
double interpolatedStep(const Sample &lower, const Sample &previous, const Sample &current, double lo, double hi);

using Clock = std::chrono::steady_clock;
inline double since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

//! The iterate and scratch vectors of a stage-wise LM solve (n values each, sized by the solver's resize()).
struct StagewiseLMVectors
{
  std::vector<double> &x, &cand, &delta, &scale, &diag, &damp, &trial;
};

/*!
  The outer iteration of both stage-wise LM solvers: Ceres 2.1's TRUST_REGION minimizer with the LEVENBERG_MARQUARDT
  strategy, Jacobi scaling, box constraints by projection and the projected Armijo line search (interpolatedStep()),
  with Ceres' termination tests, over the n variables U (in: warm start, out: the lowest-cost iterate).

  The problem p supplies what is model specific, allocation free:
  - project(x, a, d, y): y = P(x + a d), P the projection onto the box; clamp(j, v): P of the value v of variable j;
  - linearize(x) (false if not finite), then linearizedCost(), gradient() (J^T r) and columnNorms2() (of J);
  - dampedStep(damping, du, modelDecrease): after linearize(), (J^T J + diag(damping)) du = -J^T r and
    -(J du)^T (r + J du / 2), false if the system is not positive definite;
  - cost(y): 1/2 |r(y)|^2, +inf if not finite; directionalDerivative(y, d): of the cost at y along d, NaN if not finite.

  \code
  struct Problem { ... }; // the calls above on the solver's linearisation
  Problem p{*this, s};
  StagewiseLMSummary sum = solveStagewiseLM(p, 6 * N, U, o, {m_x, m_cand, m_delta, m_scale, m_diag, m_damp, m_trial});
  \endcode
*/
template <typename Problem>
StagewiseLMSummary solveStagewiseLM(Problem &p, int n, double *U, const StagewiseLMOptions &o, StagewiseLMVectors w)
{
  const auto t0 = Clock::now();
  StagewiseLMSummary sum;
  auto finish = [&](StagewiseLMTermination t, const char *msg) {
    sum.termination = t;
    sum.message = msg;
    sum.totalTime = since(t0);
    return sum;
  };
  auto timedCost = [&](const double *y) {
    const auto tc = Clock::now();
    const double c = p.cost(y);
    sum.residualTime += since(tc);
    ++sum.costEvaluations;
    return c;
  };
  auto timedLinearize = [&]() {
    const auto tj = Clock::now();
    const bool ok = p.linearize(w.x.data());
    sum.jacobianTime += since(tj);
    ++sum.jacobianEvaluations;
    return ok;
  };
  auto gradientMaxNorm = [&]() {
    const std::vector<double> &g = p.gradient();
    double m = 0;
    for (int j = 0; j < n; ++j) {
      const size_t i = static_cast<size_t>(j);
      m = std::max(m, std::abs(w.x[i] - p.clamp(j, w.x[i] - g[i])));
    }
    return m;
  };

  // Iteration zero: project the start onto the bounds, linearise.
  std::fill(w.delta.begin(), w.delta.end(), 0.0);
  p.project(U, 0.0, w.delta.data(), w.x.data());
  double xNorm = norm(w.x);
  if (!timedLinearize())
    return finish(StagewiseLMTermination::Failure, "Residual and Jacobian evaluation failed.");
  double xCost = p.linearizedCost();
  sum.initialCost = sum.finalCost = xCost;
  const std::vector<double> &colNorm2 = p.columnNorms2();
  for (int j = 0; j < n; ++j) {
    const size_t i = static_cast<size_t>(j);
    w.scale[i] = o.jacobiScaling ? 1.0 / (1.0 + std::sqrt(colNorm2[i])) : 1.0;
  }
  double gradMax = gradientMaxNorm();
  double minCost = std::numeric_limits<double>::max();
  double radius = o.initialRadius, decreaseFactor = 2;
  bool reuseDiagonal = false, lastSuccessful = true;
  int invalidSteps = 0;

  for (int iteration = 0;; ++iteration) {
    // End of the previous iteration (Ceres' FinalizeIterationAndCheckIfMinimizerCanContinue).
    if (lastSuccessful) {
      ++sum.successfulSteps;
      if (xCost < minCost) {
        minCost = xCost;
        std::copy(w.x.begin(), w.x.end(), U);
        sum.finalCost = xCost;
      }
    }
    sum.iterations = iteration;
    if (since(t0) >= o.maxTime)
      return finish(StagewiseLMTermination::NoConvergence, "Maximum solver time reached.");
    if (iteration >= o.maxIterations)
      return finish(StagewiseLMTermination::NoConvergence, "Maximum number of iterations reached.");
    if (lastSuccessful && gradMax <= o.gradientTolerance)
      return finish(StagewiseLMTermination::Convergence, "Gradient tolerance reached.");
    if (radius <= o.minRadius)
      return finish(StagewiseLMTermination::Convergence, "Minimum trust region radius reached.");

    // The LM step: damping diag(J_s^T J_s) (scaled columns, clamped) / radius, solved in the unscaled variables.
    if (!reuseDiagonal) {
      const std::vector<double> &c2 = p.columnNorms2();
      for (int j = 0; j < n; ++j) {
        const size_t i = static_cast<size_t>(j);
        w.diag[i] = std::min(std::max(w.scale[i] * w.scale[i] * c2[i], o.minDiagonal), o.maxDiagonal);
      }
    }
    reuseDiagonal = true;
    for (int j = 0; j < n; ++j) {
      const size_t i = static_cast<size_t>(j);
      w.damp[i] = w.diag[i] / (radius * w.scale[i] * w.scale[i]);
    }
    double modelDecrease = 0;
    const auto tl = Clock::now();
    const bool solved = p.dampedStep(w.damp.data(), w.delta.data(), modelDecrease);
    sum.linearSolverTime += since(tl);
    if (!solved || !(modelDecrease > 0)) {
      if (++invalidSteps >= o.maxConsecutiveInvalidSteps)
        return finish(StagewiseLMTermination::Failure,
                      "Number of consecutive invalid steps more than max_num_consecutive_invalid_steps.");
      radius /= decreaseFactor;
      decreaseFactor *= 2;
      lastSuccessful = false;
      continue;
    }
    invalidSteps = 0;

    // Projected Armijo line search along the step (Ceres does one for bounded problems), cubic interpolation.
    double candCost;
    {
      const std::vector<double> &g = p.gradient();
      double g0 = 0, dMax = 0;
      for (int j = 0; j < n; ++j) {
        g0 += g[static_cast<size_t>(j)] * w.delta[static_cast<size_t>(j)];
        dMax = std::max(dMax, std::abs(w.delta[static_cast<size_t>(j)]));
      }
      p.project(w.x.data(), 1.0, w.delta.data(), w.cand.data());
      candCost = timedCost(w.cand.data());
      Sample lower, previous, current;
      lower.x = 0;
      lower.f = xCost;
      lower.g = g0;
      lower.fValid = lower.gValid = true;
      current.x = 1;
      current.f = candCost;
      current.fValid = std::isfinite(candCost);
      bool gradientPending = true; // the directional derivative at current, computed only when interpolating
      const double *trial = w.cand.data();
      int it = 0;
      bool ok = o.maxLineSearchIterations > 0;
      while (ok && !(current.fValid && current.f <= xCost + o.sufficientDecrease * g0 * current.x)) {
        if (++it >= o.maxLineSearchIterations) {
          ok = false;
          break;
        }
        if (gradientPending && current.fValid) {
          const auto tg = Clock::now();
          current.g = p.directionalDerivative(trial, w.delta.data());
          sum.jacobianTime += since(tg); // Ceres counts the gradient evaluations of its line search there too
          current.gValid = std::isfinite(current.g);
        }
        const double next = interpolatedStep(lower, previous, current, o.maxStepContraction * current.x,
                                             o.minStepContraction * current.x);
        if (next * dMax < o.minStepSize) {
          ok = false;
          break;
        }
        previous = current;
        current = Sample();
        current.x = next;
        p.project(w.x.data(), next, w.delta.data(), w.trial.data());
        trial = w.trial.data();
        current.f = timedCost(w.trial.data());
        current.fValid = std::isfinite(current.f);
        gradientPending = true;
        ++sum.lineSearchSteps;
      }
      const double a = current.x, fa = current.f;
      if (ok && a != 1.0) {
        // The shortened step is the candidate (otherwise the full projected step stays, as in Ceres).
        std::copy(w.trial.begin(), w.trial.end(), w.cand.begin());
        candCost = fa;
        for (double &d : w.delta)
          d *= a;
      }
    }

    // Convergence tests on the candidate, then accept or reject.
    double stepNorm2 = 0;
    for (int j = 0; j < n; ++j) {
      const double d = w.x[static_cast<size_t>(j)] - w.cand[static_cast<size_t>(j)];
      stepNorm2 += d * d;
    }
    if (std::sqrt(stepNorm2) <= o.parameterTolerance * (xNorm + o.parameterTolerance))
      return finish(StagewiseLMTermination::Convergence, "Parameter tolerance reached.");
    const double costChange = xCost - candCost;
    if (std::abs(costChange) <= o.functionTolerance * xCost)
      return finish(StagewiseLMTermination::Convergence, "Function tolerance reached.");
    const double rho = costChange / modelDecrease;
    if (rho > o.minRelativeDecrease) {
      w.x.swap(w.cand);
      xNorm = norm(w.x);
      if (!timedLinearize())
        return finish(StagewiseLMTermination::Failure, "Residual and Jacobian evaluation failed.");
      xCost = p.linearizedCost();
      gradMax = gradientMaxNorm();
      radius = std::min(o.maxRadius, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
      decreaseFactor = 2;
      reuseDiagonal = false;
      lastSuccessful = true;
    } else {
      radius /= decreaseFactor;
      decreaseFactor *= 2;
      lastSuccessful = false;
    }
  }
}

//! The box lo <= u_k <= hi of the m inputs of every stage, and the projection onto it.
template <int m> struct StageBox
{
  Eigen::Matrix<double, m, 1> lo, hi;
  //! y = P(x + a d) over n = m N variables.
  void project(int n, const double *x, double a, const double *d, double *y) const
  {
    for (int k = 0; k < n / m; ++k)
      for (int i = 0; i < m; ++i) {
        const int j = m * k + i;
        y[j] = std::min(std::max(x[j] + a * d[j], lo[i]), hi[i]);
      }
  }
  //! P of the value v of variable j.
  double clamp(int j, double v) const { return std::min(std::max(v, lo[j % m]), hi[j % m]); }
};

/*!
  What every stage-wise solver keeps besides its linearisation: the horizon, the cost, gradient and squared column
  norms of J at the last linearisation, and the iterate and scratch vectors of solveStagewiseLM(). The solver (LM)
  derives from it and provides dampedStep(); minimise() runs the iteration with its evaluations.
*/
class StagewiseLMWorkspace
{
public:
  int horizon() const { return m_N; }
  const std::vector<double> &gradient() const { return m_g; }
  const std::vector<double> &columnNorms2() const { return m_colNorm2; }
  double linearizedCost() const { return m_cost; }

protected:
  //! Horizon N with n variables (the only place that allocates).
  void resizeWorkspace(int N, int n);

  /*!
    The backward recursions of a linearisation over the stages N .. 1 (index k = N-1 .. 0 holds stage k + 1): the
    adjoint lambda_k = gx_k + A_{k+1}^T lambda_{k+1} (the gradient) and the Lyapunov L_k = W_k + A_{k+1}^T L_{k+1}
    A_{k+1} (the column norms), from lambda = gx, L = W at the last stage. propagate(A, gx, lambda, L) sets
    lambda = gx + A^T lambda and L = A^T L A; then visit(k, lambda, L).
  */
  template <class Vec, class Mat, class MatA, class Propagate, class Visit>
  void backwardRecursions(const std::vector<Vec> &gx, const std::vector<Mat> &W, const std::vector<MatA> &A,
                          Vec &lambda, Mat &L, Propagate propagate, Visit visit) const
  {
    for (int k = m_N - 1; k >= 0; --k) {
      const size_t i = static_cast<size_t>(k);
      if (k == m_N - 1) {
        lambda = gx[i];
        L = W[i];
      } else {
        propagate(A[i + 1], gx[i], lambda, L);
        L += W[i];
      }
      visit(k, lambda, L);
    }
  }

  /*!
    The input step of stage k in the forward pass of a dampedStep(): d = kff + K s, the feedback K on the step s of
    the stage's state (none at k = 0, where s = 0), written to du (NU values per stage) and returned.
  */
  template <int NU, class Gain, class StateStep>
  static Eigen::Matrix<double, NU, 1> forwardInput(int k, const Eigen::Matrix<double, NU, 1> &kff, const Gain &K,
                                                   const StateStep &s, double *du)
  {
    Eigen::Matrix<double, NU, 1> d = kff;
    if (k > 0)
      d.noalias() += K.lazyProduct(s);
    Eigen::Map<Eigen::Matrix<double, NU, 1>>(du + NU * k) = d;
    return d;
  }

  //! The end of a dampedStep(): modelDecrease = dec; true if it and the step du (every variable) are finite.
  bool finiteStep(const double *du, double dec, double &modelDecrease) const
  {
    modelDecrease = dec;
    for (size_t j = 0; j < m_g.size(); ++j)
      if (!std::isfinite(du[j]))
        return false;
    return std::isfinite(dec);
  }

  /*!
    solveStagewiseLM() over the m N variables U within box, with lm's dampedStep() and the evaluations linearize(x),
    cost(y) and directionalDerivative(y, d) of the problem being solved; a Failure if the problem's horizon N is not
    the workspace's.
  */
  template <int m, class LM, class Linearize, class Cost, class Derivative>
  static StagewiseLMSummary minimise(LM &lm, int N, const StageBox<m> &box, double *U, const StagewiseLMOptions &o,
                                     Linearize linearize, Cost cost, Derivative derivative)
  {
    if (N != lm.m_N) {
      StagewiseLMSummary sum;
      sum.message = "horizon changed without resize()";
      return sum;
    }
    struct Problem
    {
      LM &lm;
      const StageBox<m> &box;
      Linearize lin;
      Cost c;
      Derivative dd;
      void project(const double *x, double a, const double *d, double *y) const { box.project(m * lm.m_N, x, a, d, y); }
      double clamp(int j, double v) const { return box.clamp(j, v); }
      bool linearize(const double *x) { return lin(x); }
      double linearizedCost() const { return lm.m_cost; }
      const std::vector<double> &gradient() const { return lm.m_g; }
      const std::vector<double> &columnNorms2() const { return lm.m_colNorm2; }
      bool dampedStep(const double *damping, double *du, double &dec) { return lm.dampedStep(damping, du, dec); }
      double cost(const double *y) const { return c(y); }
      double directionalDerivative(const double *y, const double *d) const { return dd(y, d); }
    } p{lm, box, linearize, cost, derivative};
    return solveStagewiseLM(p, m * lm.m_N, U, o,
                            {lm.m_x, lm.m_cand, lm.m_delta, lm.m_scale, lm.m_diag, lm.m_damp, lm.m_trial});
  }

  int m_N = 0;
  double m_cost = 0;
  std::vector<double> m_g, m_colNorm2; // gradient J^T r, squared column norms of J
  // solveStagewiseLM() iterates and scratch (n each)
  std::vector<double> m_x, m_cand, m_delta, m_scale, m_diag, m_damp, m_trial;
};

} // namespace vpNMPCLevenbergMarquardt
#endif
