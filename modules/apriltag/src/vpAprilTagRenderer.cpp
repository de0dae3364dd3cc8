/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/apriltag/vpAprilTagRenderer.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <visp3/common_app/vpInputFile.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImageFilter.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/io/vpImageIo.h>

#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagTexture.h>

vpAprilTagRenderer::vpAprilTagRenderer(const vpCameraParameters &cam, unsigned int width, unsigned int height)
    : m_cam(cam), m_width(width), m_height(height), m_rng(1)
{
  vpAprilTagFeatureDetector::checkImageSize(width, height, "vpAprilTagRenderer");
  vpAprilTagFeatureDetector::checkCamera(cam, "vpAprilTagRenderer");
  setTarget(m_family, m_id, m_tagSize, m_targetSize);
  setBackground("", m_bgSize, m_bgBehind);
}

std::unique_ptr<vpImageSimulator> vpAprilTagRenderer::makePlane(const vpImage<unsigned char> &texture, double half,
                                                                double z)
{
  auto sim = std::make_unique<vpImageSimulator>(vpImageSimulator::GRAY_SCALED);
  sim->setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
  // vpImageSimulator maps the corners onto the centres of the corner texels, so the plane spans the texel centres:
  // half a texel in from the square's edge (otherwise the tag is rendered W/(W-1) too large, a 1 % range bias).
  const double edge = half * (1.0 - 1.0 / texture.getWidth());
  // Corners in the order vpImageSimulator expects: top-left, top-right, bottom-right, bottom-left of the texture.
  vpColVector X[4];
  const double sx[4] = {-1.0, 1.0, 1.0, -1.0};
  const double sy[4] = {-1.0, -1.0, 1.0, 1.0};
  for (int i = 0; i < 4; ++i) {
    X[i].resize(3);
    X[i][0] = sx[i] * edge;
    X[i][1] = sy[i] * edge;
    X[i][2] = z;
  }
  sim->init(texture, X);
  return sim;
}

bool vpAprilTagRenderer::inFrontOfCamera(const vpHomogeneousMatrix &cMo, double half, double z)
{
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0}) {
      const double Zc = cMo[2][0] * sx * half + cMo[2][1] * sy * half + cMo[2][2] * z + cMo[2][3];
      if (Zc > 1e-3)
        return true;
    }
  return false;
}

void vpAprilTagRenderer::setTarget(vpDetectorAprilTag::vpAprilTagFamily family, int id, double tagSize,
                                   double targetSize, unsigned int pixelsPerBit)
{
  vpImage<unsigned char> T = vpAprilTagTexture::generate(family, id, tagSize, targetSize, pixelsPerBit); // throws
  const double texel = vpAprilTagTexture::texelSize(family, tagSize, pixelsPerBit);
  m_tagTexture = T;
  m_family = family;
  m_id = id;
  m_tagSize = tagSize;
  m_targetSize = texel * T.getWidth();
  m_targetSim = makePlane(m_tagTexture, 0.5 * m_targetSize, 0.0);
}

vpImage<unsigned char> vpAprilTagRenderer::generatedBackground(unsigned int side)
{
  vpImage<unsigned char> B(side, side);
  for (unsigned int i = 0; i < side; ++i) {
    for (unsigned int j = 0; j < side; ++j) {
      const double u = static_cast<double>(j) / side, v = static_cast<double>(i) / side;
      const double s = std::sin(2.0 * M_PI * (3.0 * u + 1.3 * v)) + 0.7 * std::sin(2.0 * M_PI * (7.1 * v - 2.3 * u)) +
                       0.4 * std::sin(2.0 * M_PI * 17.0 * (u * u + v * v));
      B[i][j] = static_cast<unsigned char>(std::clamp(128.0 + 45.0 * s, 0.0, 255.0));
    }
  }
  return B;
}

