/*
 * The true camera geometry of the vpQuadrotorSimulator tests of vpServoNMPC: the camera of the scenarios (looking
 * along the body x axis, 0.1 m ahead of the centre of mass) and the vpFeatureSphereSO3 of a target point seen from a
 * simulated state, computed from the truth, not from the NMPC's model.
 */
#ifndef NMPC_QUADROTOR_CAMERA_H
#define NMPC_QUADROTOR_CAMERA_H

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/quadrotor/vpQuadrotorState.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>

//! Camera frame in the body frame: rotation R_BC (optical axis = body x) and position p_BC (m).
inline const vpRotationMatrix nmpcR_BC{0, 0, 1, -1, 0, 0, 0, -1, 0};
inline const vpColVector nmpcP_BC{0.1, 0.0, 0.0};

//! The target point pT (world) in the camera frame of the vehicle in state x.
inline vpColVector nmpcCameraPoint(const vpQuadrotorState &x, const vpColVector &pT)
{
  return nmpcR_BC.t() * (x.wRb().t() * (pT - x.p_W) - nmpcP_BC);
}

//! The spherical feature (bearing, range) of pT seen from state x.
inline vpFeatureSphereSO3 nmpcTrueFeature(const vpQuadrotorState &x, const vpColVector &pT)
{
  const vpColVector c = nmpcCameraPoint(x, pT);
  vpFeatureSphereSO3 s;
  const double r = c.frobeniusNorm();
  s.buildFrom(c / r, r);
  return s;
}

#endif
