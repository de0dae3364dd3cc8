/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpFeatureSphereSO3.h
  \brief Spherical image-point visual feature (bearing on \f$S^2\f$ through SO(3), and range).
*/
#ifndef VP_FEATURE_SPHERE_SO3_H
#define VP_FEATURE_SPHERE_SO3_H

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPoint.h>
#include <visp3/vispnmpc_config.h>
#include <visp3/visual_features/vpBasicFeature.h>

#include <visp3/sphere/vpSphereSO3.h>

/*!
  \class vpFeatureSphereSO3
  \ingroup group_sphere
  \brief Spherical point feature: the bearing \f$\mathbf{n}(\mathbf{q})\f$ of a 3D point seen from the camera,
  represented by a rotation \f$\mathbf{q}\f$ (see vpSphereSO3), and its range \f$r = \|{}^c\mathbf{P}\|\f$.

  For a static point and a camera twist \f$\mathbf{v} = (\mathbf{v}_c, \boldsymbol{\omega}_c)\f$ expressed in the
  camera frame, the tangent coordinates \f$\mathbf{a}\f$ (\f$\mathbf{q}(t+\delta t) = \mathbf{q}(t) \boxplus
  \mathbf{a}\f$) and the range evolve as
  \f[
    \dot{\mathbf{a}} = \mathbf{N}(\mathbf{q})^\top\left(-\frac{[\mathbf{n}]_\times}{r}\mathbf{v}_c
      - \boldsymbol{\omega}_c\right), \qquad \dot r = -\mathbf{n}^\top\mathbf{v}_c ,
  \f]
  hence the interaction matrix (rows selectTangent1(), selectTangent2(), selectRange())
  \f[
    \mathbf{L} = \begin{bmatrix} -\mathbf{N}^\top[\mathbf{n}]_\times / r & -\mathbf{N}^\top \\
                                  -\mathbf{n}^\top & \mathbf{0}_{1\times 3} \end{bmatrix} \in \mathbb{R}^{3\times 6}.
  \f]

  The error with respect to a desired feature \f$\mathbf{s}^*\f$ is expressed in the tangent plane of the CURRENT
  bearing, so that it matches this interaction matrix (\f$\dot{\mathbf{e}} = \mathbf{L}\mathbf{v}\f$ to first order):
  \f[
    \mathbf{e} = \begin{bmatrix} -(\mathbf{q}^* \boxminus \mathbf{q}) \\ r - r^* \end{bmatrix}.
  \f]
  Its tangent part has norm equal to the angle between current and desired bearings and decreases along the
  geodesic. Use it with vpServo::CURRENT (the default of vpServo::setInteractionMatrixType()); the matrix at the
  desired feature lives in another tangent plane.

  The feature vector \f$\mathbf{s}\f$ returned by get_s() has dimension 3: the tangent coordinates of the bearing at
  the identity element, \f$\mathbf{q} \boxminus \mathbf{q}_{id}\f$ (a chart around the optical axis, used only for
  display and logging), and the range \f$r\f$.

  The default-constructed feature (and duplicate(), hence the \f$\mathbf{s}^*\f$ that
  vpServo::addFeature(vpBasicFeature&) creates) is the identity element: bearing \f$(0,0,1)\f$, the optical axis,
  with range 1. Its tangent coordinates are \f$\mathbf{s} = (0, 0, 1)\f$.

  A bearing with \f$n_z \le 0\f$ is a valid feature (behind or beside the camera); only the image-plane inputs
  (buildFrom(double,double,double), pixels) are restricted to \f$n_z > 0\f$. Bad input (range \f$\le 0\f$, NaN or
  infinite values, a zero bearing) throws a vpFeatureException and leaves the feature unchanged.

  Usage in a classical IBVS loop:
  \code
  vpFeatureSphereSO3 s, s_star;
  s_star.buildFrom(vpColVector({0.0, 0.0, 1.0}), 0.5); // point on the optical axis at 0.5 m
  vpPoint P(0.1, 0.0, 0.0);
  P.track(cMo);                                        // compute the camera-frame coordinates
  s.buildFrom(P);
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT);
  task.setLambda(0.5);
  task.addFeature(s, s_star);
  vpColVector v = task.computeControlLaw();
  \endcode
*/
class VISPNMPC_EXPORT vpFeatureSphereSO3 : public vpBasicFeature
{
public:
  //! Identity element: bearing (0, 0, 1) and range 1.
  vpFeatureSphereSO3();
  //! Destructor.
  ~vpFeatureSphereSO3() override = default;
  //! Copy constructor (deep copy, as vpBasicFeature's).
  vpFeatureSphereSO3(const vpFeatureSphereSO3 &) = default;
  //! Copy assignment (safe for self-assignment, which vpBasicFeature::operator= is not).
  vpFeatureSphereSO3 &operator=(const vpFeatureSphereSO3 &other);

