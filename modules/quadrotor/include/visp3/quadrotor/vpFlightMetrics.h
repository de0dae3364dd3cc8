/*
 * Scalar metrics of a simulated flight (doc/simulator.md).
 */
#ifndef VP_FLIGHT_METRICS_H
#define VP_FLIGHT_METRICS_H

#include <cmath>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/quadrotor/vpFlightRecord.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpFlightMetrics
  \ingroup group_quadrotor
  \brief The metrics of doc/simulator.md, computed from a flight log.

  With \f$r_k\f$ the true camera-to-target range at control step k:
  - visible_fraction: steps whose true target is in front of the camera and inside [0, W] x [0, H], over all steps;
  - in_bound_fraction: same inside the bound of size bw x bh centred in the image;
  - max_speed_mps, max_roll_deg, max_pitch_deg: maxima of |v_W|, |roll|, |pitch|;
  - overshoot_m: \f$\max_k \max(0, r^* - r_k)\f$;
  - final_range_error_m: mean of \f$|r_k - r^*|\f$ over the steps with \f$t_k \ge t_{end} - 1\f$ s;
  - settle_time_s: first \f$t_k\f$ from which \f$|r_j - r^*| < 0.1\f$ m and \f$|v_W - v_T| < 0.2\f$ m/s hold for
    every \f$j \ge k\f$ (negative, written null, if never);
  - min_range_m; nan_commands: steps with a non-finite command; solver_fallbacks: steps whose solve was finished by
    the controller's fallback solver (vpQuadrotorController::lastSolveUsedFallback()); solve_ms_median, solve_ms_p99
  (nearest-rank percentile of the per-step controller wall time);
  - tracking, over the second half of the flight (steps with \f$t_k \ge t_{end}/2\f$): range_error_mean_m and
    range_error_max_m, the mean and maximum of \f$|r_k - r^*|\f$; image_error_rms_px, the RMS distance of the true
    target pixel from the desired pixel \f$(u^*, v^*)\f$ (the image centre unless given) over the steps of that half
    whose target is in front of the camera (null if none is; visible_fraction tells how many were not);
  - terminal stage, the braking of the approach: from the step of the highest speed to settle_time_s (the end of
    the flight if it never settles): terminal_pitch_variation_deg, the total variation
    \f$\sum_k |\theta_{k+1} - \theta_k|\f$ of the pitch over it; terminal_pitch_oscillation_deg, the largest
    back-and-forth swing of the pitch in it: the pitch is cut into monotone runs between turning points (runs under
    0.5 deg merged into their neighbours) and the oscillation is the largest minimum of three consecutive runs: 0 for a
  brake and a return to level, the overshoot for a return past level, the amplitude of an oscillation;
  - room_violations: steps whose vehicle position lies outside an axis-aligned room (countRoomViolations(); 0
    when the scenario has no room).

  \code
  vpFlightMetrics m = vpFlightMetrics::compute(log, 2.0, 752, 480, 557, 336);
  std::cout << m.toJson() << std::endl;
  \endcode
*/
class VISPNMPC_EXPORT vpFlightMetrics
{
public:
  /*!
    \param log : one record per control step (non-empty).
    \param rStar : desired range [m].
    \param width, height : image size [px].
    \param boundW, boundH : image bound size [px], centred in the image.
    \param desiredU, desiredV : desired target pixel of image_error_rms_px [px]; NaN (default) means the image centre.
    \exception vpException::badValue on an empty log or non-positive sizes.
  */
  static vpFlightMetrics compute(const std::vector<vpFlightRecord> &log, double rStar, double width, double height,
                                 double boundW, double boundH, double desiredU = std::nan(""),
                                 double desiredV = std::nan(""));

  /*!
    Number of records whose vehicle position \f$p_W\f$ lies outside the box [\p lo, \p hi] (3-vectors, m).
    \exception vpException::badValue if the corners are not 3-vectors with lo < hi on every axis.
  */
  static int countRoomViolations(const std::vector<vpFlightRecord> &log, const vpColVector &lo, const vpColVector &hi);

  //! The keys of doc/simulator.md as a JSON object (numbers with 10 significant digits, null when undefined).
  std::string toJson() const;

  double visibleFraction = 0.0;             //!< visible_fraction.
  double inBoundFraction = 0.0;             //!< in_bound_fraction.
  double maxSpeed = 0.0;                    //!< max_speed_mps.
  double maxRollDeg = 0.0;                  //!< max_roll_deg.
  double maxPitchDeg = 0.0;                 //!< max_pitch_deg.
  double overshoot = 0.0;                   //!< overshoot_m.
  double finalRangeError = 0.0;             //!< final_range_error_m.
  double settleTime = -1.0;                 //!< settle_time_s, < 0 when it never settles (null in JSON).
  double minRange = 0.0;                    //!< min_range_m.
  int nanCommands = 0;                      //!< nan_commands.
  int solverFallbacks = 0;                  //!< solver_fallbacks.
  double solveMsMedian = 0.0;               //!< solve_ms_median.
  double solveMsP99 = 0.0;                  //!< solve_ms_p99.
  double rangeErrorMean = 0.0;              //!< range_error_mean_m (second half).
  double rangeErrorMax = 0.0;               //!< range_error_max_m (second half).
  double imageErrorRms = 0.0;               //!< image_error_rms_px (second half), NaN (null in JSON) if never in front.
  double terminalPitchVariationDeg = 0.0;   //!< terminal_pitch_variation_deg.
  double terminalPitchOscillationDeg = 0.0; //!< terminal_pitch_oscillation_deg.
  int roomViolations = 0;                   //!< room_violations (set by the caller that knows the room).
};

#endif