void vpAprilTagRenderer::setBackground(const std::string &imagePath, double size, double distanceBehind)
{
  if (!std::isfinite(size) || !std::isfinite(distanceBehind) || size <= 0.0 || distanceBehind <= 0.0)
    throw vpException(vpException::badValue, "vpAprilTagRenderer: background size and distance must be finite and > 0");
  std::string path = imagePath;
  if (path.empty()) {
    const std::string root = vpIoTools::getViSPImagesDataPath();
    if (!root.empty())
      path = vpIoTools::createFilePath(root, "Klimt/Klimt.pgm");
  }
  vpImage<unsigned char> B;
  bool generated = true;
  if (!path.empty() && vpIoTools::checkFilename(path)) {
    try {
      vpCheckInputFile(path, 512u * 1024u * 1024u); // a regular file: never a FIFO or a device
      vpImageIo::read(B, path);
      generated = B.getSize() == 0;
    } catch (const vpException &) {
      generated = true;
    }
  }
  if (generated)
    B = generatedBackground();
  m_bgTexture = B;
  m_generatedBackground = generated;
  m_bgSize = size;
  m_bgBehind = distanceBehind;
  m_bgSim = makePlane(m_bgTexture, 0.5 * m_bgSize, m_bgBehind);
}

unsigned int vpAprilTagRenderer::blurKernelSize(double sigma)
{
  // Kernel covering +-3 sigma, odd size as vpImageFilter requires.
  return std::max(3u, static_cast<unsigned int>(2 * std::ceil(3.0 * std::min(sigma, 1e6)) + 1));
}

void vpAprilTagRenderer::setBlur(double sigma)
{
  if (!std::isfinite(sigma) || sigma < 0.0)
    throw vpException(vpException::badValue, "vpAprilTagRenderer: blur sigma must be finite and >= 0");
  // The +-3 sigma kernel of render() must fit in the image (vpImageFilter reads past a smaller one).
  if (sigma > 0.0 && blurKernelSize(sigma) > std::min(m_width, m_height))
    throw vpException(vpException::badValue,
                      "vpAprilTagRenderer: blur sigma %.15g px needs a %.15g px kernel, larger than the %ux%u image "
                      "(at most sigma = %.15g px)",
                      sigma, 2.0 * std::ceil(3.0 * sigma) + 1.0, m_width, m_height,
                      std::floor((std::min(m_width, m_height) - 1) / 2) / 3.0);
  m_blurSigma = sigma;
}

void vpAprilTagRenderer::setNoise(double sigma, std::uint32_t seed)
{
  if (!std::isfinite(sigma) || sigma < 0.0)
    throw vpException(vpException::badValue, "vpAprilTagRenderer: noise sigma must be finite and >= 0");
  m_noiseSigma = sigma;
  m_rng.seed(seed);
}

void vpAprilTagRenderer::render(const vpHomogeneousMatrix &cMo, vpImage<unsigned char> &I)
{
  if (I.getWidth() != m_width || I.getHeight() != m_height)
    I.resize(m_height, m_width);
  I = m_fill;
  // Painter's order (background, then target) is exact: the target plane lies in front of the background plane
  // for every camera that sees the target's front face, and vpImageSimulator culls back faces.
  // vpImageSimulator (3.5) crashes on a plane entirely behind the camera: skip such planes.
  if (inFrontOfCamera(cMo, 0.5 * m_bgSize, m_bgBehind)) {
    m_bgSim->setCameraPosition(cMo);
    m_bgSim->getImage(I, m_cam);
  }
  if (inFrontOfCamera(cMo, 0.5 * m_targetSize, 0.0)) {
    m_targetSim->setCameraPosition(cMo);
    m_targetSim->getImage(I, m_cam);
  }

  if (m_blurSigma > 0.0) {
    const unsigned int size = blurKernelSize(m_blurSigma);
    vpImage<double> G;
    vpImageFilter::gaussianBlur(I, G, size, m_blurSigma);
    for (unsigned int k = 0; k < I.getSize(); ++k)
      I.bitmap[k] = static_cast<unsigned char>(std::clamp(std::lround(G.bitmap[k]), 0L, 255L));
  }
  if (m_noiseSigma > 0.0) {
    std::normal_distribution<double> noise(0.0, m_noiseSigma);
    for (unsigned int k = 0; k < I.getSize(); ++k)
      I.bitmap[k] = static_cast<unsigned char>(std::clamp(std::lround(I.bitmap[k] + noise(m_rng)), 0L, 255L));
  }
}
