/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpFrameViewer.h
  \brief The colour overlay of a tag frame (image bound, true target, detection, predicted feature path) and the
  optional vpDisplayX window that shows it.
*/
#ifndef VP_FRAME_VIEWER_H
#define VP_FRAME_VIEWER_H

#include <visp3/apriltag/vpAprilTagDetection.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/core/vpRect.h>

#include <memory>
#include <vector>

/*!
  Draws \e I into \e C with the image bound (yellow), the true target (blue cross, when \e trueU and \e trueV are
  finite), the detected tag outline and centre (green, when \e detected) and the \e predicted feature path (red).
*/
void vpAnnotateFrame(const vpImage<unsigned char> &I, vpImage<vpRGBa> &C, const vpRect &bound, bool detected,
                     const vpAprilTagDetection &d, double trueU, double trueV,
                     const std::vector<vpImagePoint> &predicted);

/*!
  \class vpFrameViewer
  \brief An optional vpDisplayX window: open() with \e enabled false shows nothing; --display without X11 support
  is a clear error.
*/
class vpFrameViewer
{
public:
  vpFrameViewer();
  ~vpFrameViewer();
  //! Opens the window on \e C when \e enabled. \exception vpException::fatalError without X11 support.
  void open(vpImage<vpRGBa> &C, bool enabled);
  //! Shows \e C in the window, if open.
  void show(const vpImage<vpRGBa> &C);

private:
  class Window;
  std::unique_ptr<Window> m_window;
};

#endif
