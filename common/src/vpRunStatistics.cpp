/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpRunStatistics.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

double vpMedian(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string vpCsvNumber(double x)
{
  if (!std::isfinite(x))
    return "nan";
  std::ostringstream os;
  os << std::setprecision(9) << x;
  return os.str();
}

bool vpAllFinite(const vpColVector &v)
{
  for (unsigned int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      return false;
  return true;
}

vpJson vpDetectionSummaryJson(const std::string &program, int frames, int detections)
{
  vpJson js;
  js["program"] = program;
  js["complete"] = true;
  js["frames"] = frames;
  js["detections"] = detections;
  js["detection_rate"] = vpJsonNumber(frames > 0 ? static_cast<double>(detections) / frames : 0.0, 9);
  return js;
}
