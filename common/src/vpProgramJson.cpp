/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpProgramJson.h>

#include <visp3/core/vpException.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

vpJson vpJsonNumber(double v, int digits)
{
  if (!std::isfinite(v))
    return nullptr;
  std::ostringstream os;
  os.precision(digits);
  os << v;
  const std::string t = os.str();
  if (t.find_first_not_of("-0123456789") == std::string::npos && t.size() < 16)
    return std::strtoll(t.c_str(), nullptr, 10); // written as an integer ("0", "2"): stays one
  return std::strtod(t.c_str(), nullptr);
}

vpJson vpJsonFromText(const std::string &text)
{
  const char *b = text.c_str();
  char *end = nullptr;
  errno = 0;
  const long long i = std::strtoll(b, &end, 10);
  if (!text.empty() && *end == '\0' && errno == 0)
    return i;
  const double d = std::strtod(b, &end);
  if (!text.empty() && end != b && *end == '\0' && std::isfinite(d))
    return d;
  return text;
}

std::string vpJsonText(const vpJson &j) { return j.dump(2) + "\n"; }

void vpWriteJsonFile(const std::string &path, const vpJson &j)
{
  std::ofstream f(path);
  f << vpJsonText(j);
  f.close();
  if (!f)
    throw vpException(vpException::ioError, "cannot write %s", path.c_str());
}

vpJson vpReadJsonFile(const std::string &path)
{
  std::ifstream f(path);
  if (!f)
    throw vpException(vpException::ioError, "cannot read %s", path.c_str());
  try {
    return vpJson::parse(f);
  } catch (const nlohmann::json::exception &e) {
    throw vpException(vpException::ioError, "%s: not valid JSON (%s)", path.c_str(), e.what());
  }
}
