/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpRunStatistics.h
  \brief The numbers the image programs report per frame and per run: medians, CSV cells, finite commands, the
  detection counts of summary.json.
*/
#ifndef VP_RUN_STATISTICS_H
#define VP_RUN_STATISTICS_H

#include <visp3/common_app/vpProgramJson.h>
#include <visp3/core/vpColVector.h>

#include <string>
#include <vector>

//! The median of \e v (the mean of the two middle values for an even count); 0 when \e v is empty.
double vpMedian(std::vector<double> v);

//! A CSV cell of \e x with 9 significant digits; "nan" when \e x is not finite.
std::string vpCsvNumber(double x);

//! Whether every entry of \e v is finite.
bool vpAllFinite(const vpColVector &v);

/*!
  The first keys of the summary.json of an image run: program, complete (true), frames, detections, detection_rate
  (detections / frames, 9 significant digits; 0 without frames).
*/
vpJson vpDetectionSummaryJson(const std::string &program, int frames, int detections);

#endif
