/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpAprilTagTexture.h
  \brief Texture of a planar AprilTag target generated from the apriltag library (no downloaded assets).
*/
#ifndef VP_APRILTAG_TEXTURE_H
#define VP_APRILTAG_TEXTURE_H

#include <visp3/core/vpImage.h>
#include <visp3/detection/vpDetectorAprilTag.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpAprilTagTexture
  \ingroup group_apriltag
  \brief Grayscale texture of a square planar target carrying one AprilTag centred on a white quiet zone.

  The tag bits come from the apriltag library (`apriltag_to_image()`); one bit is drawn as \e pixelsPerBit x
  \e pixelsPerBit texels (nearest neighbour, so edges stay sharp). The tag size \f$d\f$ is the side of the black
  border, as vpDetectorAprilTag::getPose() takes it: for 36h11 the black square is 8 bits wide, so one bit is
  \f$d/8\f$ metres. The target of side \f$D \ge d\,(w_{total}/w_{border})\f$ is white outside the tag (the quiet
  zone the detector needs). One texel is exactly \f$d / (w_{border}\,p)\f$ metres and the texture side is the nearest
  count of texels to \f$D\f$ that keeps the tag exactly centred; texelSize() gives the metric size of one texel.

  Supported families: TAG_36h11 (default), TAG_25h9, TAG_16h5 (the families with a black border and a white
  outer ring); others throw.

  \code
  vpImage<unsigned char> T = vpAprilTagTexture::generate(vpDetectorAprilTag::TAG_36h11, 0, 0.16, 0.30);
  \endcode
*/
class VISPNMPC_EXPORT vpAprilTagTexture
{
public:
  /*!
    Generate the texture of the target.
    \param family : tag family.
    \param id : tag id, 0 <= id < number of codes of the family.
    \param tagSize : side of the black border \f$d\f$ (m), > 0.
    \param targetSize : side of the whole square target \f$D\f$ (m), at least the tag with its one-bit white ring.
    \param pixelsPerBit : texels per tag bit (>= 1).
    \exception vpException::badValue on an unsupported family, an out-of-range id or inconsistent sizes.
  */
  static vpImage<unsigned char> generate(vpDetectorAprilTag::vpAprilTagFamily family, int id, double tagSize,
                                         double targetSize, unsigned int pixelsPerBit = 10);

  /*!
    Metric size (m) of one texel of generate(family, ., tagSize, ., pixelsPerBit).
    \exception vpException::badValue on an unsupported family.
  */
  static double texelSize(vpDetectorAprilTag::vpAprilTagFamily family, double tagSize, unsigned int pixelsPerBit);

  /*!
    Number of bits across the black border of a family (8 for 36h11, 7 for 25h9, 6 for 16h5).
    \exception vpException::badValue on an unsupported family.
  */
  static int borderWidthBits(vpDetectorAprilTag::vpAprilTagFamily family);

  /*!
    Parse a family name as the tutorials take it ("36h11", "tag36h11", "25h9", "16h5").
    \exception vpException::badValue on an unknown name.
  */
  static vpDetectorAprilTag::vpAprilTagFamily familyFromString(const std::string &name);
};

#endif
