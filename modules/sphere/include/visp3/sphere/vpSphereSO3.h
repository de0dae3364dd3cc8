/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpSphereSO3.h
  \brief A point of the unit sphere S^2 represented by a rotation of SO(3).
*/
#ifndef VP_SPHERE_SO3_H
#define VP_SPHERE_SO3_H

#include <array>
#include <iosfwd>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpSphereSO3
  \ingroup group_sphere
  \brief Bearing (a point of the unit sphere \f$S^2\f$) carried by a rotation \f$\mathbf{q}\in SO(3)\f$.

  The bearing and the orthonormal basis of its tangent plane are read from the rotation:
  \f[
    \mathbf{n}(\mathbf{q}) = \mathbf{C}(\mathbf{q})\,\mathbf{e}_z, \qquad
    \mathbf{N}(\mathbf{q}) = [\mathbf{C}(\mathbf{q})\mathbf{e}_x,\ \mathbf{C}(\mathbf{q})\mathbf{e}_y]
      \in \mathbb{R}^{3\times 2},
    \qquad \mathbf{N}\mathbf{N}^\top = \mathbf{I} - \mathbf{n}\mathbf{n}^\top .
  \f]
  The manifold operators, with \f$\mathbf{a}\in\mathbb{R}^2\f$:
  \f[
    \mathbf{q} \boxplus \mathbf{a} = \mathrm{Exp}(\mathbf{N}(\mathbf{q})\,\mathbf{a}) \otimes \mathbf{q}, \qquad
    \mathbf{q}_1 \boxminus \mathbf{q}_2 = \mathbf{N}(\mathbf{q}_2)^\top\,
      \boldsymbol{\theta}(\mathbf{n}(\mathbf{q}_2) \rightarrow \mathbf{n}(\mathbf{q}_1)),
  \f]
  where \f$\boldsymbol{\theta}(\mathbf{a}\rightarrow\mathbf{b})\f$ is the minimal rotation vector turning
  \f$\mathbf{a}\f$ onto \f$\mathbf{b}\f$ (axis \f$\mathbf{a}\times\mathbf{b}/\|\mathbf{a}\times\mathbf{b}\|\f$,
  angle \f$\mathrm{atan2}(\|\mathbf{a}\times\mathbf{b}\|, \mathbf{a}^\top\mathbf{b})\f$). With this sign,
  \f$\mathbf{n}(\mathbf{q}_2 \boxplus (\mathbf{q}_1 \boxminus \mathbf{q}_2)) = \mathbf{n}(\mathbf{q}_1)\f$ (the paper
  writes the opposite axis; this sign is the one that satisfies the identity).

  Invariants and edge cases:
  - the stored quaternion is always unit-norm (Hamilton, ViSP order \f$(x, y, z, w)\f$); every constructor
    normalises its input and rejects zero-norm or non-finite input with a vpException, leaving nothing half-built;
  - equal bearings give \f$\mathbf{q}_1 \boxminus \mathbf{q}_2 = \mathbf{0}\f$;
  - exactly antipodal bearings give \f$\pi\f$ along the first tangent direction,
    \f$(\pi, 0)\f$ (any tangent axis would do; this one is fixed for determinism);
  - the rotation about the bearing itself is a gauge freedom: two elements with the same bearing but different
    tangent bases describe the same point of \f$S^2\f$ (boxminus between them is zero).

  Usage:
  \code
  vpSphereSO3 q1 = vpSphereSO3::fromImagePoint(0.1, -0.2);
  vpSphereSO3 q2 = vpSphereSO3::fromBearing(vpColVector({0.0, 0.6, 0.8}));
  vpColVector a = q1.boxminus(q2);          // 2-vector in the tangent plane of q2
  vpColVector n = q2.boxplus(a).bearing();  // equals q1.bearing()
  \endcode
*/
class VISPNMPC_EXPORT vpSphereSO3
{
public:
  //! Identity element: bearing \f$\mathbf{e}_z = (0,0,1)\f$ (the optical axis), tangent basis \f$(\mathbf{e}_x,
  //! \mathbf{e}_y)\f$.
  vpSphereSO3();

  /*!
    Element from a rotation given as a quaternion \f$(x, y, z, w)\f$.
    \param q : quaternion; it is normalised.
    \exception vpException::badValue if \e q has a non-finite entry or a (near) zero norm.
  */
  explicit vpSphereSO3(const vpQuaternionVector &q);

