/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/rendering/vpAprilTagSequence.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <visp3/core/vpException.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/core/vpXmlParserCamera.h>

#include <visp3/rendering/vpAprilTagTexture.h>

namespace {
// sequence.json is flat (numbers, strings, one array of numbers), written by the recorder: a small scanner is
// enough and avoids a JSON dependency.
class FlatJson
{
public:
  explicit FlatJson(const std::string &text) : m_text(text) {}

  size_t valuePos(const std::string &key) const
  {
    const size_t k = m_text.find("\"" + key + "\"");
    if (k == std::string::npos)
      throw vpException(vpException::ioError, "sequence.json: missing key \"%s\"", key.c_str());
    const size_t colon = m_text.find(':', k);
    return m_text.find_first_not_of(" \t\r\n", colon + 1);
  }
  double number(const std::string &key) const
  {
    const size_t p = valuePos(key);
    char *end = nullptr;
    const double x = std::strtod(m_text.c_str() + p, &end);
    if (end == m_text.c_str() + p || !std::isfinite(x))
      throw vpException(vpException::ioError, "sequence.json: \"%s\" is not a finite number", key.c_str());
    return x;
  }
  std::string string(const std::string &key) const
  {
    const size_t p = valuePos(key);
    const size_t q = m_text.find('"', p + 1);
    if (m_text[p] != '"' || q == std::string::npos)
      throw vpException(vpException::ioError, "sequence.json: \"%s\" is not a string", key.c_str());
    return m_text.substr(p + 1, q - p - 1);
  }
  std::vector<double> array(const std::string &key) const
  {
    size_t p = valuePos(key);
    if (m_text[p] != '[')
      throw vpException(vpException::ioError, "sequence.json: \"%s\" is not an array", key.c_str());
    const size_t close = m_text.find(']', p);
    std::vector<double> v;
    ++p;
    while (p < close) {
      char *end = nullptr;
      const double x = std::strtod(m_text.c_str() + p, &end);
      if (end == m_text.c_str() + p)
        break;
      v.push_back(x);
      p = m_text.find_first_not_of(" ,\t\r\n", static_cast<size_t>(end - m_text.c_str()));
    }
    return v;
  }

private:
  std::string m_text;
};

std::string readFile(const std::string &path)
{
  std::ifstream f(path);
  if (!f)
    throw vpException(vpException::ioError, "cannot read %s", path.c_str());
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
} // namespace

vpAprilTagSequence::vpAprilTagSequence(const std::string &dir) : m_dir(dir), m_bound(4, 0.0)
{
  const FlatJson js(readFile(vpIoTools::createFilePath(dir, "sequence.json")));
  m_width = static_cast<unsigned int>(js.number("image_width"));
  m_height = static_cast<unsigned int>(js.number("image_height"));
  m_tagSize = js.number("tag_size");
  m_tagId = static_cast<int>(js.number("tag_id"));
  m_family = vpAprilTagTexture::familyFromString(js.string("tag_family"));
  m_dt = js.number("dt");
  m_rStar = js.number("r_star");
  const std::vector<double> b = js.array("bMc");
  if (b.size() != 16)
    throw vpException(vpException::ioError, "sequence.json: bMc must have 16 numbers");
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      m_bMc[i][j] = b[4 * i + j];
  const std::vector<double> bound = js.array("image_bound");
  if (bound.size() != 4)
    throw vpException(vpException::ioError, "sequence.json: image_bound must have 4 numbers");
  for (unsigned int i = 0; i < 4; ++i)
    m_bound[i] = bound[i];
  if (!(m_tagSize > 0.0) || !(m_dt > 0.0) || m_width == 0 || m_height == 0)
    throw vpException(vpException::ioError, "sequence.json: invalid tag size, dt or image size");

  const std::string xmlPath = vpIoTools::createFilePath(dir, "camera.xml");
  if (!vpIoTools::checkFilename(xmlPath))
    throw vpException(vpException::ioError, "cannot read %s", xmlPath.c_str());
  vpXmlParserCamera xml;
  if (xml.parse(m_cam, xmlPath, "Camera", vpCameraParameters::perspectiveProjWithoutDistortion, m_width, m_height) !=
      vpXmlParserCamera::SEQUENCE_OK)
    throw vpException(vpException::ioError, "%s: no camera \"Camera\" of %ux%u", xmlPath.c_str(), m_width, m_height);

  std::istringstream csv(readFile(vpIoTools::createFilePath(dir, "states.csv")));
  std::string line;
  std::getline(csv, line); // header
  std::map<std::string, size_t> col;
  {
    std::istringstream h(line);
    std::string name;
    for (size_t i = 0; std::getline(h, name, ','); ++i)
      col[name] = i;
  }
  for (const char *c : {"time", "v_x", "q_x", "w_x", "true_u", "true_v", "true_range", "true_in_image"})
    if (!col.count(c))
      throw vpException(vpException::ioError, "states.csv: missing column %s", c);
  while (std::getline(csv, line)) {
    if (line.empty())
      continue;
    std::vector<double> v;
    std::istringstream r(line);
    std::string cell;
    while (std::getline(r, cell, ','))
      v.push_back(std::strtod(cell.c_str(), nullptr)); // "nan" parses as NaN
    if (v.size() < col.size())
      throw vpException(vpException::ioError, "states.csv: short row %zu", m_states.size() + 1);
    vpFrameState s;
    s.time = v[col["time"]];
    s.v_W = vpColVector({v[col["v_x"]], v[col["v_x"] + 1], v[col["v_x"] + 2]});
    s.q_WB = vpQuaternionVector(v[col["q_x"]], v[col["q_x"] + 1], v[col["q_x"] + 2], v[col["q_x"] + 3]);
    s.w_B = vpColVector({v[col["w_x"]], v[col["w_x"] + 1], v[col["w_x"] + 2]});
    s.trueU = v[col["true_u"]];
    s.trueV = v[col["true_v"]];
    s.trueRange = v[col["true_range"]];
    s.trueInImage = v[col["true_in_image"]] != 0.0;
    m_states.push_back(s);
  }
  if (m_states.empty())
    throw vpException(vpException::ioError, "states.csv in %s has no frame", dir.c_str());
}

std::string vpAprilTagSequence::getFramePattern() const
{
  return vpIoTools::createFilePath(m_dir, "%06d.png");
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
