/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/apriltag/vpAprilTagDetectorOptions.h>

#include <cmath>

#include <visp3/core/vpException.h>

namespace {
void checkRange(double x, double lo, double hi, const char *field)
{
  if (!(x >= lo && x <= hi))
    throw vpException(vpException::badValue,
                      "vpAprilTagDetectorOptions: %s = %.15g is not a finite number in [%.15g, %.15g]", field, x, lo,
                      hi);
}
} // namespace

void vpAprilTagDetectorOptions::validate() const
{
  switch (family) {
  case vpDetectorAprilTag::TAG_36h11:
  case vpDetectorAprilTag::TAG_36h10:
  case vpDetectorAprilTag::TAG_36ARTOOLKIT:
  case vpDetectorAprilTag::TAG_25h9:
  case vpDetectorAprilTag::TAG_25h7:
  case vpDetectorAprilTag::TAG_16h5:
  case vpDetectorAprilTag::TAG_CIRCLE21h7:
  case vpDetectorAprilTag::TAG_CIRCLE49h12:
  case vpDetectorAprilTag::TAG_CUSTOM48h12:
  case vpDetectorAprilTag::TAG_STANDARD41h12:
  case vpDetectorAprilTag::TAG_STANDARD52h13:
    break;
  default:
    throw vpException(vpException::badValue, "vpAprilTagDetectorOptions: family = %d is not a known tag family",
                      static_cast<int>(family));
  }
  checkRange(decimation, 1.0, 8.0, "decimation");
  if (threads < 1 || threads > 64)
    throw vpException(vpException::badValue, "vpAprilTagDetectorOptions: threads = %d is not in [1, 64]", threads);
  checkRange(roiDecimation, 1.0, 8.0, "roiDecimation");
  checkRange(roiMarginPx, 0.0, 1e4, "roiMarginPx");
  checkRange(roiGrowth, 0.0, 100.0, "roiGrowth");
  if (adaptiveDecimationSide != 0.0)
    checkRange(adaptiveDecimationSide, 16.0, 1e4, "adaptiveDecimationSide");
  checkRange(roiMinSide, 8.0, 32767.0, "roiMinSide");
  if (roiMaxAge < 1 || roiMaxAge > 1000)
    throw vpException(vpException::badValue, "vpAprilTagDetectorOptions: roiMaxAge = %u is not in [1, 1000]",
                      roiMaxAge);
}
