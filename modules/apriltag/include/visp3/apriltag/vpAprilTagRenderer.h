/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpAprilTagRenderer.h
  \brief Grayscale camera view of a planar AprilTag target over a textured background (vpImageSimulator).
*/
#ifndef VP_APRILTAG_RENDERER_H
#define VP_APRILTAG_RENDERER_H

#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/detection/vpDetectorAprilTag.h>
#include <visp3/robot/vpImageSimulator.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpAprilTagRenderer
  \ingroup group_apriltag
  \brief Renders what a pinhole camera sees of a square AprilTag target: the tag (vpAprilTagTexture) with its white
  quiet zone, in front of a large textured background plane, over a uniform grey fill elsewhere.

  Target frame O (the frame of \f${}^C M_O\f$): origin at the tag centre, \f$x_O\f$ to the right and
  \f$y_O\f$ down as a viewer in front of the tag sees it, \f$z_O = x_O \times y_O\f$ pointing away from that
  viewer, into the target. A camera with \f${}^C M_O = (\mathbf{I}, (0, 0, Z))\f$ sees the tag upright,
  centred, at distance \f$Z\f$. The target occupies \f$|x|, |y| \le D/2\f$ in the plane \f$z_O = 0\f$; the
  background is a square of side \f$B\f$ in the plane \f$z_O = b\f$ behind it (parallel, attached to the target).

  The background texture is ViSP's `Klimt/Klimt.pgm` from visp-images-data (vpIoTools::getViSPImagesDataPath()),
  or an image given by setBackgroundImage(), or, when neither can be read, a generated smooth pattern
  (rendering never fails for a missing data set). Images are rendered with bilinear interpolation.

  Optional image degradations, applied in this order: a Gaussian blur of standard deviation \f$\sigma_b\f$ pixels,
  then additive Gaussian noise of standard deviation \f$\sigma_n\f$ grey levels drawn from a std::mt19937 seeded
  by setNoise(): a sequence of renders is bit-for-bit reproducible.

  \code
  vpCameraParameters cam(376, 376, 376, 240);
  vpAprilTagRenderer renderer(cam, 752, 480);
  renderer.setTarget(vpDetectorAprilTag::TAG_36h11, 0, 0.16, 0.30);
  vpImage<unsigned char> I;
  renderer.render(vpHomogeneousMatrix(0.0, 0.0, 1.5, 0.0, 0.0, 0.0), I);
  \endcode
*/
class VISPNMPC_EXPORT vpAprilTagRenderer
{
public:
  /*!
    Camera without distortion and image size (pixels). The target defaults to a 36h11 tag, id 0, black border
    0.16 m on a 0.30 m white square; the background to a 12 m square 1 m behind the target.
    \exception vpException::badValue on an image size or intrinsics that vpAprilTagFeatureDetector::checkImageSize()
    or vpAprilTagFeatureDetector::checkCamera() refuse.
  */
  vpAprilTagRenderer(const vpCameraParameters &cam, unsigned int width, unsigned int height);

  /*!
    Set the tag and the target.
    \param family : tag family (see vpAprilTagTexture).
    \param id : tag id.
    \param tagSize : black border side \f$d\f$ (m), > 0, as vpDetectorAprilTag takes it.
    \param targetSize : side \f$D\f$ (m) of the white square carrying the tag.
    \param pixelsPerBit : texels per tag bit.
    \exception vpException::badValue on inconsistent values (the renderer keeps its previous target).
  */
  void setTarget(vpDetectorAprilTag::vpAprilTagFamily family, int id, double tagSize, double targetSize,
                 unsigned int pixelsPerBit = 10);

  /*!
    Set the background plane: image file (empty: ViSP's Klimt image, or the generated pattern if it is missing),
    side \f$B\f$ (m, > 0) and distance \f$b\f$ (m, > 0) behind the target plane. An unreadable file falls back to
    the generated pattern (see usesGeneratedBackground()).
    \exception vpException::badValue on a non-positive or non-finite size or distance.
  */
  void setBackground(const std::string &imagePath, double size, double distanceBehind);

  /*! Grey level of pixels that see neither target nor background (default 128). */
  void setFillGrey(unsigned char grey) { m_fill = grey; }

  /*!
    Gaussian blur of standard deviation \e sigma pixels (0 disables it, the default).
    \exception vpException::badValue on a negative or non-finite sigma, or one whose +-3 sigma kernel is larger
    than the image.
  */
  void setBlur(double sigma);

  /*!
    Additive Gaussian noise of standard deviation \e sigma grey levels (0 disables it, the default), from a
    generator seeded with \e seed (re-seeded at each call).
    \exception vpException::badValue on a negative or non-finite sigma.
  */
  void setNoise(double sigma, std::uint32_t seed = 1);

  /*!
    Render the view for the target pose \f${}^C M_O\f$. \e I is resized to the camera resolution.
  */
  void render(const vpHomogeneousMatrix &cMo, vpImage<unsigned char> &I);

  //! Camera intrinsics.
  const vpCameraParameters &getCameraParameters() const { return m_cam; }
  //! Image width (pixels).
  unsigned int getWidth() const { return m_width; }
  //! Image height (pixels).
  unsigned int getHeight() const { return m_height; }
  //! Tag black border side \f$d\f$ (m).
  double getTagSize() const { return m_tagSize; }
  //! Side \f$D\f$ of the rendered white target (m), after rounding to whole texels.
  double getTargetSize() const { return m_targetSize; }
  //! Tag family.
  vpDetectorAprilTag::vpAprilTagFamily getFamily() const { return m_family; }
  //! Tag id.
  int getTagId() const { return m_id; }
  //! True when the background is the generated pattern (no image could be read).
  bool usesGeneratedBackground() const { return m_generatedBackground; }

  /*!
    The generated background pattern (deterministic): smooth sums of sines with no square, tag-like structure.
  */
  static vpImage<unsigned char> generatedBackground(unsigned int side = 512);

private:
  static unsigned int blurKernelSize(double sigma);
  static bool inFrontOfCamera(const vpHomogeneousMatrix &cMo, double half, double z);
  static std::unique_ptr<vpImageSimulator> makePlane(const vpImage<unsigned char> &texture, double half, double z);

  vpCameraParameters m_cam;
  unsigned int m_width;
  unsigned int m_height;
  vpDetectorAprilTag::vpAprilTagFamily m_family = vpDetectorAprilTag::TAG_36h11;
  int m_id = 0;
  double m_tagSize = 0.16;
  double m_targetSize = 0.30;
  double m_bgSize = 12.0;
  double m_bgBehind = 1.0;
  bool m_generatedBackground = false;
  unsigned char m_fill = 128;
  double m_blurSigma = 0.0;
  double m_noiseSigma = 0.0;
  std::mt19937 m_rng;
  vpImage<unsigned char> m_tagTexture;
  vpImage<unsigned char> m_bgTexture;
  // Re-initialising a vpImageSimulator (a second init()) crashes in ViSP 3.5, so each plane change builds a new one.
  std::unique_ptr<vpImageSimulator> m_targetSim;
  std::unique_ptr<vpImageSimulator> m_bgSim;
};

#endif
