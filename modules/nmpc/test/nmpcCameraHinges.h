/*
 * Test settings of the camera OCP (vpNMPCCameraOcp.h) under which every hinge can be active along a horizon: a
 * narrow image bound, a distance bound near the points and weights that differ per axis, so that a test sees each
 * term of the solver rows (image bound, distance, effort, change) and each twist axis with its own weight.
 */
#ifndef NMPC_CAMERA_HINGES_H
#define NMPC_CAMERA_HINGES_H

#include "vpNMPCCameraOcp.h"

//! Sets the weights, the normalised image bound and the distance bound of s (not N, dt, xiPrev nor the points).
inline void nmpcSetHingeWeights(vpNMPCCameraInternal::CameraProblem &s)
{
  s.sTangent = 1.3;
  s.sRange = 0.7;
  s.terminal = 2.0;
  s.sImage = 50;
  s.sDist = 40;
  for (int j = 0; j < 6; ++j) {
    s.sEffort[j] = 0.2 + 0.1 * j;
    s.sChange[j] = 0.5 + 0.05 * j;
  }
  s.xMin = -0.3;
  s.xMax = 0.25;
  s.yMin = -0.2;
  s.yMax = 0.3;
  s.epsImage = 0.05;
  s.rMin = 0.55;
  s.epsDist = 0.1;
}

#endif
