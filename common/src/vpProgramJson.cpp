/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpProgramJson.h>

#include <visp3/common_app/vpInputFile.h>
#include <visp3/core/vpException.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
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
  if (text == "null")
    return nullptr;
  const char *b = text.c_str();
  char *end = nullptr;
  errno = 0;
  const long long i = std::strtoll(b, &end, 10);
  if (!text.empty() && *end == '\0' && errno == 0)
    return i;
  double d = NAN;
  if (vpStrictNumber(text, d) && std::isfinite(d))
    return d;
  return text;
}

namespace {
// Objects one member per line, indented by two spaces; arrays of scalars on one line ("[1, 2, 3]"), arrays that hold
// objects or arrays one element per line. Scalars as nlohmann-json writes them (escaped strings, shortest numbers).
void writeJson(std::string &out, const vpJson &j, size_t indent)
{
  const std::string pad(indent, ' '), inner(indent + 2, ' ');
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out += first ? "" : ",\n";
      first = false;
      out += inner + vpJson(it.key()).dump() + ": ";
      writeJson(out, it.value(), indent + 2);
    }
    out += "\n" + pad + "}";
  } else if (j.is_array() && !j.empty()) {
    const bool flat = std::none_of(j.begin(), j.end(), [](const vpJson &e) { return e.is_structured(); });
    out += flat ? "[" : "[\n";
    for (size_t i = 0; i < j.size(); ++i) {
      out += i == 0 ? "" : (flat ? ", " : ",\n");
      if (!flat)
        out += inner;
      writeJson(out, j[i], indent + 2);
    }
    out += flat ? "]" : "\n" + pad + "]";
  } else {
    out += j.dump(); // a scalar, {} or []
  }
}

// One line: ", " between members and elements, ": " after keys.
void writeJsonLine(std::string &out, const vpJson &j)
{
  if (j.is_object()) {
    out += "{";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out += first ? "" : ", ";
      first = false;
      out += vpJson(it.key()).dump() + ": ";
      writeJsonLine(out, it.value());
    }
    out += "}";
  } else if (j.is_array()) {
    out += "[";
    for (size_t i = 0; i < j.size(); ++i) {
      out += i == 0 ? "" : ", ";
      writeJsonLine(out, j[i]);
    }
    out += "]";
  } else {
    out += j.dump();
  }
}
} // namespace

std::string vpJsonText(const vpJson &j)
{
  std::string out;
  writeJson(out, j, 0);
  return out + "\n";
}

std::string vpJsonLine(const vpJson &j)
{
  std::string out;
  writeJsonLine(out, j);
  return out;
}

vpJson vpReadJsonFile(const std::string &path)
{
  const std::string text = vpReadInputFile(path); // a regular file of bounded size
  try {
    return vpJson::parse(text);
  } catch (const nlohmann::json::exception &e) {
    throw vpException(vpException::ioError, "%s: not valid JSON (%s)", path.c_str(), e.what());
  }
}
