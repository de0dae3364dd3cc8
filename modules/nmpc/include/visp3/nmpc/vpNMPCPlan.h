/*
 * vpNMPCPlan: the predicted trajectory of one vpNMPCSolver solve, with named accessors.
 * GPL-2.0-or-later.
 */
#ifndef VP_NMPC_PLAN_H
#define VP_NMPC_PLAN_H

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/vispnmpc_config.h>

#include <vector>

/*!
  \class vpNMPCPlan
  \ingroup group_nmpc
  \brief The plan of a vpNMPCSolver: the N planned inputs \f$ u_0 .. u_{N-1} \f$ and the N + 1 predicted stages
  \f$ x_0 .. x_N \f$ of their exact rollout (\ref design "doc/design.md").

  Stage 0 is the state the solve started from (the measured state, predicted over vpServoNMPCConfig::actuationDelay
  when that is set); stage k is the state after \f$ k\,\Delta t \f$ more with the inputs \f$ u_0 .. u_{k-1} \f$ held
  over their steps. Each stage has the vehicle velocity \f$ v_{W,k} \f$, the attitude \f$ q_{WB,k} \f$, the
  relative position \f$ p_k = R_{WB,k}(R_{BC}\, n_k r_k + p_{BC}) \f$ (target minus body origin, world-aligned axes)
  and the spherical feature: bearing \f$ n_k \f$ (camera frame), range \f$ r_k \f$ and its SO(3) representation
  \f$ q_k \f$, continued from the measured one by the minimal rotation between consecutive bearings
  (\f$ q_k = \mathrm{Rot}(n_{k-1} \to n_k)\, q_{k-1} \f$, so \f$ C(q_k) e_z = n_k \f$).

  \code
  vpNMPCSolver solver(cfg);
  solver.setState(s, s.getRange(), v_W, q_WB);
  solver.solve();
  const vpNMPCPlan &plan = solver.getPlan();
  vpColVector u0 = plan.input(0);                // [c, wx, wy, wz]
  vpFeatureSphereSO3 sN = plan.feature(plan.getHorizon());
  vpColVector pN = plan.relativePosition(plan.getHorizon());
  \endcode

  Accessors throw vpException::dimensionError for a stage (input) index beyond N (N - 1) or on an empty plan.
*/
class VISPNMPC_EXPORT vpNMPCPlan
{
public:
  //! Number of planned inputs N (stages 0..N); 0 for an empty plan.
  unsigned int getHorizon() const { return m_N; }
  //! True before the first plan (or after a reset).
  bool empty() const { return m_stages.empty(); }

  //! Vehicle velocity \f$ v_{W,k} \f$ (3, world, m/s), k = 0..N.
  vpColVector velocity(unsigned int k) const;
  //! Attitude \f$ q_{WB,k} \f$, k = 0..N.
  vpQuaternionVector attitude(unsigned int k) const;
  //! Attitude \f$ R_{WB,k} \f$ as a rotation matrix, k = 0..N.
  vpRotationMatrix rotation(unsigned int k) const;
  //! Tilt angle of stage k, \f$ \mathrm{atan2}(|(R_{WB,k} e_z)_{xy}|, (R_{WB,k} e_z)_z) \f$ (rad), k = 0..N.
  double tilt(unsigned int k) const;
  //! Relative position \f$ p_k \f$ (3, world-aligned, m, from the body origin), k = 0..N.
  vpColVector relativePosition(unsigned int k) const;
  //! Bearing \f$ n_k \f$ (3, unit, camera frame), k = 0..N.
  vpColVector bearing(unsigned int k) const;
  //! Range \f$ r_k \f$ (m), k = 0..N.
  double range(unsigned int k) const;
  //! The feature of stage k: SO(3) representation \f$ q_k \f$ and range \f$ r_k \f$, k = 0..N.
  vpFeatureSphereSO3 feature(unsigned int k) const;
  //! Planned input \f$ u_k = [c, \omega_x, \omega_y, \omega_z] \f$ (m/s^2, rad/s), k = 0..N-1.
  vpColVector input(unsigned int k) const;

  //! All stages as an (N+1) x 12 matrix, row k = [v_W (3), q_WB (x,y,z,w), q (x,y,z,w), r].
  vpMatrix getStates() const;
  //! Relative positions, (N+1) x 3.
  vpMatrix getRelativePositions() const;
  //! Inputs, N x 4.
  vpMatrix getInputs() const;

private:
  friend class vpNMPCSolver; // fills the stages from its rollout (internal types)
  //! One predicted stage.
  struct Stage
  {
    double v[3];       //!< v_W
    double q[4];       //!< q_WB x y z w
    double feature[4]; //!< SO(3) representation of the feature, x y z w
    double r;          //!< range
    double p[3];       //!< relative position
    double n[3];       //!< bearing
    double R[9];       //!< R_WB, row major
    double tilt;       //!< tilt angle
  };
  const Stage &stage(unsigned int k) const;
  void clear();

  unsigned int m_N = 0;
  std::vector<Stage> m_stages; //!< N + 1
  std::vector<double> m_input; //!< N * 4
};

#endif
