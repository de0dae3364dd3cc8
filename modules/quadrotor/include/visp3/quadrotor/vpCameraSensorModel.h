/*
 * Front-looking pinhole camera rigidly mounted on the quadrotor, with a noisy, delayed, lossy measurement model.
 */
#ifndef VP_CAMERA_SENSOR_MODEL_H
#define VP_CAMERA_SENSOR_MODEL_H

#include <deque>
#include <random>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/quadrotor/vpCameraMeasurement.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpCameraSensorModel
  \ingroup group_quadrotor
  \brief Pinhole camera on the quadrotor: extrinsics, intrinsics, image size and a measurement model of a point
  target with pixel noise, relative range noise, dropouts in bursts and latency.

  Extrinsics (frames of \ref design "doc/design.md"): \f$^B M_C = (R_{BC}, p_{BC})\f$ with
  \f$R_{BC} = R_y(-\text{tilt})\,R_{BC}^0\f$, \f$R_{BC}^0 = [[0,0,1],[-1,0,0],[0,-1,0]]\f$; a positive tilt raises the
  optical axis towards \f$+z_B\f$. The target in the camera frame is
  \f$^C p = R_{WC}^\top (p_T - p_{WC})\f$ with \f$^W M_C = {}^W M_B\,{}^B M_C\f$.

  Measurement model, one call of measure() per control step k:
  - pixel noise: \f$u, v\f$ += N(0, \f$\sigma_{px}^2\f$); range \f$r \leftarrow r (1 + N(0, \sigma_r^2))\f$;
  - dropouts: when not in a burst, a burst of exactly \c burst steps starts with probability
    \f$s = f / (L (1 - f) + f)\f$, so that the long-run dropped fraction is \f$f\f$ (with L = 1: i.i.d.
    Bernoulli(f));
  - latency: measure() at step k returns the sample taken at step k - latency (invalid during the first steps).
  All randomness comes from one seeded std::mt19937, so a run is reproducible.

  \code
  vpCameraParameters cam(376, 376, 376, 240);
  vpColVector p_BC(3, 0.0); p_BC[0] = 0.1;
  vpCameraSensorModel camera(cam, 752, 480, p_BC, 0.0);
  camera.setPixelNoise(1.0);
  camera.setDropout(0.05, 3);
  camera.setLatency(1);
  camera.setSeed(42);
  vpCameraMeasurement m = camera.measure(wMb, p_T); // target position p_T (world axes), once per control step
  \endcode
*/
class VISPNMPC_EXPORT vpCameraSensorModel
{
public:
  /*!
    \param cam : intrinsics (perspective projection without distortion is used).
    \param width, height : image size [px], > 0.
    \param p_BC : camera centre in the body frame [m] (3).
    \param tiltDeg : upward tilt of the optical axis [deg], |tilt| < 90.
    \exception vpException::badValue on invalid values.
  */
  vpCameraSensorModel(const vpCameraParameters &cam, unsigned int width, unsigned int height, const vpColVector &p_BC,
                      double tiltDeg);

  //! Pixel noise standard deviation [px] in [0, 1e6]. \exception vpException::badValue if out of range or non-finite.
  void setPixelNoise(double sigmaPx);
  //! Relative range noise standard deviation [-] in [0, 1e3]. \exception vpException::badValue if invalid.
  void setRangeNoise(double sigmaRel);
  /*!
    Dropout model: long-run dropped fraction \p fraction in [0, 1) and burst length \p burst >= 1 steps.
    \exception vpException::badValue if invalid.
  */
  void setDropout(double fraction, unsigned int burst = 1);
  //! Latency in control steps (>= 0). Clears the delay line.
  void setLatency(unsigned int steps);
  //! Seeds the random generator and clears the delay line, the burst state and the step counter.
  void setSeed(unsigned int seed);

  /*!
    Noise-free projection of the world point \p p_W for the body pose \p wMb. Does not consume randomness nor
    advance the step counter.
  */
  vpCameraMeasurement project(const vpHomogeneousMatrix &wMb, const vpColVector &p_W) const;

  /*!
    Measurement at the current control step (noise, dropouts, latency applied), then advances the step counter.
    \exception vpException::badValue on a non-finite pose or point.
  */
  vpCameraMeasurement measure(const vpHomogeneousMatrix &wMb, const vpColVector &p_W);

  //! Intrinsics.
  const vpCameraParameters &getCameraParameters() const { return m_cam; }
  //! Image width [px].
  unsigned int getWidth() const { return m_width; }
  //! Image height [px].
  unsigned int getHeight() const { return m_height; }
  //! Camera pose in the body frame \f$^B M_C\f$.
  const vpHomogeneousMatrix &get_bMc() const { return m_bMc; }
  //! Latency in control steps.
  unsigned int getLatency() const { return m_latency; }

private:
  vpCameraParameters m_cam;
  unsigned int m_width;
  unsigned int m_height;
  vpHomogeneousMatrix m_bMc;
  double m_pixelNoise;
  double m_rangeNoise;
  double m_dropoutFraction;
  unsigned int m_burst;
  unsigned int m_latency;
  std::mt19937 m_rng;
  std::normal_distribution<double> m_normal;
  std::uniform_real_distribution<double> m_uniform;
  unsigned int m_burstRemaining;
  int m_step;
  std::deque<vpCameraMeasurement> m_delay;
};

#endif
