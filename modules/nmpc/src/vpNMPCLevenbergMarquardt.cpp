// The non-template parts of the projected Levenberg-Marquardt minimiser (vpNMPCLevenbergMarquardt.h): the polynomial
// interpolation of the line search and the workspace of the stage-wise solvers.
#include "vpNMPCLevenbergMarquardt.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

namespace vpNMPCLevenbergMarquardt {
double evalPoly(const Poly &p, double x)
{
  double v = 0;
  for (int i = 0; i < p.size(); ++i)
    v = v * x + p[i];
  return v;
}

int polyRootsRealParts(Poly p, double *roots)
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

double interpolatedStep(const Sample &lower, const Sample &previous, const Sample &current, double lo, double hi)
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

void StagewiseLMWorkspace::resizeWorkspace(int N, int n)
{
  m_N = N;
  for (std::vector<double> *v : {&m_g, &m_colNorm2, &m_x, &m_cand, &m_delta, &m_scale, &m_diag, &m_damp, &m_trial})
    v->resize(static_cast<size_t>(n));
}
} // namespace vpNMPCLevenbergMarquardt