  /*!
    Builds from a point whose camera-frame coordinates \f${}^c\mathbf{P} = (X, Y, Z)\f$ are up to date
    (call vpPoint::changeFrame() or vpPoint::track() first): bearing \f${}^c\mathbf{P}/\|{}^c\mathbf{P}\|\f$,
    range \f$\|{}^c\mathbf{P}\|\f$. \f$Z \le 0\f$ is allowed.
    \exception vpFeatureException::badInitializationError if \f${}^c\mathbf{P}\f$ is zero or non-finite.
  */
  void buildFrom(const vpPoint &P);

  /*!
    Builds from normalized image coordinates and depth: \f${}^c\mathbf{P} = Z\,(x, y, 1)\f$.
    \exception vpFeatureException::badInitializationError if \f$Z \le 0\f$ or any value is non-finite.
  */
  void buildFrom(double x, double y, double Z);

  /*!
    Builds from a bearing (any non-zero 3-vector, normalised here) and a range.
    \exception vpFeatureException::badInitializationError if the bearing is not a finite non-zero 3-vector or
    \f$r \le 0\f$ or \f$r\f$ is non-finite.
  */
  void buildFrom(const vpColVector &bearing, double range);

  /*!
    Builds from a sphere element and a range.
    \exception vpFeatureException::badInitializationError if \f$r \le 0\f$ or \f$r\f$ is non-finite.
  */
  void buildFrom(const vpSphereSO3 &q, double range);

  /*!
    Builds from a pixel and the camera intrinsics (bearing of the pixel ray) and a range.
    \exception vpFeatureException::badInitializationError if a value is non-finite or \f$r \le 0\f$.
  */
  void buildFrom(const vpImagePoint &ip, const vpCameraParameters &cam, double range);

  //! The sphere element \f$\mathbf{q}\f$.
  const vpSphereSO3 &getSphereElement() const { return m_q; }
  //! The unit bearing \f$\mathbf{n}(\mathbf{q})\f$ (camera frame).
  vpColVector getBearing() const { return m_q.bearing(); }
  //! The range \f$r\f$ (m).
  double getRange() const { return s[2]; }

  //! Resets to the identity element (bearing (0, 0, 1), range 1); called by vpServo on the s* it creates.
  void init() override;

  //! New default-constructed (identity) feature, owned by the caller (vpServo deletes the ones it creates).
  vpFeatureSphereSO3 *duplicate() const override;

  /*!
    Error \f$\mathbf{e} = (-(\mathbf{q}^* \boxminus \mathbf{q}),\ r - r^*)\f$, rows picked by \e select.
    \param s_star : desired feature, must be a vpFeatureSphereSO3.
    \param select : bit mask of selectTangent1(), selectTangent2(), selectRange().
    \exception vpFeatureException::badInitializationError if \e s_star is not a vpFeatureSphereSO3.
  */
  vpColVector error(const vpBasicFeature &s_star, unsigned int select = FEATURE_ALL) override;

  /*!
    Interaction matrix at the current feature (see the class description), rows picked by \e select; 6 columns
    \f$(\mathbf{v}_c, \boldsymbol{\omega}_c)\f$.
  */
  vpMatrix interaction(unsigned int select = FEATURE_ALL) override;

  //! Prints the selected components (tangent chart coordinates, range) and the bearing.
  void print(unsigned int select = FEATURE_ALL) const override;

  /*!
    Draws a cross at the pixel where the bearing projects. Nothing is drawn when the point is not in front of the
    camera (\f$n_z \le 0\f$).
  */
  void display(const vpCameraParameters &cam, const vpImage<unsigned char> &I, const vpColor &color = vpColor::green,
               unsigned int thickness = 1) const override;
  //! Same as display(const vpCameraParameters &, const vpImage<unsigned char> &, const vpColor &, unsigned int) const
  //! for a color image.
  void display(const vpCameraParameters &cam, const vpImage<vpRGBa> &I, const vpColor &color = vpColor::green,
               unsigned int thickness = 1) const override;

  //! Selects the first tangent coordinate (along \f$\mathbf{C}\mathbf{e}_x\f$).
  static unsigned int selectTangent1();
  //! Selects the second tangent coordinate (along \f$\mathbf{C}\mathbf{e}_y\f$).
  static unsigned int selectTangent2();
  //! Selects both tangent coordinates.
  static unsigned int selectTangent();
  //! Selects the range.
  static unsigned int selectRange();

private:
  void setState(const vpSphereSO3 &q, double range);
  vpSphereSO3 m_q;
};

#endif
