/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/apriltag/vpAprilTagSequence.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <visp3/common_app/vpInputFile.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpXmlParserCamera.h>
#include <visp3/io/vpImageIo.h>

#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagTexture.h>

#include <nlohmann/json.hpp>

namespace {
// sequence.json, parsed with nlohmann-json: every malformed document, missing key or wrongly typed value is a
// vpException naming the key.
class FlatJson
{
public:
  explicit FlatJson(const std::string &text)
  {
    try {
      m_json = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception &e) {
      throw vpException(vpException::ioError, "sequence.json: not valid JSON (%s)", e.what());
    }
    if (!m_json.is_object())
      throw vpException(vpException::ioError, "sequence.json: not a JSON object");
  }

  bool has(const std::string &key) const { return m_json.contains(key); }
  const nlohmann::json &value(const std::string &key) const
  {
    const auto it = m_json.find(key);
    if (it == m_json.end())
      throw vpException(vpException::ioError, "sequence.json: missing key \"%s\"", key.c_str());
    if (it->is_null())
      throw vpException(vpException::ioError, "sequence.json: key \"%s\" has no value", key.c_str());
    return *it;
  }
  double number(const std::string &key) const
  {
    const nlohmann::json &v = value(key);
    const double x = v.is_number() ? v.get<double>() : std::nan("");
    if (!std::isfinite(x))
      throw vpException(vpException::ioError, "sequence.json: \"%s\" is not a finite number", key.c_str());
    return x;
  }
  std::string string(const std::string &key) const
  {
    const nlohmann::json &v = value(key);
    if (!v.is_string())
      throw vpException(vpException::ioError, "sequence.json: \"%s\" is not a string", key.c_str());
    return v.get<std::string>();
  }
  //! The leading numbers of array \e key (the callers check the count).
  std::vector<double> array(const std::string &key) const
  {
    const nlohmann::json &a = value(key);
    if (!a.is_array())
      throw vpException(vpException::ioError, "sequence.json: \"%s\" is not an array", key.c_str());
    std::vector<double> v;
    for (const nlohmann::json &x : a) {
      if (!x.is_number())
        break;
      v.push_back(x.get<double>());
    }
    return v;
  }

private:
  nlohmann::json m_json;
};

//! The whole file: a regular file of bounded size (never a FIFO or a device), UTF-8 byte order mark dropped.
std::string readFile(const std::string &path)
{
  return vpReadInputFile(path);
}

} // namespace

