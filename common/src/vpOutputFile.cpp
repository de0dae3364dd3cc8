/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*
  The atomic file writer of an output folder: a file is created new under its temporary name, every write checked,
  and renamed into place when complete (vpOutputFile, vpOutputFolder::writeFile(), the PNG images).
*/
#include <visp3/common_app/vpOutputFolder.h>

#include "vpOutputFolderIo.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

using namespace vpOutputFolderIo;

class vpOutputFile::Buffer : public CheckedBuffer
{
public:
  using CheckedBuffer::CheckedBuffer;
};

vpOutputFile::vpOutputFile(vpOutputFolder &folder, const std::string &name)
    : std::ostream(nullptr), m_folder(folder), m_name(name)
{
  folder.enter(name);
  m_buf = std::make_unique<Buffer>(folder.createNew(vpOutputFolder::partialName(name)));
  rdbuf(m_buf.get());
}

vpOutputFile::~vpOutputFile()
{
  if (m_buf && m_buf->fd() >= 0) { // not committed: no half-written file stays
    m_buf->abandon();
    unlinkat(m_folder.m_fd, vpOutputFolder::partialName(m_name).c_str(), 0);
  }
}

void vpOutputFile::commit()
{
  const std::string partial = m_folder.path(vpOutputFolder::partialName(m_name));
  flush();
  const int e = m_buf->closeFile();
  if (e != 0) {
    unlinkat(m_folder.m_fd, vpOutputFolder::partialName(m_name).c_str(), 0);
    ioFailure("cannot write " + partial + " (" + errorText(e) + ")");
  }
  // The record says what the file holds before it takes its name: a file under a final name is always known.
  m_folder.recordContent(m_name, m_buf->fingerprint());
  m_folder.renameInside(vpOutputFolder::partialName(m_name), m_name);
}

void vpOutputFolder::writeFile(const std::string &name, const std::string &content)
{
  vpOutputFile f(*this, name);
  f.write(content.data(), static_cast<std::streamsize>(content.size()));
  f.commit();
}

void vpOutputFolder::writeImage(const std::string &name, const vpImage<vpRGBa> &I)
{
  cv::Mat m(static_cast<int>(I.getHeight()), static_cast<int>(I.getWidth()), CV_8UC3);
  for (unsigned int i = 0; i < I.getHeight(); ++i)
    for (unsigned int j = 0; j < I.getWidth(); ++j) {
      const vpRGBa &p = I[i][j];
      m.at<cv::Vec3b>(static_cast<int>(i), static_cast<int>(j)) = cv::Vec3b(p.B, p.G, p.R);
    }
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", m, png))
    ioFailure("cannot encode " + path(name) + " as PNG");
  writeFile(name, std::string(png.begin(), png.end()));
}

void vpOutputFolder::writeImage(const std::string &name, const vpImage<unsigned char> &I, int pngCompression)
{
  const cv::Mat m(static_cast<int>(I.getHeight()), static_cast<int>(I.getWidth()), CV_8UC1,
                  const_cast<unsigned char *>(I.bitmap));
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", m, png, {cv::IMWRITE_PNG_COMPRESSION, pngCompression}))
    ioFailure("cannot encode " + path(name) + " as PNG");
  writeFile(name, std::string(png.begin(), png.end()));
}
