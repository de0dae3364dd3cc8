/*
 * Scenario runner: flies one scenario of doc/simulator.md with a chosen controller on the quadrotor + camera
 * simulator, and writes DIR/metrics.json, DIR/log.csv and the figures (tools/plot_flight.py).
 *
 *   tutorial-nmpc-quadrotor --scenario stationary|moving|gate|experiment --controller ibvs|nmpc --out DIR
 *                           [--set name=value]... [--no-plots]
 *
 * Exit codes: 0 success, 2 bad command line or parameter, 1 run-time failure.
 */
#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramSpawn.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/quadrotor/vpFlightMetrics.h>
#include <visp3/quadrotor/vpQuadrotorIbvsController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>
#include <visp3/rendering/vpAprilTagMeasurement.h>

#ifndef VISPNMPC_TOOLS_DIR
#define VISPNMPC_TOOLS_DIR "tools"
#endif

namespace {
struct UsageError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

void usage(std::ostream &os)
{
  os << "Usage: tutorial-nmpc-quadrotor --scenario stationary|moving|gate|experiment --controller ibvs|nmpc --out DIR\n"
        "                               [--target point|apriltag] [--set name=value]... [--no-plots]\n"
        "  --target point     the camera measures the target point with the configured noise model (default)\n"
        "  --target apriltag  every step renders the camera image of an AprilTag target and detects it\n"
        "                     (vpDetectorAprilTag); undetected frames are outages; --set tag_detection=full\n"
        "                     detects every full frame instead of a region of interest around the last detection\n"
        "Parameters for --set:";
  for (const std::string &n : vpQuadrotorScenario::parameterNames())
    os << " " << n;
  os << "\n"
        "Output folder DIR: created if needed; an existing one must be empty or hold only a previous run of this\n"
        "program (metrics.json, log.csv, *.png), whose files are deleted first; anything else is refused. log.csv\n"
        "then metrics.json are written under temporary names and renamed when complete; until the run (plots\n"
        "included) has finished, DIR holds INCOMPLETE. A run that fails in a folder it created removes it.\n";
}

// The controller factory: add a controller here (e.g. the NMPC adapter) and nowhere else.
std::unique_ptr<vpQuadrotorController> makeController(const std::string &name, const vpQuadrotorScenario &sc)
{
  if (name == "ibvs") {
    return std::make_unique<vpQuadrotorIbvsController>(sc.makeCamera().get_bMc(), sc.get("r_star"), sc.ibvsGains());
  }
  if (name == "nmpc") {
    return std::make_unique<vpQuadrotorNMPCController>(sc);
  }
  throw UsageError("unknown controller '" + name + "' (expected ibvs or nmpc)");
}

/// Image-in-the-loop measurement statistics (--target apriltag).
struct DetectionStats
{
  int steps = 0;
  int detections = 0;
  std::vector<double> detectMs;
  double detectionRate() const { return steps > 0 ? static_cast<double>(detections) / steps : 0.0; }
  double detectMsMedian() const
  {
    if (detectMs.empty())
      return 0.0;
    std::vector<double> v = detectMs;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  }
};

/// Renders and detects the AprilTag target each step; converts the detection into the simulator's measurement type.
vpQuadrotorScenario::vpMeasurementSource makeAprilTagSource(const vpQuadrotorScenario &sc, DetectionStats &stats)
{
  const vpSimulatedCamera camera = sc.makeCamera();
  auto tagCam = std::make_shared<vpAprilTagMeasurement>(sc.cameraParameters(), camera.getWidth(), camera.getHeight());
  tagCam->setTag(sc.get("tag_size"));
  // tag_detection = roi (default): detect in a region of interest around the previous detection (moved by its last
  // image displacement), the full frame when the ROI misses, both at a decimation suited to the last detection's
  // size (adaptiveDecimationSide: 2 over a 96 px box, 3 over 144 px; corners refined at full resolution), else at
  // decimation 1: the same detections at a fraction of the cost (doc/latency.md). tag_detection = full: every frame
  // is detected in full at decimation 1.
  vpAprilTagDetectorOptions detectorOptions;
  detectorOptions.useRoi = sc.getChoice("tag_detection") == "roi";
  if (detectorOptions.useRoi)
    detectorOptions.adaptiveDecimationSide = 48.0;
  tagCam->setDetectorOptions(detectorOptions);
  const vpHomogeneousMatrix bMc = camera.get_bMc();
  return [tagCam, bMc, &stats](const vpHomogeneousMatrix &wMb, const vpColVector &p_W, double) {
    const vpAprilTagMeasurementResult &m = tagCam->measure(wMb * bMc, vpAprilTagMeasurement::targetPose(p_W));
    ++stats.steps;
    stats.detectMs.push_back(m.detectMs);
    vpCameraMeasurement out;
    out.inFront = m.trueInFront;
    out.inImage = m.trueInImage;
    if (m.valid) {
      ++stats.detections;
      out.valid = true;
      out.u = m.u;
      out.v = m.v;
      out.bearing = m.bearing;
      out.range = m.range;
    }
    return out;
  };
}

std::string jsonEscape(const std::string &s)
{
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\')
      o += '\\';
    o += c;
  }
  return o;
}

