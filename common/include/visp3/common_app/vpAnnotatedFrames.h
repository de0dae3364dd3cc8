/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpAnnotatedFrames.h
  \brief The annotated frames of a recorded-sequence run: shown in a window with --display, else a few of them
  written to the output folder.
*/
#ifndef VP_ANNOTATED_FRAMES_H
#define VP_ANNOTATED_FRAMES_H

#include <visp3/apriltag/vpAprilTagDetection.h>
#include <visp3/apriltag/vpAprilTagSequence.h>
#include <visp3/common_app/vpFrameViewer.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/core/vpRect.h>

#include <vector>

/*!
  Which of the \e nFrames frames get an annotated copy: \e nSave of them (at most all), evenly spaced, first and last
  included.
*/
std::vector<bool> vpSavedFrames(int nFrames, int nSave);

/*!
  \class vpAnnotatedFrames
  \brief Every usable frame shown in the vpDisplayX window with \e display, else \e saveFrames of them (vpSavedFrames())
  written to the output folder as annotated_%06d.png.
*/
class vpAnnotatedFrames
{
public:
  vpAnnotatedFrames(bool display, int saveFrames, int nFrames, const vpAprilTagSequence &seq);
  //! Whether frame \e k is drawn (shown or written); never a bad frame.
  bool wanted(int k, bool frameOk) const { return frameOk && (m_display || m_saved[static_cast<size_t>(k)]); }
  //! Draws frame \e k (vpAnnotateFrame()) with the predicted feature path, shows it and, headless, writes it.
  void draw(int k, const vpImage<unsigned char> &I, bool found, const vpAprilTagDetection &d,
            const vpAprilTagSequence::vpFrameState &x, const std::vector<vpImagePoint> &predicted,
            vpOutputFolder &folder);

private:
  bool m_display;
  std::vector<bool> m_saved;
  vpImage<vpRGBa> m_C;
  vpRect m_bound;
  vpFrameViewer m_viewer;
};

#endif
