/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpFlightMetricsJson.h>
#include <visp3/common_app/vpProgramJson.h>

std::string vpFlightMetricsJson(const vpFlightConfiguration &config, const vpQuadrotorScenario &sc,
                                const std::string &controller, const vpFlightMetrics &m,
                                const vpAprilTagDetectionStats *detection)
{
  vpJson j = vpJson::parse(m.toJson()); // the keys of doc/simulator.md
  j["scenario"] = sc.getName();
  j["controller"] = controller;
  j["dt"] = vpJsonNumber(sc.dt());
  if (detection) {
    j["target"] = "apriltag";
    j["detection_rate"] = vpJsonNumber(detection->detectionRate());
    j["detect_ms_median"] = vpJsonNumber(detection->detectMsMedian());
  }
  vpJson params = vpJson::object();
  for (const auto &p : vpFlightParameters::effective(config))
    params[p.first] = vpFlightParameters::isChoice(p.first) ? vpJson(p.second) : vpJsonFromText(p.second);
  j["parameters"] = std::move(params);
  return vpJsonText(j);
}
