/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
//! \example tutorial-apriltag-record-sequence.cpp
//! Records an image-in-the-loop flight as a ViSP image sequence: the quadrotor of a scenario (vpQuadrotorScenario)
//! flies the scenario's closed loop (vpQuadrotorScenario::run(), the scenario runner's, with its state-sensor noise
//! and latency) on AprilTag detections in images rendered for its camera (vpAprilTagMeasurement); every
//! control step writes a grayscale PNG frame %06d.png, and the sequence gets the camera as ViSP XML
//! (vpXmlParserCamera), a CSV of the vehicle state (what an IMU/VIO gives) and of the true target pixel and range,
//! and a sequence.json describing the tag and the camera mounting. Deterministic: the same command line writes the
//! same bytes.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/common_app/vpInputFile.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramJson.h>
#include <visp3/common_app/vpRunStatistics.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/core/vpXmlParserCamera.h>
#include <visp3/io/vpImageIo.h>

#include <visp3/apriltag/vpAprilTagMeasurement.h>
#include <visp3/common_app/vpFlightParameters.h>
#include <visp3/flight/vpAprilTagMeasurementSource.h>
#include <visp3/flight/vpQuadrotorControllerFactory.h>
#include <visp3/nmpc/vpNMPCSolver.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

namespace {
const char *description()
{
  return "Flies the scenario closed loop with the classical IBVS baseline (vpQuadrotorIbvsController) on AprilTag\n"
         "detections in rendered images and records the sequence in DIR:\n"
         "  %06d.png       grayscale frames (vpVideoReader reads DIR/%06d.png)\n"
         "  camera.xml     intrinsics of the frames (vpXmlParserCamera, camera \"Camera\", no distortion)\n"
         "  states.csv     per frame: time, v_W, q_WB (x y z w), w_B, p_W, target position, true pixel and range\n"
         "  sequence.json  tag family/id/size, camera extrinsics bMc, dt, r*, image size";
}

const char *footerText()
{
  return vpOutputFolderHelp();
} // %06d.png, camera.xml, states.csv, sequence.json last

//! The camera file as vpXmlParserCamera writes it, saved in a private temporary folder (the parser writes through a
//! path) and returned as text, for the output folder to write new and checked.
std::string cameraXml(const vpCameraParameters &cam, unsigned int W, unsigned int H)
{
  char dir[] = "/tmp/vispnmpc-camera-XXXXXX";
  if (!mkdtemp(dir))
    throw vpException(vpException::ioError, "cannot create a temporary folder for camera.xml");
  const std::string path = std::string(dir) + "/camera.xml";
  vpXmlParserCamera xml;
  const bool saved = xml.save(cam, path.c_str(), "Camera", W, H) == vpXmlParserCamera::SEQUENCE_OK;
  std::string text;
  try {
    if (saved)
      text = vpReadInputFile(path, 1u << 20);
  } catch (const vpException &) {
  }
  std::remove(path.c_str());
  rmdir(dir);
  if (!saved || text.empty())
    throw vpException(vpException::ioError, "cannot write the camera parameters (camera.xml)");
  return text;
}

double median(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

} // namespace

int main(int argc, char **argv)
{
  std::unique_ptr<vpOutputFolder> folder;
  try {
    std::string scenarioName, outDir, controllerName = "ibvs", background;
    double duration = -1.0, tagSize = 1.0, noise = 0.0, blur = 0.0, decimate = 1.0;
    int scale = 2;
    unsigned int seed = 1;
    std::vector<std::string> overrides;
    CLI::App app{description(), "tutorial-apriltag-record-sequence"};
    app.footer(footerText());
    app.add_option("--scenario", scenarioName, "scenario to fly (required)")
        ->type_name("gate|moving|stationary|experiment");
    app.add_option("--out", outDir, "output folder (required)")->type_name("DIR");
    app.add_option(
           "--controller", controllerName,
           "ibvs (default) or nmpc (vpQuadrotorNMPCController, configured from the scenario as in the scenario runner)")
        ->check(CLI::IsMember({"ibvs", "nmpc"}).description(""))
        ->type_name("NAME");
    vpAddNumberOption(app, "--duration", duration, 0.0, 3600.0, "seconds to record, > 0 (-1: the scenario's)");
    vpAddIntegerOption(app, "--scale", scale, 1, 8,
                       "render at 1/K of the scenario's resolution with the intrinsics scaled to match (2: 376x240, "
                       "fx = 188)");
    vpAddNumberOption(app, "--tag-size", tagSize, 1e-4, 1e4, "black border of the tag [m]; the white target is 1.5 S");
    vpAddNumberOption(app, "--quad-decimate", decimate, 1.0, 100.0, "AprilTag quad decimation of the detector");
    app.add_option("--background", background,
                   "background image (default: ViSP's Klimt image, or a generated pattern if missing; \"generated\" "
                   "forces the generated pattern, which compresses better)")
        ->type_name("F");
    vpAddNumberOption(app, "--noise", noise, 0.0, 1e3, "Gaussian pixel noise [grey levels]");
    vpAddNumberOption(app, "--blur", blur, 0.0, 1e3, "Gaussian blur [px]");
    vpAddIntegerOption(app, "--seed", seed, 0, 4294967295LL, "seed of the image noise");
    app.add_option("--set", overrides,
                   "override a scenario or controller parameter (repeatable; the names of tutorial-nmpc-quadrotor -h)")
        ->type_name("NAME=VALUE")
        ->expected(1)
        ->take_all()
        ->check(CLI::Validator(
            [](std::string &kv) {
              return kv.find('=') == std::string::npos ? "expects NAME=VALUE, got \"" + kv + "\"" : std::string();
            },
            ""));
    if (const int rc = vpParseCommandLine(app, argc, argv); rc >= 0)
      return rc;
    if (scenarioName.empty() || outDir.empty())
      return vpReportUsageError(app, "--scenario and --out are required");
    if (app.count("--duration") && !(duration > 0.0))
      return vpReportUsageError(app, "option --duration must be > 0 s, got " + vpCsvNumber(duration));
    if (scale < 1 || scale > 8)
      throw vpException(vpException::badValue, "--scale must be an integer in [1, 8]");
    if (!(tagSize > 0.0))
      throw vpException(vpException::badValue, "--tag-size must be > 0");

    vpFlightConfiguration config = vpFlightConfiguration::preset(scenarioName);
    for (const std::string &kv : overrides)
      vpFlightParameters::set(config, kv);
    if (duration > 0.0)
      config.scenario.simulation.duration = duration;
    config.validate();
    const vpQuadrotorScenario sc(config.scenario);
    const double dt = sc.dt();
    const int steps = static_cast<int>(std::lround(sc.options().simulation.duration / dt));

    const vpCameraSensorModel camera = sc.makeCamera();
    const vpHomogeneousMatrix bMc = camera.get_bMc();
    const vpCameraParameters camFull = sc.cameraParameters();
    const unsigned int W = camera.getWidth() / scale, H = camera.getHeight() / scale;
    // Scaling an image by 1/K maps pixel centre u to (u + 0.5)/K - 0.5 (ViSP's integer pixel centres).
    const double k = 1.0 / scale;
    const vpCameraParameters cam(camFull.get_px() * k, camFull.get_py() * k, (camFull.get_u0() + 0.5) * k - 0.5,
                                 (camFull.get_v0() + 0.5) * k - 0.5);

    vpAprilTagMeasurement meas(cam, W, H);
    meas.getRenderer().setTarget(vpDetectorAprilTag::TAG_36h11, 0, tagSize, 1.5 * tagSize);
    meas.setTagSize(tagSize);
    if (!(decimate >= 1.0))
      throw vpException(vpException::badValue, "--quad-decimate must be >= 1");
    meas.getDetector().getDetector().setAprilTagQuadDecimate(static_cast<float>(decimate));
    if (!background.empty() && background != "generated") {
      // An explicit file must be an image: the renderer's silent fallback to the generated pattern is for the
      // default (ViSP's Klimt image may not be installed), not for a mistyped path.
      vpImage<unsigned char> B;
      try {
        vpCheckInputFile(background, 512u * 1024u * 1024u); // a regular file: never a FIFO or a device
        vpImageIo::read(B, background);
      } catch (const vpException &e) {
        throw vpException(vpException::ioError, "--background \"%s\": cannot read the image (%s)", background.c_str(),
                          e.getStringMessage().c_str());
      }
      if (B.getSize() == 0)
        throw vpException(vpException::ioError, "--background \"%s\": empty image", background.c_str());
    }
    if (!background.empty())
      meas.getRenderer().setBackground(background == "generated" ? "/nonexistent/use-generated" : background, 30.0,
                                       3.0);
    try {
      meas.getRenderer().setBlur(blur);
    } catch (const vpException &e) {
      throw vpException(vpException::badValue, "--blur %.15g with --scale %d: %s", blur, scale,
                        e.getStringMessage().c_str());
    }
    meas.getRenderer().setNoise(noise, seed);

    // The controller, built as every program builds it (vpQuadrotorControllerFactory: the scenario's configuration).
    const std::unique_ptr<vpQuadrotorController> controller =
        vpQuadrotorControllerFactory::create(controllerName, sc, config.controllers);
    if (controllerName == "nmpc")
      vpNMPCSolver::tuneProcessForRealTime(); // this program is the whole process: keep Ceres' buffers

    // Outputs only now that every option has been checked (see -h for the output-folder behaviour).
    folder = std::make_unique<vpOutputFolder>(outDir, "tutorial-apriltag-record-sequence");
    folder->prepare(); // also removes the frames of an earlier, longer recording (listed in its run record)
    folder->writeFile("camera.xml", cameraXml(cam, W, H));

    // The scenario's closed loop (vpQuadrotorScenario::run, as the scenario runner's --target apriltag) with a
    // measurement source that renders the frame, writes it and detects the tag: the controller only sees the
    // detection (scaled pixels are mapped back to the scenario's full-resolution camera, which the IBVS baseline
    // assumes; the bearing is resolution independent).
    std::vector<vpAprilTagMeasurementResult> frames; // what each frame's detection gave, for states.csv
    frames.reserve(static_cast<size_t>(steps));
    std::vector<double> detectMs, renderMs; // printed only: wall times would break the byte-identical outputs
    int detections = 0;
    auto source = [&](const vpHomogeneousMatrix &wMb, const vpColVector &pT, double) {
      const vpAprilTagMeasurementResult &m = meas.measure(wMb * bMc, vpAprilTagMeasurement::targetPose(pT));
      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", static_cast<int>(frames.size()));
      detectMs.push_back(m.detectMs);
      renderMs.push_back(m.renderMs);
      folder->writeImage(name, meas.getImage(), 9); // PNG at the highest zlib level, deterministic
      frames.push_back(m);
      vpCameraMeasurement out = vpCameraMeasurementOf(m);
      if (out.valid) {
        ++detections;
        out.u = (m.u + 0.5) * scale - 0.5;
        out.v = (m.v + 0.5) * scale - 0.5;
      }
      return out;
    };
    const std::vector<vpFlightRecord> log = sc.run(*controller, source);

    if (log.empty())
      throw vpException(vpException::badValue, "the recording has no frame");
    vpOutputFile csv(*folder, "states.csv");
    csv << "frame,time,v_x,v_y,v_z,q_x,q_y,q_z,q_w,w_x,w_y,w_z,p_x,p_y,p_z,target_x,target_y,target_z,"
           "true_u,true_v,true_range,true_in_image,detected,det_u,det_v,det_range\n";
    double maxRoll = 0.0, maxPitch = 0.0, maxSpeed = 0.0;
    for (size_t f = 0; f < log.size(); ++f) {
      const vpFlightRecord &r = log[f];
      const vpAprilTagMeasurementResult &m = frames[f];
      csv << f << "," << vpCsvNumber(r.t);
      for (unsigned int i = 0; i < 3; ++i)
        csv << "," << vpCsvNumber(r.v[i]);
      for (unsigned int i = 0; i < 4; ++i)
        csv << "," << vpCsvNumber(r.q[i]);
      for (unsigned int i = 0; i < 3; ++i)
        csv << "," << vpCsvNumber(r.w[i]);
      for (unsigned int i = 0; i < 3; ++i)
        csv << "," << vpCsvNumber(r.p[i]);
      for (unsigned int i = 0; i < 3; ++i)
        csv << "," << vpCsvNumber(r.target[i]);
      csv << "," << vpCsvNumber(m.trueU) << "," << vpCsvNumber(m.trueV) << "," << vpCsvNumber(m.trueRange) << ","
          << (m.trueInImage ? 1 : 0) << "," << (m.valid ? 1 : 0) << "," << vpCsvNumber(m.u) << "," << vpCsvNumber(m.v)
          << "," << vpCsvNumber(m.range) << "\n";
      maxRoll = std::max(maxRoll, std::fabs(r.rpy[0]));
      maxPitch = std::max(maxPitch, std::fabs(r.rpy[1]));
      maxSpeed = std::max(maxSpeed, vpColVector({r.v[0], r.v[1], r.v[2]}).frobeniusNorm());
    }

    csv.commit();

    vpJson js; // written last: a sequence without sequence.json is not complete
    js["scenario"] = scenarioName;
    js["frames"] = steps;
    js["dt"] = vpJsonNumber(dt, 9);
    js["image_width"] = W;
    js["image_height"] = H;
    js["scale"] = scale;
    js["tag_family"] = "36h11";
    js["tag_id"] = 0;
    js["tag_size"] = vpJsonNumber(tagSize, 9);
    js["background"] = meas.getRenderer().usesGeneratedBackground() ? "generated" : "image";
    js["target_size"] = vpJsonNumber(meas.getRenderer().getTargetSize(), 9);
    const double boundW = sc.options().camera.boundWidth, boundH = sc.options().camera.boundHeight;
    js["r_star"] = vpJsonNumber(sc.rStar(), 9);
    js["image_bound"] = {
        vpJsonNumber(cam.get_u0() - 0.5 * boundW * k, 9), vpJsonNumber(cam.get_u0() + 0.5 * boundW * k, 9),
        vpJsonNumber(cam.get_v0() - 0.5 * boundH * k, 9), vpJsonNumber(cam.get_v0() + 0.5 * boundH * k, 9)};
    vpJson m = vpJson::array();
    for (unsigned int i = 0; i < 4; ++i)
      for (unsigned int j = 0; j < 4; ++j)
        m.push_back(vpJsonNumber(bMc[i][j], 9));
    js["bMc"] = std::move(m);
    js["noise"] = vpJsonNumber(noise, 9);
    js["blur"] = vpJsonNumber(blur, 9);
    js["seed"] = seed;
    js["recording_controller"] = controllerName;
    js["detections"] = detections;
    js["max_roll_deg"] = vpJsonNumber(vpMath::deg(maxRoll), 9);
    js["max_pitch_deg"] = vpJsonNumber(vpMath::deg(maxPitch), 9);
    js["max_speed_mps"] = vpJsonNumber(maxSpeed, 9);
    folder->writeFile("sequence.json", vpJsonText(js));
    folder->finish();
    std::cout << "recorded " << steps << " frames (" << W << "x" << H << ") in " << outDir << ", detections "
              << detections << ", max roll " << vpMath::deg(maxRoll) << " deg, max pitch " << vpMath::deg(maxPitch)
              << " deg, max speed " << maxSpeed << " m/s, median detect " << median(detectMs) << " ms, render "
              << median(renderMs) << " ms" << std::endl;
    return EXIT_SUCCESS;
  } catch (const std::exception &e) {
    // Before the output folder exists every failure comes from checking an option or an input: a usage error.
    if (!folder) {
      std::cerr << "error: " << vpExceptionText(e)
                << "\nRun tutorial-apriltag-record-sequence --help for more "
                   "information.\n";
      return vpExitUsage;
    }
    folder->fail(vpExceptionText(e));
    return vpReportRunError(e);
  }
}
