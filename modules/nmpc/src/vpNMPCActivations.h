/*
 * Internal (not installed): the activation functions of the NMPC terms (vpNMPCTerms.h for the quadrotor, the
 * camera-twist model's terms in vpNMPCCameraOcp.h): a term's rows are weight x activation(residual).
 */
#ifndef VP_NMPC_ACTIVATIONS_INTERNAL_H
#define VP_NMPC_ACTIVATIONS_INTERNAL_H

#include <cmath>

namespace vpNMPCInternal {
// ---------------------------------------------------------------------------------------------------------------
// Activations: scalar functions of the residual g (g <= 0 is feasible for the one-sided ones), returning psi(g) and
// writing d psi / d g into dg. A term names its activation in one line, so changing a term's shape is a one-line edit.

//! Smooth one-sided penalty phi(g) = (g + sqrt(g^2 + eps^2)) / 2 ~ max(0, g): C-infinity, with a small slope on the
//! feasible side so that the Gauss-Newton model "sees" a constraint before it is crossed (with a plain hinge the
//! linearised model is blind to inactive constraints, and LM wasted its iterations on rejected steps).
inline double smoothHinge(double g, double eps, double &dg)
{
  const double s = std::sqrt(g * g + eps * eps);
  dg = 0.5 * (1 + g / s);
  return 0.5 * (g + s);
}

//! C1 hinge: 0 for g <= 0, g^2 / (2 eps) on [0, eps], g - eps/2 beyond. Exactly zero on the feasible side, unlike
//! smoothHinge(), whose eps^2 / (4 |g|) tail would leak into the cost when multiplied by a very large weight.
inline double c1Hinge(double g, double eps, double &dg)
{
  if (g <= 0) {
    dg = 0;
    return 0;
  }
  if (g < eps) {
    dg = g / eps;
    return 0.5 * g * g / eps;
  }
  dg = 1;
  return g - 0.5 * eps;
}

//! Compact-support smooth max(0, g): 0 for g <= -a, (g + a)^2 / (4 a) on [-a, a], g beyond a (the C1 hinge centred
//! on the bound). smoothHinge()'s tail (eps^2 / (4 |g|)) never vanishes, so with a width wide enough to stop on/off
//! chattering between control steps (~0.15 m/s) it leaked into the hover equilibrium of the TTC term (final range
//! error 3.5 cm); this one ramps in over 2a around the bound and is exactly zero well inside it.
inline double centredHinge(double g, double a, double &dg)
{
  return c1Hinge(g + a, 2 * a, dg);
}

//! Pair of one-sided bounds lo*nz <= a <= hi*nz (the division-free image bound, doc/design.md): smoothHinge() of
//! each side, summed, with the gradient w.r.t. (a, nz).
inline double pairHinge(double a, double nz, double lo, double hi, double eps, double &da, double &dnz)
{
  double d1, d2;
  const double p1 = smoothHinge(lo * nz - a, eps, d1), p2 = smoothHinge(a - hi * nz, eps, d2);
  da = -d1 + d2;
  dnz = lo * d1 - hi * d2;
  return p1 + p2;
}

} // namespace vpNMPCInternal
#endif
