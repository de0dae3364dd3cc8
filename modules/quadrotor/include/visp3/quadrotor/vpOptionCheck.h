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
  vpCheckOptionValue("vpQuadrotorNMPCOptions", "rMin", "r_min", rMin, 0, 1e6);
  // throws "bad value -1 for vpQuadrotorNMPCOptions::rMin (parameter 'r_min'): allowed [0, 1e+06]" for rMin = -1
  \endcode
*/
inline void vpCheckOptionValue(const char *owner, const char *field, const char *param, double x, double lo, double hi,
                               bool loOpen = false)
{
  if ((loOpen ? x > lo : x >= lo) && x <= hi)
    return;
  if (param)
    throw vpException(vpException::badValue, "bad value %g for %s::%s (parameter '%s'): allowed %s%g, %g]", x, owner,
                      field, param, loOpen ? "(" : "[", lo, hi);
  throw vpException(vpException::badValue, "bad value %g for %s::%s: allowed %s%g, %g]", x, owner, field,
                    loOpen ? "(" : "[", lo, hi);
}

#endif