namespace {
// Number of codes of a family (ids 0 .. n - 1).
int familyCodes(vpDetectorAprilTag::vpAprilTagFamily family)
{
  switch (family) {
  case vpDetectorAprilTag::TAG_36h11:
    return 587;
  case vpDetectorAprilTag::TAG_25h9:
    return 35;
  case vpDetectorAprilTag::TAG_16h5:
    return 30;
  default:
    return 0;
  }
}

double integerIn(const FlatJson &js, const char *key, double lo, double hi)
{
  const double x = js.number(key);
  if (x != std::floor(x) || x < lo || x > hi)
    throw vpException(vpException::ioError, "sequence.json: \"%s\" = %.15g must be an integer in [%.15g, %.15g]", key,
                      x, lo, hi);
  return x;
}

// One states.csv cell: a number ("nan" and "inf" included, the recorder writes "nan" for undefined truth values).
bool parseCell(const std::string &cell, double &x)
{
  return vpStrictNumber(cell, x); // the whole cell: no trailing characters, no decimal comma
}

bool finite(const vpColVector &v)
{
  for (unsigned int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      return false;
  return true;
}
} // namespace

vpAprilTagSequence::vpAprilTagSequence(const std::string &dir) : m_dir(dir), m_bound(4, 0.0)
{
  const FlatJson js(readFile(vpIoTools::createFilePath(dir, "sequence.json")));
  m_width = static_cast<unsigned int>(integerIn(js, "image_width", 1, vpAprilTagFeatureDetector::maxImageSide));
  m_height = static_cast<unsigned int>(integerIn(js, "image_height", 1, vpAprilTagFeatureDetector::maxImageSide));
  vpAprilTagFeatureDetector::checkImageSize(m_width, m_height, "sequence.json: image_width x image_height");
  m_family = vpAprilTagTexture::familyFromString(js.string("tag_family"));
  m_tagSize = js.number("tag_size");
  if (!(m_tagSize >= vpAprilTagFeatureDetector::minTagSize && m_tagSize <= vpAprilTagFeatureDetector::maxTagSize))
    throw vpException(vpException::ioError, "sequence.json: tag_size %.15g m is not in [%.15g, %.15g] m", m_tagSize,
                      vpAprilTagFeatureDetector::minTagSize, vpAprilTagFeatureDetector::maxTagSize);
  m_tagId = static_cast<int>(integerIn(js, "tag_id", 0, familyCodes(m_family) - 1));
  m_dt = js.number("dt");
  if (!(m_dt > 0.0 && m_dt <= 10.0))
    throw vpException(vpException::ioError, "sequence.json: dt = %.15g s must be in (0, 10]", m_dt);
  m_rStar = js.number("r_star");
  if (!(m_rStar > 0.0 && m_rStar <= 1e4))
    throw vpException(vpException::ioError, "sequence.json: r_star = %.15g m must be in (0, 1e4]", m_rStar);
  const std::vector<double> b = js.array("bMc");
  if (b.size() != 16)
    throw vpException(vpException::ioError, "sequence.json: bMc must have 16 numbers");
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      m_bMc[i][j] = b[4 * i + j];
  bool bMcOk = true;
  for (double x : b)
    bMcOk = bMcOk && std::isfinite(x) && std::fabs(x) <= 1e3;
  if (!bMcOk || !m_bMc.isAnHomogeneousMatrix(1e-4))
    throw vpException(vpException::ioError, "sequence.json: bMc is not a finite homogeneous transformation");
  vpRotationMatrix bRc;
  m_bMc.extract(bRc);
  const vpMatrix R(bRc), RtR = R.t() * R;
  double orth = 0;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      orth = std::max(orth, std::fabs(RtR[i][j] - (i == j ? 1.0 : 0.0)));
  if (orth > 1e-4 || std::fabs(R.det() - 1.0) > 1e-4)
    throw vpException(vpException::ioError,
                      "sequence.json: the rotation of bMc is not a rotation (determinant %.9g, orthonormality error "
                      "%.3g; a rotation has determinant +1)",
                      R.det(), orth);
  const std::vector<double> bound = js.array("image_bound");
  if (bound.size() != 4)
    throw vpException(vpException::ioError, "sequence.json: image_bound must have 4 numbers");
  for (unsigned int i = 0; i < 4; ++i)
    m_bound[i] = bound[i];
  if (!(bound[0] >= 0.0 && bound[0] < bound[1] && bound[1] <= m_width && bound[2] >= 0.0 && bound[2] < bound[3] &&
        bound[3] <= m_height))
    throw vpException(
        vpException::ioError,
        "sequence.json: image_bound [%.15g, %.15g, %.15g, %.15g] must be increasing pairs inside the %ux%u image",
        bound[0], bound[1], bound[2], bound[3], m_width, m_height);

  const std::string xmlPath = vpIoTools::createFilePath(dir, "camera.xml");
  vpCheckCameraXml(xmlPath); // also: a regular file of bounded size, before the XML parser opens it
  vpXmlParserCamera xml;
  int parsed = vpXmlParserCamera::SEQUENCE_ERROR;
  try {
    parsed =
        xml.parse(m_cam, xmlPath, "Camera", vpCameraParameters::perspectiveProjWithoutDistortion, m_width, m_height);
  } catch (const vpException &) {
    throw;
  } catch (const std::exception &e) {
    throw vpException(vpException::ioError, "%s: cannot parse (%s)", xmlPath.c_str(), e.what());
  }
  if (parsed != vpXmlParserCamera::SEQUENCE_OK)
    throw vpException(vpException::ioError, "%s: no camera \"Camera\" of %ux%u", xmlPath.c_str(), m_width, m_height);
  vpAprilTagFeatureDetector::checkCamera(m_cam, xmlPath.c_str());
  if (!(m_cam.get_u0() >= 0.0 && m_cam.get_u0() <= m_width && m_cam.get_v0() >= 0.0 && m_cam.get_v0() <= m_height))
    throw vpException(vpException::ioError, "%s: principal point (%.15g, %.15g) is outside the %ux%u image",
                      xmlPath.c_str(), m_cam.get_u0(), m_cam.get_v0(), m_width, m_height);

  // states.csv: every column is found by its name, every row has exactly the header's cells, all of them numbers,
  // and row k is frame k (a reordered, duplicated or missing row is an error, not a silent re-pairing).
  std::istringstream csv(readFile(vpIoTools::createFilePath(dir, "states.csv")));
  std::string line;
  std::getline(csv, line); // header
  if (!line.empty() && line.back() == '\r')
    line.pop_back();
  std::map<std::string, size_t> col;
  size_t nCols = 0;
  {
    std::istringstream h(line);
    std::string name;
    for (; std::getline(h, name, ','); ++nCols)
      if (!col.emplace(name, nCols).second)
        throw vpException(vpException::ioError, "states.csv: column \"%s\" appears twice in the header", name.c_str());
  }
  const char *needed[] = {"frame", "time", "v_x", "v_y", "v_z",    "q_x",    "q_y",        "q_z",
                          "q_w",   "w_x",  "w_y", "w_z", "true_u", "true_v", "true_range", "true_in_image"};
  std::map<std::string, size_t> at;
  for (const char *c : needed) {
    auto it = col.find(c);
    if (it == col.end())
      throw vpException(vpException::ioError, "states.csv: missing column %s", c);
    at[c] = it->second;
  }
  size_t lineNo = 1;
  std::vector<double> v(nCols);
  while (std::getline(csv, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    if (line.empty())
      continue;
    std::istringstream r(line);
    std::string cell;
    size_t n = 0;
    while (std::getline(r, cell, ',')) {
      if (n < nCols && !parseCell(cell, v[n]))
        throw vpException(vpException::ioError, "states.csv line %zu: column %zu is \"%s\", not a number", lineNo,
                          n + 1, cell.c_str());
      ++n;
    }
    if (!line.empty() && line.back() == ',')
      ++n; // a trailing empty cell
    if (n != nCols)
      throw vpException(vpException::ioError, "states.csv line %zu: %zu cells, the header has %zu", lineNo, n, nCols);
    const double frame = v[at["frame"]];
    if (frame != static_cast<double>(m_states.size()))
      throw vpException(vpException::ioError,
                        "states.csv line %zu: frame %.15g where frame %zu is expected (rows must "
                        "list frames 0, 1, 2, ... in order)",
                        lineNo, frame, m_states.size());
    vpFrameState s;
    s.time = v[at["time"]];
    s.v_W = vpColVector({v[at["v_x"]], v[at["v_y"]], v[at["v_z"]]});
    s.q_WB = vpQuaternionVector(v[at["q_x"]], v[at["q_y"]], v[at["q_z"]], v[at["q_w"]]);
    s.w_B = vpColVector({v[at["w_x"]], v[at["w_y"]], v[at["w_z"]]});
    s.trueU = v[at["true_u"]];
    s.trueV = v[at["true_v"]];
    s.trueRange = v[at["true_range"]];
    s.trueInImage = v[at["true_in_image"]] != 0.0;
    // A row whose vehicle state is unusable is kept (it is one bad frame, not a bad sequence) and marked.
    const double qn = std::sqrt(s.q_WB.sumSquare());
    s.valid = std::isfinite(s.time) && finite(s.v_W) && finite(s.w_B) && std::isfinite(qn) &&
              std::fabs(qn - 1.0) < 1e-3 && s.v_W.frobeniusNorm() < 1e3 && s.w_B.frobeniusNorm() < 1e3;
    if (!m_states.empty() && std::isfinite(s.time) && std::isfinite(m_states.back().time) &&
        !(s.time > m_states.back().time))
      throw vpException(vpException::ioError, "states.csv line %zu: time %.15g does not increase", lineNo, s.time);
    m_states.push_back(s);
  }
  if (m_states.empty())
    throw vpException(vpException::ioError, "states.csv in %s has no frame", dir.c_str());
  if (js.has("frames")) {
    const double frames = integerIn(js, "frames", 1, 1e9);
    if (frames != static_cast<double>(m_states.size()))
      throw vpException(vpException::ioError, "states.csv has %zu rows but sequence.json says \"frames\": %.15g",
                        m_states.size(), frames);
  }
}

std::string vpAprilTagSequence::getFramePattern() const
{
  return vpIoTools::createFilePath(m_dir, "%06d.png");
}

namespace {
// Image size declared by a PNG (IHDR) or binary/ASCII PNM header; false when the header is neither.
bool declaredSize(const std::string &path, unsigned long long &w, unsigned long long &h)
{
  std::ifstream f(path, std::ios::binary);
  char head[512] = {0};
  f.read(head, sizeof(head));
  const std::streamsize n = f.gcount();
  const unsigned char *u = reinterpret_cast<const unsigned char *>(head);
  if (n >= 24 && std::string(head + 1, 3) == "PNG") {
    w = (static_cast<unsigned long long>(u[16]) << 24) | (u[17] << 16) | (u[18] << 8) | u[19];
    h = (static_cast<unsigned long long>(u[20]) << 24) | (u[21] << 16) | (u[22] << 8) | u[23];
    return true;
  }
  if (n >= 2 && head[0] == 'P' && head[1] >= '1' && head[1] <= '6') {
    // Magic, then width and height as decimal numbers, with whitespace and # comments in between.
    unsigned long long v[2] = {0, 0};
    std::streamsize i = 2;
    for (int k = 0; k < 2; ++k) {
      while (i < n && (std::isspace(u[i]) || head[i] == '#')) {
        if (head[i] == '#')
          while (i < n && head[i] != '\n')
            ++i;
        else
          ++i;
      }
      if (i >= n || !std::isdigit(u[i]))
        return false;
      while (i < n && std::isdigit(u[i]) && v[k] < 100000000ULL)
        v[k] = 10 * v[k] + static_cast<unsigned long long>(head[i++] - '0');
    }
    w = v[0];
    h = v[1];
    return true;
  }
  return false;
}
} // namespace

void vpAprilTagSequence::readImage(const std::string &path, vpImage<unsigned char> &I)
{
  vpCheckInputFile(path, 512u * 1024u * 1024u); // a regular file (never a FIFO or a device) of bounded size
  unsigned long long w = 0, h = 0;
  if (declaredSize(path, w, h) &&
      (w > vpAprilTagFeatureDetector::maxImageSide || h > vpAprilTagFeatureDetector::maxImageSide ||
       w * h > vpAprilTagFeatureDetector::maxImagePixels))
    throw vpException(vpException::ioError, "image \"%s\" declares an unsupported size %llux%llu", path.c_str(), w, h);
  try {
    // OpenCV's decoder: ViSP 3.5's own libpng reader leaks its row buffers on a truncated PNG.
    vpImageIo::read(I, path, vpImageIo::IO_OPENCV_BACKEND);
  } catch (const vpException &) {
    throw;
  } catch (const std::exception &e) {
    throw vpException(vpException::ioError, "cannot decode image \"%s\" (%s)", path.c_str(), e.what());
  }
  if (I.getSize() == 0)
    throw vpException(vpException::ioError, "image \"%s\" is empty", path.c_str());
}

std::string vpAprilTagSequence::getFramePath(unsigned int k) const
{
  char name[32];
  std::snprintf(name, sizeof(name), "%06u.png", k);
  return vpIoTools::createFilePath(m_dir, name);
}

const vpAprilTagSequence::vpFrameState &vpAprilTagSequence::getState(unsigned int k) const
{
  if (k >= m_states.size())
    throw vpException(vpException::badValue, "vpAprilTagSequence: frame %u out of range [0, %zu)", k, m_states.size());
  return m_states[k];
}
