/*
 * Scenario runner: flies one scenario of doc/simulator.md with a chosen controller on the quadrotor + camera
 * simulator, and writes DIR/metrics.json, DIR/log.csv and the figures (tools/plot_flight.py).
 *
 *   tutorial-nmpc-quadrotor --scenario stationary|moving|gate|experiment --controller ibvs|nmpc|ibvs-est|follow
 *                           --out DIR [--set name=value]... [--no-plots]
 *
 * Exit codes: 0 success, 2 bad command line or parameter, 1 run-time failure.
 */
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <visp3/common_app/vpFlightMetricsJson.h>
#include <visp3/common_app/vpFlightParameters.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramSpawn.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/flight/vpAprilTagMeasurementSource.h>
#include <visp3/flight/vpQuadrotorControllerFactory.h>
#include <visp3/nmpc/vpNMPCSolver.h>
#include <visp3/quadrotor/vpFlightMetrics.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

namespace {
//! What -h prints after the options: the scenario parameters and the output-folder policy.
std::string footerText()
{
  // Defaults of the stationary scenario; the other presets change some (doc/simulator.md).
  return "Parameters for --set name=value (default of --scenario stationary, range, meaning):\n" +
         vpFlightParameters::help(vpFlightConfiguration::preset("stationary")) + vpOutputFolderHelp();
}

} // namespace

int main(int argc, char **argv)
{
  std::string scenarioName = "stationary", controllerName = "ibvs", outDir, targetName = "point";
  std::vector<std::string> sets;
  bool plots = true;
  vpFlightConfiguration config;
  std::unique_ptr<vpQuadrotorScenario> sc;
  std::unique_ptr<vpQuadrotorController> controller;

  CLI::App app{"Flies one scenario of doc/simulator.md with a chosen controller on the quadrotor + camera simulator "
               "and writes DIR/metrics.json, DIR/log.csv and the figures (tools/plot_flight.py).",
               "tutorial-nmpc-quadrotor"};
  app.footer(footerText());
  app.add_option("--scenario", scenarioName, "scenario (default stationary)")
      ->type_name("stationary|moving|gate|experiment");
  app.add_option("--controller", controllerName,
                 "controller (default ibvs; ibvs-est and follow: the baselines of doc/baselines.md)")
      ->check(CLI::IsMember(vpQuadrotorControllerFactory::names()).description(""))
      ->type_name("ibvs|nmpc|ibvs-est|follow");
  app.add_option("--target", targetName,
                 "point: the camera measures the target point with the configured noise model (default); apriltag: "
                 "every step renders the camera image of an AprilTag target and detects it (vpDetectorAprilTag), "
                 "undetected frames are outages; it searches a region of interest around the last detection, "
                 "every full frame with --set tag_detection=full")
      ->check(CLI::IsMember({"point", "apriltag"}).description(""))
      ->type_name("point|apriltag");
  app.add_option("--out", outDir, "output folder (required)")->type_name("DIR");
  app.add_option("--set", sets, "override a scenario parameter (repeatable, see below)")
      ->type_name("name=value")
      ->expected(1)
      ->take_all()
      ->check(CLI::Validator(
          [](std::string &kv) {
            const size_t eq = kv.find('=');
            return eq == std::string::npos || eq == 0 ? "expects name=value, got '" + kv + "'" : std::string();
          },
          ""));
  app.add_flag_callback(
      "--no-plots", [&plots]() { plots = false; }, "do not draw the figures");
  if (const int rc = vpParseCommandLine(app, argc, argv); rc >= 0)
    return rc;
  if (outDir.empty())
    return vpReportUsageError(app, "--out DIR is required");
  try {
    config = vpFlightConfiguration::preset(scenarioName);
    for (const std::string &kv : sets)
      vpFlightParameters::set(config, kv);
    config.validate();
    sc = std::make_unique<vpQuadrotorScenario>(config.scenario);
  } catch (const vpException &e) {
    return vpReportUsageError(app, e.getStringMessage());
  }

  try {
    controller = vpQuadrotorControllerFactory::create(controllerName, *sc, config.controllers);
    if (controllerName == "nmpc")
      vpNMPCSolver::tuneProcessForRealTime(); // one flight per process: keep Ceres' per-solve buffers
  } catch (const std::exception &e) {
    return vpReportUsageError(app, e.what());
  }
  // The image-in-the-loop target is built from the parameters too (image size, tag size): before the output folder,
  // so that a value it cannot take is a usage error naming the parameters.
  vpAprilTagDetectionStats detection;
  const bool apriltag = targetName == "apriltag";
  vpQuadrotorScenario::vpMeasurementSource aprilTagSource;
  try {
    if (apriltag)
      aprilTagSource = vpMakeAprilTagSource(*sc, detection);
  } catch (const std::exception &e) {
    return vpReportUsageError(app,
                              std::string("--target apriltag with parameters image_w, image_h, tag_size: ") + e.what());
  }

  vpOutputFolder folder(outDir, "tutorial-nmpc-quadrotor");
  try {
    folder.prepare();
    const std::clock_t c0 = std::clock();
    const std::vector<vpFlightRecord> log = apriltag ? sc->run(*controller, aprilTagSource) : sc->run(*controller);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    if (log.empty())
      throw vpException(vpException::badValue, "the flight has no step: no result to report");
    const vpFlightMetrics m = sc->metrics(log);

    vpOutputFile csv(folder, "log.csv");
    vpFlightRecord::writeCsv(csv, log);
    csv.commit();
    // metrics.json (the summary) after the log it summarises, each complete under its final name.
    folder.writeFile("metrics.json",
                     vpFlightMetricsJson(config, *sc, controller->name(), m, apriltag ? &detection : nullptr));

    std::cout << "scenario " << sc->getName() << ", controller " << controller->name() << ", " << log.size()
              << " steps, simulation CPU " << cpu << " s\n"
              << (apriltag ? "AprilTag detection rate " + std::to_string(detection.detectionRate()) +
                                 ", detect median " + std::to_string(detection.detectMsMedian()) + " ms\n"
                           : std::string())
              << m.toJson();
    if (plots &&
        !vpPlotIntoFolder(folder, "plot_flight.py", {"image_plane.png", "trajectory.png", "attitude_speed.png"}))
      return 1;
    folder.finish();
  } catch (const vpException &e) {
    folder.fail(e.getStringMessage());
    return vpReportRunError(e);
  } catch (const std::exception &e) {
    folder.fail(e.what());
    return vpReportRunError(e);
  }
  return 0;
}