void writeMetrics(const std::string &path, const vpQuadrotorScenario &sc, const std::string &controller,
                  const vpFlightMetrics &m, const std::string &target, const DetectionStats *detection)
{
  std::ofstream f(path);
  if (!f)
    throw std::runtime_error("cannot write " + path);
  f << "{\n" << m.toJsonFields() << ",\n";
  f << "  \"scenario\": \"" << sc.getName() << "\",\n";
  f << "  \"controller\": \"" << jsonEscape(controller) << "\",\n";
  f << "  \"dt\": " << sc.dt() << ",\n";
  if (detection) { // image-in-the-loop only: keeps the point-target file to exactly the keys of doc/simulator.md
    f << "  \"target\": \"" << target << "\",\n";
    f << "  \"detection_rate\": " << detection->detectionRate() << ",\n";
    f << "  \"detect_ms_median\": " << detection->detectMsMedian() << ",\n";
  }
  f << "  \"parameters\": {\n";
  const auto params = sc.effectiveParameters();
  for (size_t i = 0; i < params.size(); ++i) {
    const bool isChoice = sc.isChoice(params[i].first);
    f << "    \"" << params[i].first << "\": " << (isChoice ? "\"" + params[i].second + "\"" : params[i].second)
      << (i + 1 < params.size() ? ",\n" : "\n");
  }
  f << "  }\n}\n";
}
} // namespace

int main(int argc, char **argv)
{
  std::string scenarioName = "stationary", controllerName = "ibvs", outDir, targetName = "point";
  std::vector<std::pair<std::string, std::string>> sets;
  bool plots = true;
  std::unique_ptr<vpQuadrotorScenario> sc;
  std::unique_ptr<vpQuadrotorController> controller;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&](const char *what) -> std::string {
        if (i + 1 >= argc)
          throw UsageError(std::string("missing value after ") + what);
        return argv[++i];
      };
      if (a == "--scenario") {
        scenarioName = next("--scenario");
      } else if (a == "--controller") {
        controllerName = next("--controller");
      } else if (a == "--target") {
        targetName = next("--target");
        if (targetName != "point" && targetName != "apriltag")
          throw UsageError("unknown --target '" + targetName + "' (expected point or apriltag)");
      } else if (a == "--out") {
        outDir = next("--out");
      } else if (a == "--set") {
        const std::string kv = next("--set");
        const size_t eq = kv.find('=');
        if (eq == std::string::npos || eq == 0)
          throw UsageError("--set expects name=value, got '" + kv + "'");
        sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
      } else if (a == "--no-plots") {
        plots = false;
      } else if (a == "--help" || a == "-h") {
        usage(std::cout);
        return 0;
      } else {
        throw UsageError("unknown option '" + a + "'");
      }
    }
    if (outDir.empty())
      throw UsageError("--out DIR is required");
    sc = std::make_unique<vpQuadrotorScenario>(scenarioName);
    for (const auto &kv : sets)
      sc->set(kv.first, kv.second);
    sc->validate();
    if (controllerName != "ibvs" && controllerName != "nmpc")
      throw UsageError("unknown controller '" + controllerName + "' (expected ibvs or nmpc)");
  } catch (const UsageError &e) {
    std::cerr << "error: " << e.what() << "\n";
    usage(std::cerr);
    return 2;
  } catch (const vpException &e) {
    std::cerr << "error: " << e.getStringMessage() << "\n";
    return 2;
  }

  try {
    controller = makeController(controllerName, *sc);
  } catch (const std::exception &e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }

  vpOutputFolder folder(outDir, "tutorial-nmpc-quadrotor", {"metrics.json", "log.csv", "*.png"});
  try {
    folder.prepare();
    const std::clock_t c0 = std::clock();
    DetectionStats detection;
    const bool apriltag = targetName == "apriltag";
    const std::vector<vpFlightRecord> log =
        apriltag ? sc->run(*controller, makeAprilTagSource(*sc, detection)) : sc->run(*controller);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const vpFlightMetrics m = sc->metrics(log);

    std::ofstream csv(folder.partialPath("log.csv"));
    vpFlightRecord::writeCsv(csv, log);
    csv.close();
    if (!csv)
      throw std::runtime_error("cannot write " + folder.partialPath("log.csv"));
    folder.commit("log.csv");
    // metrics.json (the summary) after the log it summarises, each complete under its final name.
    writeMetrics(folder.partialPath("metrics.json"), *sc, controller->name(), m, targetName,
                 apriltag ? &detection : nullptr);
    folder.commit("metrics.json");

    std::cout << "scenario " << sc->getName() << ", controller " << controller->name() << ", " << log.size()
              << " steps, simulation CPU " << cpu << " s\n"
              << (apriltag ? "AprilTag detection rate " + std::to_string(detection.detectionRate()) +
                                 ", detect median " + std::to_string(detection.detectMsMedian()) + " ms\n"
                           : std::string())
              << m.toJson();
    if (plots) {
      // No shell: the output folder reaches the script as one argument, whatever characters it holds.
      const std::vector<std::string> cmd = {"/usr/bin/python3", VISPNMPC_TOOLS_DIR "/plot_flight.py", outDir};
      const int rc = vpSpawnAndWait(cmd);
      if (rc != 0) {
        std::cerr << "error: plotting failed with status " << rc << " (" << vpQuoteCommandLine(cmd) << ")\n";
        folder.fail("plotting failed");
        return 1;
      }
    }
    folder.finish();
  } catch (const vpException &e) {
    std::cerr << "error: " << e.getStringMessage() << "\n";
    folder.fail(e.getStringMessage());
    return 1;
  } catch (const std::exception &e) {
    std::cerr << "error: " << e.what() << "\n";
    folder.fail(e.what());
    return 1;
  }
  return 0;
}
