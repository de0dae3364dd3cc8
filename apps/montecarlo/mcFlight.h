/*
 * One randomised Monte-Carlo flight: sampled parameters, closed loop with model mismatch, per-run metrics.
 * GPL-2.0-or-later.
 */
#ifndef MC_FLIGHT_H
#define MC_FLIGHT_H

#include <visp3/common_app/vpFlightParameters.h>
#include <visp3/nmpc/vpServoNMPCConfig.h>
#include <visp3/quadrotor/vpFlightMetrics.h>

#include <cstdint>
#include <string>
#include <vector>

/*!
  \brief Parameters of one randomised flight, all drawn from a generator seeded by (seed, run index) only, so that
  a run is reproducible and independent of the thread that flies it.

  Ranges: scenario uniform in {stationary, moving, gate}; start position offset U(-0.5, 0.5) m per axis
  (z: U(-0.3, 0.3)), yaw U(-10, 10) deg, start velocity U(-0.5, 0.5) m/s per horizontal axis and U(-0.3, 0.3) m/s
  vertically; target path parameters per scenario (see sample()); pixel noise sigma U(0, 2) px, relative range
  noise sigma U(0, 0.1), dropout fraction U(0, 0.3) with bursts of 1 .. 10 steps (<= 0.5 s at 20 Hz), latency
  0 .. 2 steps; truth-model mismatch: mass U(0.9, 1.1) x nominal, thrust constant U(0.95, 1.05) x nominal (the
  commanded mass-normalised thrust reaches the vehicle scaled by k_T / (m / m_0)), drag U(0.5, 2) x nominal.
*/
struct mcRunParameters
{
  int index = 0;
  std::string scenario = "stationary";
  unsigned int cameraSeed = 1;
  double startDx = 0, startDy = 0, startDz = 0, startYawDeg = 0;
  double startVx = 0, startVy = 0, startVz = 0;
  double targetX = 0, targetY = 0, targetZ = 0, targetSpeed = 0, targetAmplitude = 0, targetPeriod = 0;
  double pixelNoise = 0, rangeNoise = 0, dropout = 0;
  unsigned int dropoutBurst = 1, latencySteps = 0;
  double massScale = 1, thrustConstantScale = 1, dragScale = 1;
  double duration = 0;             //!< flight duration [s] (scenario default unless overridden)
  bool shareTargetVelocity = true; //!< moving targets: the observation carries the true target velocity
  //! name=value parameters (vpFlightParameters) applied to the preset before the sampled values, which override them
  std::vector<std::string> sets;

  //! Effective gain between the commanded and the applied mass-normalised thrust.
  double thrustGain() const { return thrustConstantScale / massScale; }
  //! Draws the parameters of run \e index of a campaign seeded with \e seed; \e duration > 0 overrides.
  static mcRunParameters sample(std::uint64_t seed, int index, double duration);
  /*!
    Run \e index of the operating-envelope sweep (nmpc-montecarlo --envelope): sample(), then the target motion and
    the relative range noise of cell mcEnvelopeCells()[index mod size]. Gate (acceleration along the line of sight):
    amplitude A U(0.8, 1.5) m as in the campaign, peak speed v = sqrt(a A), so that the peak acceleration v^2 / A is
    the cell's a. S path (lateral acceleration, across the line of sight): forward speed U(2.5, 3.6) m/s and
    amplitude A U(1.5, 3) m as in the campaign, period T = 2 pi sqrt(A / a). Start offsets, target position offsets,
    pixel noise, dropouts, latency and model mismatch keep their campaign distributions.
  */
  static mcRunParameters sampleEnvelope(std::uint64_t seed, int index, double duration);
  //! No camera noise, dropouts, latency or model mismatch (the sampled scenario, start and target path are kept).
  void removeDisturbances();
  /*!
    Keeps only the disturbance classes named in \e classes, a comma-separated subset of noise (pixel and range
    noise), dropout, latency, mismatch (truth mass, thrust constant, drag); "all" keeps every class, "none" none.
    The others are removed as in removeDisturbances(); the sampled values of the kept ones are unchanged, so one
    campaign flown with each class alone attributes the failures. Throws vpException on an unknown name.
  */
  void keepDisturbances(const std::string &classes);
  //! Checks a class list for keepDisturbances() (throws vpException naming the bad entry).
  static void checkDisturbanceClasses(const std::string &classes);
  //! CSV column names matching csvValues().
  static std::vector<std::string> csvColumns();
  std::vector<std::string> csvValues() const;
};

//! Outcome of one flight.
struct mcRunResult
{
  bool crashed = false; //!< an exception escaped the flight
  std::string error;    //!< its message
  int steps = 0;
  int controllerExceptions = 0;    //!< vpException thrown by computeCommand (replaced by hover)
  int solveFailures = 0;           //!< steps with a measurement whose solve failed (lastSolveOk() false)
  int stepsWithoutMeasurement = 0; //!< steps the controller received no measurement (dropouts, target out of view)
  int solverFallbacks = 0;         //!< steps whose solve the controller's fallback solver finished
  //! the flight's metrics (vpQuadrotorScenario::metrics()); nanCommands: non-finite commands, replaced by hover
  vpFlightMetrics metrics;
  double wallSeconds = 0;
  std::vector<double> solveMs; //!< wall time of every computeCommand() call
  //! visible >= 99 % of the steps and mean |r - r*| over the second half of the flight (range_error_mean_m) <= 0.3 m
  bool success() const;
  bool collision() const; //!< true camera-to-target range < 0.3 m at some step
  static std::vector<std::string> csvColumns();
  std::vector<std::string> csvValues() const;
};

/*!
  One cell of the operating-envelope sweep: the target motion ("gate": acceleration along the line of sight;
  "moving": the S path, lateral acceleration across it), its peak acceleration [m/s^2] and the relative range noise
  sigma of the camera.
*/
struct mcEnvelopeCell
{
  std::string scenario;
  double acceleration = 0;
  double rangeNoise = 0;
};

/*!
  The envelope grid, in run order: for each motion (gate, S path), each acceleration 1, 2, ..., 6 m/s^2 and each
  range noise 0, 0.04, 0.08 (36 cells; run i flies cell i mod 36).
*/
std::vector<mcEnvelopeCell> mcEnvelopeCells();

/*!
  What a campaign sets before the --set values of its runs: an NMPC wall-time cap of 1000 s (a cap makes the plan
  depend on the machine load, and so on the number of worker threads; --set nmpc_time_cap replaces it).
*/
void mcApplyCampaignDefaults(vpFlightConfiguration &c);

//! Flies one run with controller "ibvs" or "nmpc". Never throws: failures are reported in the result.
mcRunResult mcFly(const mcRunParameters &p, const std::string &controller);

#endif
