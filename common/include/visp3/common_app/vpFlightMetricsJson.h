/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpFlightMetricsJson.h
  \brief The metrics.json of a flight of the scenario runner (doc/simulator.md), also returned by the Python
  module's run_scenario().
*/
#ifndef VP_FLIGHT_METRICS_JSON_H
#define VP_FLIGHT_METRICS_JSON_H

#include <string>

#include <visp3/common_app/vpFlightParameters.h>
#include <visp3/flight/vpAprilTagMeasurementSource.h>
#include <visp3/quadrotor/vpFlightMetrics.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

/*!
  The text of the metrics.json of a flight of \e sc with \e controller: the keys of vpFlightMetrics::toJson(),
  scenario, controller and dt; against an AprilTag target (\e detection not null) target = "apriltag",
  detection_rate and detect_ms_median (a point-target file keeps exactly the keys of doc/simulator.md); last the
  effective value of every parameter of \e config (choices as strings, numbers as numbers).
*/
std::string vpFlightMetricsJson(const vpFlightConfiguration &config, const vpQuadrotorScenario &sc,
                                const std::string &controller, const vpFlightMetrics &m,
                                const vpAprilTagDetectionStats *detection);

#endif