  /*!
    Element from a rotation matrix.
    \param R : rotation matrix (re-orthonormalised through its quaternion).
    \exception vpException::badValue if \e R has a non-finite entry.
  */
  explicit vpSphereSO3(const vpRotationMatrix &R);

  /*!
    Element whose bearing is \f$\mathbf{n}/\|\mathbf{n}\|\f$, with the minimal rotation from \f$\mathbf{e}_z\f$
    (for \f$\mathbf{n} \propto -\mathbf{e}_z\f$: the rotation by \f$\pi\f$ about \f$\mathbf{e}_x\f$).
    \param n : 3-vector, any non-zero finite norm (it is normalised).
    \exception vpException::dimensionError if \e n is not of size 3.
    \exception vpException::badValue if \e n is zero or non-finite.
  */
  static vpSphereSO3 fromBearing(const vpColVector &n);

  /*!
    Element from normalized image coordinates: bearing \f$(x, y, 1)/\|(x, y, 1)\|\f$.
    \exception vpException::badValue if \e x or \e y is non-finite.
  */
  static vpSphereSO3 fromImagePoint(double x, double y);

  /*!
    Element from a pixel: the pixel is converted to normalized coordinates with \e cam (without distortion
    handling beyond what vpPixelMeterConversion does), then fromImagePoint().
    \exception vpException::badValue if the pixel or the camera parameters are non-finite.
  */
  static vpSphereSO3 fromPixel(const vpImagePoint &ip, const vpCameraParameters &cam);

  //! Bearing \f$\mathbf{n}(\mathbf{q}) = \mathbf{C}(\mathbf{q})\mathbf{e}_z\f$, unit 3-vector.
  vpColVector bearing() const;
  //! Tangent basis \f$\mathbf{N}(\mathbf{q}) = [\mathbf{C}\mathbf{e}_x, \mathbf{C}\mathbf{e}_y]\f$, 3x2, orthonormal
  //! columns orthogonal to bearing().
  vpMatrix tangentBasis() const;
  //! Rotation matrix \f$\mathbf{C}(\mathbf{q})\f$.
  vpRotationMatrix rotation() const;
  //! Unit quaternion \f$(x, y, z, w)\f$ of the rotation.
  vpQuaternionVector quaternion() const;

  /*!
    \f$\mathbf{q} \boxplus \mathbf{a} = \mathrm{Exp}(\mathbf{N}(\mathbf{q})\mathbf{a}) \otimes \mathbf{q}\f$.
    \param a : tangent 2-vector.
    \exception vpException::dimensionError if \e a is not of size 2.
    \exception vpException::badValue if \e a is non-finite.
  */
  vpSphereSO3 boxplus(const vpColVector &a) const;

  /*!
    \f$(*this) \boxminus \mathbf{q}_2 = \mathbf{N}(\mathbf{q}_2)^\top \boldsymbol{\theta}(\mathbf{n}(\mathbf{q}_2)
    \rightarrow \mathbf{n}(*this))\f$: the tangent 2-vector at \e q2 pointing to this bearing, its norm is the angle
    between the two bearings (in \f$[0, \pi]\f$).
  */
  vpColVector boxminus(const vpSphereSO3 &q2) const;

  /*!
    Jacobian \f$\partial\,\mathbf{n}(\mathbf{q} \boxplus \mathbf{a})/\partial\mathbf{a}\f$ at \f$\mathbf{a} =
    \mathbf{0}\f$: \f$-[\mathbf{n}]_\times\mathbf{N} = [-\mathbf{N}_2,\ \mathbf{N}_1]\f$ (3x2).
  */
  vpMatrix bearingJacobian() const;

  /*!
    Angle in radians between the bearings of this element and \e q2, in \f$[0,\pi]\f$ (the geodesic distance on
    \f$S^2\f$).
  */
  double angleTo(const vpSphereSO3 &q2) const;

  //! Prints the quaternion and the bearing.
  friend std::ostream &operator<<(std::ostream &os, const vpSphereSO3 &q);

private:
  //! Unit quaternion (x, y, z, w); invariant: norm 1 up to rounding.
  std::array<double, 4> m_q;
};

#endif
