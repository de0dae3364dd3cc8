/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
//! \example tutorial-apriltag-sphere-feature.cpp
//! One image in, one JSON line per detected AprilTag out: pixel centre, unit bearing in the camera frame, range from
//! the tag pose and from its apparent size (the measurement a vpFeatureSphereSO3 is built from).
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramJson.h>

#include <visp3/core/vpException.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/io/vpImageIo.h>

#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagSequence.h>
#include <visp3/apriltag/vpAprilTagTexture.h>

int main(int argc, char **argv)
{
  std::string image, family = "36h11";
  double tagSize = NAN, fx = NAN, fy = NAN, u0 = NAN, v0 = NAN;
  CLI::App app{"Detects the AprilTags of image F and prints, per tag, one JSON line\n"
               "  {\"id\": 3, \"u\": .., \"v\": .., \"bearing\": [x, y, z], \"range_pose\": .., \"range_size\": ..}\n"
               "with (u, v) the tag centre (pixels), the unit bearing of the centre in the camera frame, the range\n"
               "(m) from the tag pose and from the tag's apparent size (null when not available).",
               "tutorial-apriltag-sphere-feature"};
  app.add_option("--image", image, "image file (any format vpImageIo reads; read as grayscale), required")
      ->type_name("F");
  vpAddNumberOption(app, "--tag-size", tagSize, "side of the tag's black border [m], as vpDetectorAprilTag takes it");
  vpAddNumberOption(app, "--fx", fx, "focal length along u [px]");
  vpAddNumberOption(app, "--fy", fy, "focal length along v [px]");
  vpAddNumberOption(app, "--u0", u0, "principal point u [px] (no distortion)");
  vpAddNumberOption(app, "--v0", v0, "principal point v [px]");
  app.add_option("--family", family, "tag family: 36h11 (default), 25h9 or 16h5")->type_name("NAME");
  if (const int rc = vpParseCommandLine(app, argc, argv); rc >= 0)
    return rc;
  if (image.empty())
    return vpReportUsageError(app, "--image is required");
  if (!(tagSize > 0.0))
    return vpReportUsageError(app, "--tag-size is required and must be > 0");
  if (!(fx > 0.0) || !(fy > 0.0))
    return vpReportUsageError(app, "--fx and --fy are required and must be > 0");
  if (!std::isfinite(u0) || !std::isfinite(v0))
    return vpReportUsageError(app, "--u0 and --v0 are required");
  try {
    // The image and the detector built from the options: what they refuse is a bad input (exit 2).
    vpImage<unsigned char> I;
    vpReadInput([&] {
      vpAprilTagSequence::readImage(image, I); // checks the declared size before decoding
      vpAprilTagFeatureDetector::checkImageSize(I.getWidth(), I.getHeight(), image.c_str());
    });
    const vpCameraParameters cam(fx, fy, u0, v0);
    vpAprilTagFeatureDetector detector = vpReadInput(
        [&] { return vpAprilTagFeatureDetector(cam, tagSize, vpAprilTagTexture::familyFromString(family)); });
    for (const vpAprilTagDetection &d : detector.detect(I)) {
      const vpJson line = {
          {"id", d.id},
          {"u", vpJsonNumber(d.centre.get_u(), 10)},
          {"v", vpJsonNumber(d.centre.get_v(), 10)},
          {"bearing", {vpJsonNumber(d.bearing[0], 10), vpJsonNumber(d.bearing[1], 10), vpJsonNumber(d.bearing[2], 10)}},
          {"range_pose", vpJsonNumber(d.rangePose, 10)},
          {"range_size", vpJsonNumber(d.rangeSize, 10)}};
      std::cout << vpJsonLine(line) << std::endl;
    }
    return EXIT_SUCCESS;
  } catch (const std::exception &e) {
    return vpReportRunError(e);
  }
}
