/*
 * ViSP-NMPC: the image-in-the-loop measurement of the scenarios (an AprilTag rendered at the target and detected
 * each step). GPL-2.0-or-later.
 */
/*!
  \file vpAprilTagMeasurementSource.h
  \brief The measurement source of a scenario flown against an AprilTag target (the scenario runner's
  --target apriltag), its detection statistics, and the conversion of a detection into the simulator's
  measurement.
*/
#ifndef VP_APRILTAG_MEASUREMENT_SOURCE_H
#define VP_APRILTAG_MEASUREMENT_SOURCE_H

#include <vector>

#include <visp3/apriltag/vpAprilTagMeasurementResult.h>
#include <visp3/quadrotor/vpCameraMeasurement.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>
#include <visp3/vispnmpc_config.h>

/*!
  \struct vpAprilTagDetectionStats
  \ingroup group_flight
  \brief What an image-in-the-loop flight detected: the number of steps, of detections and the detection times.
*/
struct VISPNMPC_EXPORT vpAprilTagDetectionStats
{
  int steps = 0;                //!< measured steps
  int detections = 0;           //!< steps at which the tag was detected
  std::vector<double> detectMs; //!< wall time of each step's detection (ms)

  //! Counts the step measured as \e m.
  void add(const vpAprilTagMeasurementResult &m);
  //! detections / steps (0 without a step).
  double detectionRate() const;
  //! Median of detectMs (the upper one of an even count; 0 without a step).
  double detectMsMedian() const;
};

/*!
  The simulator's measurement of the detection \e m: the true in-front / in-image flags, and when the tag was
  detected the detected pixel (u, v), bearing and range.
*/
VISPNMPC_EXPORT vpCameraMeasurement vpCameraMeasurementOf(const vpAprilTagMeasurementResult &m);

/*!
  The measurement source of \e sc against an AprilTag target: each step renders the camera image of a tag of the
  scenario's tag size at the target and detects it (vpAprilTagMeasurement), undetected frames being outages. With
  tag_detection = roi the detection searches a region of interest around the previous detection with adaptive
  decimation, with tag_detection = full every full frame at decimation 1. Each step is counted in \e stats, which
  must outlive the source. Throws vpException when the scenario's camera or tag size cannot be rendered.
*/
VISPNMPC_EXPORT vpQuadrotorScenario::vpMeasurementSource vpMakeAprilTagSource(const vpQuadrotorScenario &sc,
                                                                              vpAprilTagDetectionStats &stats);

#endif
