/*
 * Independent truth plant for the vpServoNMPC tests and benchmark: a rigid quadrotor integrated at 1 kHz in world
 * coordinates (position, velocity, attitude) with a target point; the measurement is the true geometry (bearing and
 * range of the target in the camera), not the NMPC's internal model.
 */
#ifndef NMPC_TEST_PLANT_H
#define NMPC_TEST_PLANT_H

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/vispnmpc_config.h>

#include <algorithm>
#include <cmath>

struct nmpcTestPlant
{
  vpColVector p{0.0, 0.0, 1.0}; // body position, world
  vpColVector v{0.0, 0.0, 0.0}; // body velocity, world
  vpRotationMatrix R;           // R_WB
  vpColVector pT{20.0, 0.0, 1.0};
  vpColVector vT{0.0, 0.0, 0.0};
  bool moving = false; // moving scenario of doc/simulator.md (S path, speed ramped in over 1 s), else vT constant
  double t = 0;
  vpColVector p_BC{0.1, 0.0, 0.0};
  vpRotationMatrix R_BC{0, 0, 1, -1, 0, 0, 0, -1, 0};

  // Apply u = [c, w] for dt (substeps of 1 ms, attitude by the exact exponential of each substep).
  void step(const vpColVector &u, double dt)
  {
    const int n = std::max(1, static_cast<int>(std::lround(dt / 1e-3)));
    const double h = dt / n;
    const vpColVector g{0.0, 0.0, -vpStandardGravity};
    for (int i = 0; i < n; ++i) {
      const vpRotationMatrix Rm = R * vpRotationMatrix(vpThetaUVector(0.5 * h * u[1], 0.5 * h * u[2], 0.5 * h * u[3]));
      const vpColVector a = Rm * vpColVector{0.0, 0.0, u[0]} + g;
      p += h * v + 0.5 * h * h * a;
      v += h * a;
      R = R * vpRotationMatrix(vpThetaUVector(h * u[1], h * u[2], h * u[3]));
      t += h;
      if (moving) {
        const double w = 2 * M_PI / 4, tm = t - 0.5 * h;
        const double sm = tm >= 1 ? 1.0 : tm * tm * (3 - 2 * tm);
        pT += h * vpColVector{3.6 * sm, 3 * w * std::cos(w * tm) * sm, 0.0};
        const double s = t >= 1 ? 1.0 : t * t * (3 - 2 * t);
        vT = vpColVector{3.6 * s, 3 * w * std::cos(w * t) * s, 0.0};
      } else {
        pT += h * vT;
      }
    }
  }
  vpColVector cameraPoint() const { return R_BC.t() * (R.t() * (pT - p) - p_BC); }
  vpColVector bearing() const { return cameraPoint().normalize(); }
  double range() const { return cameraPoint().frobeniusNorm(); }
  vpQuaternionVector q() const { return vpQuaternionVector(R); }
  double pitchDeg() const { return vpMath::deg(std::asin(std::max(-1.0, std::min(1.0, -R[2][0])))); }
  double rollDeg() const { return vpMath::deg(std::atan2(R[2][1], R[2][2])); }
  // The target's own future motion over N steps of dt, in the form of vpServoNMPC::setTargetPrediction(): row k =
  // [displacement from now, velocity] at t + k dt. The target does not depend on the vehicle: a copy is stepped.
  vpMatrix futureTargetMotion(unsigned int N, double dt) const
  {
    nmpcTestPlant future = *this;
    vpMatrix D(N + 1, 6);
    for (unsigned int k = 0; k <= N; ++k) {
      for (unsigned int j = 0; j < 3; ++j) {
        D[k][j] = future.pT[j] - pT[j];
        D[k][3 + j] = future.vT[j];
      }
      future.step(vpColVector{vpStandardGravity, 0, 0, 0}, dt);
    }
    return D;
  }
  // Pixel of the target for fx = fy = 376, 752 x 480, and whether it lies inside the 557 x 336 bound.
  bool inBound() const
  {
    const vpColVector c = cameraPoint();
    if (c[2] <= 0)
      return false;
    const double u = 376 + 376 * c[0] / c[2], w = 240 + 376 * c[1] / c[2];
    return u >= 97.5 && u <= 654.5 && w >= 72 && w <= 408;
  }
};

#endif
