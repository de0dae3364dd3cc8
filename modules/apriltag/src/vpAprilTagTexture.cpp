/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/apriltag/vpAprilTagTexture.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include <visp3/core/vpException.h>

#include <apriltag/apriltag.h>
#include <apriltag/common/image_types.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>

namespace {
// RAII owner of an apriltag family: the library hands out malloc'ed structs with a matching destroy function.
struct FamilyDeleter
{
  void (*destroy)(apriltag_family_t *);
  void operator()(apriltag_family_t *tf) const
  {
    if (tf)
      destroy(tf);
  }
};
using FamilyPtr = std::unique_ptr<apriltag_family_t, FamilyDeleter>;

FamilyPtr createFamily(vpDetectorAprilTag::vpAprilTagFamily family)
{
  switch (family) {
  case vpDetectorAprilTag::TAG_36h11:
    return FamilyPtr(tag36h11_create(), FamilyDeleter{tag36h11_destroy});
  case vpDetectorAprilTag::TAG_25h9:
    return FamilyPtr(tag25h9_create(), FamilyDeleter{tag25h9_destroy});
  case vpDetectorAprilTag::TAG_16h5:
    return FamilyPtr(tag16h5_create(), FamilyDeleter{tag16h5_destroy});
  default:
    throw vpException(vpException::badValue, "vpAprilTagTexture: unsupported tag family (use 36h11, 25h9 or 16h5)");
  }
}

// Debian's libapriltag exports image_u8_destroy() with C++ linkage (a mangled symbol) while its header declares it
// extern "C", so it cannot be linked; release the image exactly as that function does (two calloc'ed blocks).
struct ImageDeleter
{
  void operator()(image_u8_t *im) const
  {
    if (im) {
      std::free(im->buf);
      std::free(im);
    }
  }
};
} // namespace

int vpAprilTagTexture::borderWidthBits(vpDetectorAprilTag::vpAprilTagFamily family)
{
  return createFamily(family)->width_at_border;
}

double vpAprilTagTexture::texelSize(vpDetectorAprilTag::vpAprilTagFamily family, double tagSize,
                                    unsigned int pixelsPerBit)
{
  return tagSize / borderWidthBits(family) / std::max(1u, pixelsPerBit);
}

vpDetectorAprilTag::vpAprilTagFamily vpAprilTagTexture::familyFromString(const std::string &name)
{
  std::string n = name;
  if (n.rfind("tag", 0) == 0)
    n = n.substr(3);
  if (n == "36h11")
    return vpDetectorAprilTag::TAG_36h11;
  if (n == "25h9")
    return vpDetectorAprilTag::TAG_25h9;
  if (n == "16h5")
    return vpDetectorAprilTag::TAG_16h5;
  throw vpException(vpException::badValue, "unknown AprilTag family \"%s\" (use 36h11, 25h9 or 16h5)", name.c_str());
}

vpImage<unsigned char> vpAprilTagTexture::generate(vpDetectorAprilTag::vpAprilTagFamily family, int id, double tagSize,
                                                   double targetSize, unsigned int pixelsPerBit)
{
  if (!std::isfinite(tagSize) || !std::isfinite(targetSize) || tagSize <= 0.0 || pixelsPerBit == 0)
    throw vpException(vpException::badValue, "vpAprilTagTexture: tag size must be finite and > 0, pixelsPerBit >= 1");
  FamilyPtr tf = createFamily(family);
  if (id < 0 || static_cast<uint32_t>(id) >= tf->ncodes)
    throw vpException(vpException::badValue, "vpAprilTagTexture: tag id %d out of range [0, %u)", id, tf->ncodes);
  const double bit = tagSize / tf->width_at_border; // metres per bit
  const double minTarget = bit * tf->total_width;
  if (targetSize < minTarget * (1.0 - 1e-9))
    throw vpException(vpException::badValue,
                      "vpAprilTagTexture: target size %.15g m is smaller than the tag with its "
                      "white ring (%.15g m)",
                      targetSize, minTarget);

  std::unique_ptr<image_u8_t, ImageDeleter> tagIm(apriltag_to_image(tf.get(), id));
  if (!tagIm)
    throw vpException(vpException::fatalError, "vpAprilTagTexture: apriltag_to_image() failed");

  // Same parity as the tag so that the tag centre falls exactly on the texture centre (no half-texel bias).
  const unsigned int tagSide = static_cast<unsigned int>(tf->total_width) * pixelsPerBit;
  const long margin = std::max(0L, std::lround((targetSize / bit * pixelsPerBit - tagSide) / 2.0));
  const unsigned int off = static_cast<unsigned int>(margin);
  const unsigned int side = tagSide + 2 * off;
  vpImage<unsigned char> T(side, side, 255);
  for (unsigned int r = 0; r < tagSide; ++r) {
    const uint8_t *row = tagIm->buf + (r / pixelsPerBit) * tagIm->stride;
    for (unsigned int c = 0; c < tagSide; ++c)
      T[off + r][off + c] = row[c / pixelsPerBit];
  }
  return T;
}
