/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpFrameViewer.h>

#include <visp3/core/vpException.h>
#include <visp3/core/vpImageConvert.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/gui/vpDisplayX.h>

#include <cmath>

void vpAnnotateFrame(const vpImage<unsigned char> &I, vpImage<vpRGBa> &C, const vpRect &bound, bool detected,
                     const vpAprilTagDetection &d, double trueU, double trueV,
                     const std::vector<vpImagePoint> &predicted)
{
  vpImageConvert::convert(I, C);
  vpImageDraw::drawRectangle(C, bound, vpColor::yellow, false, 1);
  if (std::isfinite(trueU) && std::isfinite(trueV))
    vpImageDraw::drawCross(C, vpImagePoint(trueV, trueU), 9, vpColor::blue, 1);
  if (detected) {
    vpImageDraw::drawPolygon(C, d.corners, vpColor::green, 1, true);
    vpImageDraw::drawCross(C, d.centre, 13, vpColor::green, 1);
  }
  for (size_t i = 1; i < predicted.size(); ++i)
    vpImageDraw::drawLine(C, predicted[i - 1], predicted[i], vpColor::red, 1);
}

class vpFrameViewer::Window
{
public:
#if defined(VISP_HAVE_X11)
  explicit Window(vpImage<vpRGBa> &C) : display(C, 0, 0, "AprilTag sequence") {}
  vpDisplayX display;
#endif
};

vpFrameViewer::vpFrameViewer() = default;
vpFrameViewer::~vpFrameViewer() = default;

void vpFrameViewer::open(vpImage<vpRGBa> &C, bool enabled)
{
  if (!enabled)
    return;
#if defined(VISP_HAVE_X11)
  m_window = std::make_unique<Window>(C);
#else
  (void)C;
  throw vpException(vpException::fatalError, "--display needs ViSP built with X11");
#endif
}

void vpFrameViewer::show(const vpImage<vpRGBa> &C)
{
  if (!m_window)
    return;
  vpDisplay::display(C);
  vpDisplay::flush(C);
}
