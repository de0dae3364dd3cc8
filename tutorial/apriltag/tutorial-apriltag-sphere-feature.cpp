/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
//! \example tutorial-apriltag-sphere-feature.cpp
//! One image in, one JSON line per detected AprilTag out: pixel centre, unit bearing in the camera frame, range from
//! the tag pose and from its apparent size (the measurement a vpFeatureSphereSO3 is built from).
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include <visp3/core/vpException.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/io/vpImageIo.h>

#include <visp3/rendering/vpAprilTagFeatureDetector.h>
#include <visp3/rendering/vpAprilTagSequence.h>
#include <visp3/rendering/vpAprilTagTexture.h>

namespace {
void usage(const char *name)
{
  std::cout << "Usage: " << name
            << " --image F --tag-size S --fx FX --fy FY --u0 U0 --v0 V0 [--family 36h11] [-h]\n"
               "\n"
               "Detects the AprilTags of image F and prints, per tag, one JSON line\n"
               "  {\"id\": 3, \"u\": .., \"v\": .., \"bearing\": [x, y, z], \"range_pose\": .., \"range_size\": ..}\n"
               "with (u, v) the tag centre (pixels), the unit bearing of the centre in the camera frame, the range\n"
               "(m) from the tag pose and from the tag's apparent size (null when not available).\n"
               "\n"
               "  --image F       image file (any format vpImageIo reads; read as grayscale)\n"
               "  --tag-size S    side of the tag's black border (m), as vpDetectorAprilTag takes it\n"
               "  --fx, --fy      focal lengths (pixels)\n"
               "  --u0, --v0      principal point (pixels); no distortion\n"
               "  --family NAME   36h11 (default), 25h9 or 16h5\n"
               "  -h, --help      this help\n";
}

double parseNumber(const std::string &opt, const char *value)
{
  char *end = nullptr;
  const double x = std::strtod(value, &end);
  if (end == value || *end != '\0' || !std::isfinite(x))
    throw vpException(vpException::badValue, "option %s expects a finite number, got \"%s\"", opt.c_str(), value);
  return x;
}

std::string jsonNumber(double x)
{
  if (!std::isfinite(x))
    return "null";
  std::ostringstream os;
  os << std::setprecision(10) << x;
  return os.str();
}
} // namespace

int main(int argc, char **argv)
{
  try {
    std::string image, family = "36h11";
    double tagSize = -1.0, fx = -1.0, fy = -1.0, u0 = NAN, v0 = NAN;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "-h" || a == "--help") {
        usage(argv[0]);
        return EXIT_SUCCESS;
      }
      if (i + 1 >= argc)
        throw vpException(vpException::badValue, "option %s needs a value (see -h)", a.c_str());
      const char *val = argv[++i];
      if (a == "--image")
        image = val;
      else if (a == "--family")
        family = val;
      else if (a == "--tag-size")
        tagSize = parseNumber(a, val);
      else if (a == "--fx")
        fx = parseNumber(a, val);
      else if (a == "--fy")
        fy = parseNumber(a, val);
      else if (a == "--u0")
        u0 = parseNumber(a, val);
      else if (a == "--v0")
        v0 = parseNumber(a, val);
      else
        throw vpException(vpException::badValue, "unknown option %s (see -h)", a.c_str());
    }
    if (image.empty())
      throw vpException(vpException::badValue, "--image is required (see -h)");
    if (!(tagSize > 0.0))
      throw vpException(vpException::badValue, "--tag-size is required and must be > 0");
    if (!(fx > 0.0) || !(fy > 0.0))
      throw vpException(vpException::badValue, "--fx and --fy are required and must be > 0");
    if (!std::isfinite(u0) || !std::isfinite(v0))
      throw vpException(vpException::badValue, "--u0 and --v0 are required");
    vpImage<unsigned char> I;
    vpAprilTagSequence::readImage(image, I); // checks the declared size before decoding
    const vpCameraParameters cam(fx, fy, u0, v0);
    vpAprilTagFeatureDetector detector(cam, tagSize, vpAprilTagTexture::familyFromString(family));
    for (const vpAprilTagDetection &d : detector.detect(I)) {
      std::cout << "{\"id\": " << d.id << ", \"u\": " << jsonNumber(d.centre.get_u())
                << ", \"v\": " << jsonNumber(d.centre.get_v()) << ", \"bearing\": [" << jsonNumber(d.bearing[0]) << ", "
                << jsonNumber(d.bearing[1]) << ", " << jsonNumber(d.bearing[2])
                << "], \"range_pose\": " << jsonNumber(d.rangePose) << ", \"range_size\": " << jsonNumber(d.rangeSize)
                << "}" << std::endl;
    }
    return EXIT_SUCCESS;
  } catch (const vpException &e) {
    std::cerr << "error: " << e.getStringMessage() << std::endl;
    return EXIT_FAILURE;
  } catch (const std::exception &e) {
    std::cerr << "error: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }
}
