/*
 * Range check of one field of an options struct, for the validate() of the options of visp_quadrotor and of the
 * modules built on it (header only).
 */
#ifndef VP_OPTION_CHECK_H
#define VP_OPTION_CHECK_H

#include <visp3/core/vpException.h>

/*!
  \ingroup group_quadrotor
  Throws vpException::badValue naming owner::field (and the name=value parameter \e param, when not null) unless
  \f$ lo \le x \le hi \f$ (\f$ lo < x \f$ if \e loOpen); NaN is outside every range.

  \code
  vpCheckOptionValue("vpQuadrotorSimulationOptions", "dt", "dt", dt, 0, 1, true);
  // throws "bad value -1 for vpQuadrotorSimulationOptions::dt (parameter 'dt'): allowed (0, 1]" for dt = -1
  \endcode
*/
inline void vpCheckOptionValue(const char *owner, const char *field, const char *param, double x, double lo, double hi,
                               bool loOpen = false)
{
  if ((loOpen ? x > lo : x >= lo) && x <= hi)
    return;
  if (param)
    throw vpException(vpException::badValue, "bad value %.15g for %s::%s (parameter '%s'): allowed %s%.15g, %.15g]", x,
                      owner, field, param, loOpen ? "(" : "[", lo, hi);
  throw vpException(vpException::badValue, "bad value %.15g for %s::%s: allowed %s%.15g, %.15g]", x, owner, field,
                    loOpen ? "(" : "[", lo, hi);
}

#endif
