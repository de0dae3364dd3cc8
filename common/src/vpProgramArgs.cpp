/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpProgramArgs.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <visp3/common_app/vpInputFile.h>
#include <visp3/core/vpException.h>

std::string vpNumberText(double x)
{
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x || !std::isfinite(x))
      break;
  }
  return buf;
}

double vpParseNumber(const std::string &opt, const std::string &text, double lo, double hi)
{
  double x = NAN;
  if (!vpStrictNumber(text, x) || !std::isfinite(x))
    throw vpException(vpException::badValue, "option %s expects a finite number, got \"%s\"", opt.c_str(),
                      text.c_str());
  if (!(x >= lo && x <= hi))
    throw vpException(vpException::badValue, "option %s: %s is out of range [%s, %s]", opt.c_str(), text.c_str(),
                      vpNumberText(lo).c_str(), vpNumberText(hi).c_str());
  return x;
}

long long vpParseInteger(const std::string &opt, const std::string &text, long long lo, long long hi)
{
  const char *begin = text.c_str();
  char *end = nullptr;
  errno = 0;
  const long long v = std::strtoll(begin, &end, 10);
  if (text.empty() || end == begin || *end != '\0')
    throw vpException(vpException::badValue, "option %s expects an integer, got \"%s\"", opt.c_str(), text.c_str());
  if (errno == ERANGE || v < lo || v > hi)
    throw vpException(vpException::badValue, "option %s: %s is out of range [%lld, %lld]", opt.c_str(), text.c_str(),
                      lo, hi);
  return v;
}
