/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpAnnotatedFrames.h>

#include <algorithm>
#include <cstdio>

namespace {
//! The sequence's image bound (u_min, u_max, v_min, v_max) as a rectangle.
vpRect boundRect(const vpAprilTagSequence &seq)
{
  const vpColVector b = seq.getImageBound();
  return vpRect(vpImagePoint(b[2], b[0]), vpImagePoint(b[3], b[1]));
}
} // namespace

std::vector<bool> vpSavedFrames(int nFrames, int nSave)
{
  std::vector<bool> saved(static_cast<size_t>(std::max(0, nFrames)), false);
  const int n = std::min(nSave, nFrames);
  for (int i = 0; i < n; ++i)
    saved[static_cast<size_t>(n > 1 ? static_cast<long long>(i) * (nFrames - 1) / (n - 1) : 0)] = true;
  return saved;
}

vpAnnotatedFrames::vpAnnotatedFrames(bool display, int saveFrames, int nFrames, const vpAprilTagSequence &seq)
    : m_display(display), m_saved(vpSavedFrames(nFrames, saveFrames)), m_C(seq.getHeight(), seq.getWidth()),
      m_bound(boundRect(seq))
{
  m_viewer.open(m_C, display);
}

void vpAnnotatedFrames::draw(int k, const vpImage<unsigned char> &I, bool found, const vpAprilTagDetection &d,
                             const vpAprilTagSequence::vpFrameState &x, const std::vector<vpImagePoint> &predicted,
                             vpOutputFolder &folder)
{
  vpAnnotateFrame(I, m_C, m_bound, found, d, x.trueU, x.trueV, predicted);
  m_viewer.show(m_C);
  if (m_display)
    return;
  char name[40];
  std::snprintf(name, sizeof(name), "annotated_%06d.png", k);
  folder.writeImage(name, m_C); // encoded in memory, written new and checked, renamed
}
