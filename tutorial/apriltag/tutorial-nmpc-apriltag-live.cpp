/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
//! \example tutorial-nmpc-apriltag-live.cpp
//! vpServoNMPC on live images: frames from a camera (OpenCV VideoCapture: a V4L2 device index or path) or from a
//! video file; per frame, detect the tag (region of interest around the last detection, or after a missed frame
//! around the estimator's prediction grown by its uncertainty; full-frame fallback),
//! estimate the target motion and solve the NMPC (vpServoNMPCTracking) and write the command with the per-frame
//! timings: detection, estimation, solve and the frame -> command latency (from the moment the frame was grabbed).
//! Without an IMU the vehicle is taken at rest (v_W = 0, level attitude): a hand-held or bench camera.
#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagTexture.h>
#include <visp3/common_app/vpFrameViewer.h>
#include <visp3/common_app/vpInputFile.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramJson.h>
#include <visp3/common_app/vpRunStatistics.h>
#include <visp3/core/vpXmlParserCamera.h>
#include <visp3/nmpc/vpServoNMPCTracking.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace {
const char *description()
{
  return "Reads frames from a camera (OpenCV VideoCapture: --device 0 for /dev/video0, or a device path) or from a\n"
         "video file (--video, any format OpenCV reads), detects the AprilTag in each frame and feeds the bearing and\n"
         "range to vpServoNMPCTracking (desired relative position (r* + 0.1, 0, 0), front\n"
         "camera, image bound 13 % / 15 % inside the image borders), the vehicle taken at rest and level (no IMU).\n"
         "Writes OUT/commands.csv (one row per frame: detection, command [c, wx, wy, wz], solver status, and the\n"
         "times detect_ms, estimate_ms, solve_ms and latency_ms from the frame grab to the command) and\n"
         "OUT/summary.json (frames, detections, detection_rate, roi_hints, nan_commands and the timing medians).\n"
         "The tag is searched in a region of interest around the last detection; after a missed frame, around the\n"
         "estimator's predicted tag centre grown by its uncertainty (roi_hints counts those frames); the full frame\n"
         "when the region misses.";
}

struct LiveOptions
{
  std::string device, video, out, cameraXml, family = "36h11";
  double fx = -1.0, tagSize = 0.5, rStar = 2.0, dt = -1.0, decimation = 1.0, adaptiveSide = 48.0;
  int tagId = 0, horizon = -1, maxFrames = -1;
  bool noRoi = false, display = false;
};

// The command line (CLI11, vpParseCommandLine()): -1 to go on, else the exit code (0 after -h, 2 on an error).
int parseLive(int argc, char **argv, LiveOptions &o)
{
  CLI::App app{description(), "tutorial-nmpc-apriltag-live"};
  app.add_option("--device", o.device,
                 "camera: a V4L2 index (0 = /dev/video0) or a device path; an absent device is an error")
      ->type_name("N|PATH");
  app.add_option("--video", o.video,
                 "video file instead of a camera (or an image sequence pattern, e.g. "
                 "DIR/%06d.png)")
      ->type_name("FILE");
  app.add_option("--out", o.out, "output folder (required)")->type_name("DIR");
  app.add_option("--camera-xml", o.cameraXml,
                 "intrinsics (ViSP XML, camera \"Camera\", perspective without distortion, at the frame size); "
                 "default: fx = fy = --fx, principal point at the image centre")
      ->type_name("FILE");
  vpAddNumberOption(app, "--fx", o.fx, -1.0, 1e7,
                    "focal length (pixels) without --camera-xml (-1: the frame width / 2)");
  vpAddNumberOption(app, "--tag-size", o.tagSize, vpAprilTagFeatureDetector::minTagSize,
                    vpAprilTagFeatureDetector::maxTagSize, "black border side of the tag (m)");
  vpAddIntegerOption(app, "--tag-id", o.tagId, 0, 1000000, "tag id to track");
  app.add_option("--family", o.family, "tag family (default 36h11)")->type_name("NAME");
  vpAddNumberOption(app, "--r-star", o.rStar, 0.1, 1000.0, "desired range (m)");
  vpAddNumberOption(app, "--dt", o.dt, -1.0, 1.0, "control period (s; -1: 1 / the stream's frame rate, else 0.05)");
  vpAddIntegerOption(app, "--horizon", o.horizon, -1, 500, "NMPC horizon (-1: vpServoNMPCConfig's, 20)");
  vpAddNumberOption(app, "--decimation", o.decimation, 1.0, 8.0, "full-frame quad decimation");
  app.add_flag("--no-roi", o.noRoi, "detect the full frame every time");
  vpAddNumberOption(app, "--adaptive-side", o.adaptiveSide, 0.0, 10000.0,
                    "adaptive decimation with the ROI (vpAprilTagDetectorOptions::adaptiveDecimationSide: a tag box "
                    "over 2 PX is searched at decimation floor(side / PX), at most 4; 0 = off, else >= 16)");
  vpAddIntegerOption(app, "--max-frames", o.maxFrames, -1, 10000000, "stop after N frames (-1: at the stream's end)");
  app.add_flag("--display", o.display, "show the frames, the detection and the image bound (needs an X server)");
  app.footer(vpOutputFolderHelp()); // commands.csv, then summary.json last
  if (const int rc = vpParseCommandLine(app, argc, argv); rc >= 0)
    return rc;
  if (o.device.empty() == o.video.empty())
    return vpReportUsageError(app, "give exactly one of --device N|PATH and --video FILE");
  if (o.out.empty())
    return vpReportUsageError(app, "--out DIR is required");
  if (o.adaptiveSide > 0.0 && o.adaptiveSide < 16.0)
    return vpReportUsageError(app,
                              "--adaptive-side must be 0 or in [16, 10000], got " + std::to_string(o.adaptiveSide));
  if (o.horizon == 0)
    return vpReportUsageError(app, "--horizon must be -1 or in [1, 500]");
  if (o.maxFrames == 0)
    return vpReportUsageError(app, "--max-frames must be -1 or >= 1");
  if (!(o.fx == -1.0 || o.fx >= 1e-3))
    return vpReportUsageError(app, "--fx must be -1 or >= 0.001");
  if (!(o.dt == -1.0 || o.dt >= 1e-3))
    return vpReportUsageError(app, "--dt must be -1 or >= 0.001");
  return -1;
}

// Opens the stream; a missing device or an unreadable file is a clear error.
void openStream(const LiveOptions &o, cv::VideoCapture &cap)
{
  if (!o.video.empty()) {
    // An image sequence (OpenCV's printf-style pattern, e.g. DIR/%06d.png) is no single file.
    if (o.video.find('%') == std::string::npos) {
      if (::access(o.video.c_str(), F_OK) != 0)
        throw vpException(vpException::ioError, "video file \"%s\" does not exist", o.video.c_str());
      vpCheckInputFile(o.video, ~static_cast<size_t>(0)); // a regular file: a FIFO or a device would block
    }
    if (!cap.open(o.video, cv::CAP_ANY) || !cap.isOpened())
      throw vpException(vpException::ioError, "OpenCV cannot read the video file \"%s\"", o.video.c_str());
    return;
  }
  const bool isIndex = o.device.find_first_not_of("0123456789") == std::string::npos && o.device.size() < 6;
  const std::string path = isIndex ? "/dev/video" + o.device : o.device;
  if (::access(path.c_str(), F_OK) != 0) // a character device is not a regular file: test that it exists at all
    throw vpException(vpException::ioError, "camera device %s is not present (no such device)", path.c_str());
  const bool opened = isIndex ? cap.open(std::stoi(o.device), cv::CAP_V4L2) : cap.open(path, cv::CAP_V4L2);
  if (!opened || !cap.isOpened())
    throw vpException(vpException::ioError, "cannot open camera device %s (busy, or not a V4L2 capture device)",
                      path.c_str());
}

// The intrinsics: --camera-xml's camera of the frame size, else --fx (or the frame width / 2) at the image centre.
void readIntrinsics(const LiveOptions &o, unsigned int W, unsigned int H, vpCameraParameters &cam)
{
  if (!o.cameraXml.empty()) {
    vpXmlParserCamera xml;
    vpCheckCameraXml(o.cameraXml);
    if (xml.parse(cam, o.cameraXml, "Camera", vpCameraParameters::perspectiveProjWithoutDistortion, W, H) !=
        vpXmlParserCamera::SEQUENCE_OK)
      throw vpException(vpException::ioError, "%s: no camera \"Camera\" of %ux%u without distortion",
                        o.cameraXml.c_str(), W, H);
  }
  vpAprilTagFeatureDetector::checkCamera(cam, o.cameraXml.empty() ? "--fx" : o.cameraXml.c_str());
  // Intrinsics far from the frame size (a field of view under 0.6 deg or over 179 deg) give commands of absurd
  // magnitude: refused up front.
  if (!(cam.get_px() >= 0.005 * W && cam.get_px() <= 100.0 * W && cam.get_py() >= 0.005 * W &&
        cam.get_py() <= 100.0 * W))
    throw vpException(vpException::badValue,
                      "%s: focal lengths px = %.15g, py = %.15g are implausible for a %u px wide frame (allowed "
                      "[%.15g, %.15g])",
                      o.cameraXml.empty() ? "--fx" : o.cameraXml.c_str(), cam.get_px(), cam.get_py(), W, 0.005 * W,
                      100.0 * W);
}

void toGray(const cv::Mat &frame, cv::Mat &gray, vpImage<unsigned char> &I)
{
  if (frame.channels() == 1)
    gray = frame;
  else if (frame.channels() == 3)
    cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
  else
    cv::cvtColor(frame, gray, cv::COLOR_BGRA2GRAY);
  if (gray.depth() != CV_8U)
    throw vpException(vpException::badValue, "frames must have 8-bit channels");
  I.resize(static_cast<unsigned int>(gray.rows), static_cast<unsigned int>(gray.cols), false);
  for (int r = 0; r < gray.rows; ++r)
    std::memcpy(I[r], gray.ptr<unsigned char>(r), static_cast<size_t>(gray.cols));
}

// The region of interest the estimator predicts for this frame (the vehicle at rest and level: camera axes =
// R_BC^T world axes): the projected tag centre c, and a radius of the tag's projected half diagonal
// (f s / (sqrt(2) Z)) plus three predicted standard deviations of the centre (f sigma / Z, sigma the largest lateral
// position standard deviation) plus 24 px. False when the estimator is not trustworthy or the target is not ahead.
bool roiHint(const vpTargetMotionEstimator &estimator, const vpServoNMPCConfig &cfg, const vpCameraParameters &cam,
             double tagSize, unsigned int W, unsigned int H, vpImagePoint &c, double &radius)
{
  if (!estimator.isInitialised() || !estimator.isTrustworthy())
    return false;
  const vpMatrix R_CB = static_cast<vpMatrix>(cfg.R_BC).t();
  const vpColVector c_p = R_CB * (estimator.getRelativePosition() - cfg.p_BC);
  if (!(c_p[2] > 0.1))
    return false;
  const vpMatrix P = estimator.getCovariance();
  vpMatrix Ppp(3, 3);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      Ppp[i][j] = P[i][j];
  const vpMatrix Pc = R_CB * Ppp * R_CB.t();
  const double sigma = std::sqrt(std::max(0.0, std::max(Pc[0][0], Pc[1][1])));
  const double f = std::max(cam.get_px(), cam.get_py());
  c.set_uv(cam.get_u0() + cam.get_px() * c_p[0] / c_p[2], cam.get_v0() + cam.get_py() * c_p[1] / c_p[2]);
  radius = std::min(static_cast<double>(std::max(W, H)), f * (tagSize / std::sqrt(2.0) + 3.0 * sigma) / c_p[2] + 24.0);
  return std::isfinite(c.get_u()) && std::isfinite(c.get_v()) && std::isfinite(radius) && radius > 0.0;
}

double msSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

int main(int argc, char **argv)
{
  return vpRunReportingErrors([&]() {
    LiveOptions o;
    if (const int rc = parseLive(argc, argv, o); rc >= 0)
      return rc;
    const vpDetectorAprilTag::vpAprilTagFamily family = vpAprilTagTexture::familyFromString(o.family);

    // The inputs (stream, first frame, intrinsics): whatever they refuse is a bad input, exit 2.
    cv::VideoCapture cap;
    cv::Mat frame, gray;
    vpImage<unsigned char> I;
    auto tGrab = std::chrono::steady_clock::now();
    vpReadInput([&] {
      openStream(o, cap);
      if (!cap.read(frame) || frame.empty())
        throw vpException(vpException::ioError, "the stream gave no frame");
      toGray(frame, gray, I);
      vpAprilTagFeatureDetector::checkImageSize(I.getWidth(), I.getHeight(), "frame");
    });
    const unsigned int W = I.getWidth(), H = I.getHeight();

    vpCameraParameters cam(o.fx > 0 ? o.fx : 0.5 * W, o.fx > 0 ? o.fx : 0.5 * W, 0.5 * W, 0.5 * H);
    vpReadInput([&] { readIntrinsics(o, W, H, cam); });
    double dt = o.dt;
    if (dt <= 0.0) {
      const double fps = cap.get(cv::CAP_PROP_FPS);
      dt = (fps >= 1.0 && fps <= 1000.0) ? 1.0 / fps : 0.05;
    }

    vpServoNMPCTrackingConfig tcfg; // the library defaults
    if (o.horizon > 0)
      tcfg.task.horizon = static_cast<unsigned int>(o.horizon);
    // Front-looking camera 0.1 m ahead of the body origin (vpServoNMPCConfig's default extrinsics); p* = (r* + 0.1,
    // 0, 0).
    const vpHomogeneousMatrix bMc(vpTranslationVector(tcfg.task.p_BC[0], tcfg.task.p_BC[1], tcfg.task.p_BC[2]),
                                  tcfg.task.R_BC);
    tcfg.buildFrom(cam, bMc, 0.13 * W, 0.87 * W, 0.15 * H, 0.85 * H, o.rStar, dt);
    tcfg.estimator.pixelNoise = vpAprilTagFeatureDetector::assumedPixelNoise; // the detector's noise
    tcfg.estimator.rangeNoise = vpAprilTagFeatureDetector::assumedRangeNoise;
    vpServoNMPCTracking tracking(tcfg); // validates the configuration
    const vpServoNMPCConfig &cfg = tracking.getConfig().task;

    vpAprilTagDetectorOptions dopt;
    dopt.family = family;
    dopt.decimation = o.decimation;
    if (!o.noRoi)
      dopt.adaptiveDecimationSide = o.adaptiveSide;
    dopt.useRoi = !o.noRoi;
    vpAprilTagFeatureDetector detector(cam, o.tagSize, dopt);

    const vpColVector v_W(3, 0.0); // no IMU: at rest and level
    const vpQuaternionVector q_WB(0.0, 0.0, 0.0, 1.0);
    vpImage<vpRGBa> C(H, W);
    vpFrameViewer viewer;
    viewer.open(C, o.display);
    const vpRect bound(vpImagePoint(cfg.boundVMin, cfg.boundUMin), vpImagePoint(cfg.boundVMax, cfg.boundUMax));

    vpOutputFolder folder(o.out, "tutorial-nmpc-apriltag-live");
    vpWriteOutputs(folder, [&]() {
      vpOutputFile csv(folder, "commands.csv");
      csv << "frame,detected,u,v,range,roi,c,w_x,w_y,w_z,status,detect_ms,estimate_ms,solve_ms,latency_ms\n";
      int frames = 0, detections = 0, nanCommands = 0;
      std::vector<double> detectMs, estimateMs, solveMs, latencyMs;
      bool haveFrame = true, prevFound = true; // frame 0: nothing to predict from
      int hints = 0;
      while (haveFrame && (o.maxFrames < 0 || frames < o.maxFrames)) {
        if (frames > 0) {
          if (!cap.read(frame) || frame.empty())
            break;
          tGrab = std::chrono::steady_clock::now(); // the frame is in memory: latency starts here
          toGray(frame, gray, I);
          if (I.getWidth() != W || I.getHeight() != H)
            throw vpException(vpException::badValue, "frame %d is %ux%u, the stream started at %ux%u", frames,
                              I.getWidth(), I.getHeight(), W, H);
        }
        // The estimator's prediction for this frame; after a missed frame (the detector's own ROI seed is then
        // stale) it seeds the ROI: the predicted tag centre, grown by its uncertainty (roiHint()).
        auto t1 = std::chrono::steady_clock::now();
        vpImagePoint hintCentre;
        double hintRadius = 0.0;
        const bool hinted = !o.noRoi && !prevFound &&
                            roiHint(tracking.getEstimator(), cfg, cam, o.tagSize, W, H, hintCentre, hintRadius);
        if (hinted)
          detector.setRoiHint(hintCentre, hintRadius);
        const double tHint = msSince(t1);

        vpAprilTagDetection d;
        const bool found = detector.detect(I, o.tagId, d) && (d.poseValid || std::isfinite(d.rangeSize));
        const double tDetect = detector.getLastDetectionTime();
        const double range = found ? (d.poseValid ? d.rangePose : d.rangeSize) : NAN;
        prevFound = found;
        hints += hinted ? 1 : 0;

        // Estimate and solve: one call per frame, with the detection or without one.
        t1 = std::chrono::steady_clock::now();
        const vpColVector u = found ? tracking.computeControlLawFromBearing(d.bearing, range, v_W, q_WB)
                                    : tracking.computeControlLawWithoutMeasurement(v_W, q_WB);
        const double tTrack = msSince(t1);
        const double tSolve = tracking.getLastSolveSummary().solveTime * 1e3;
        const double tEstimate = tHint + std::max(0.0, tTrack - tSolve);
        const double latency = msSince(tGrab);
        ++frames;
        detections += found ? 1 : 0;
        if (u.size() != 4 || !vpAllFinite(u))
          ++nanCommands;
        detectMs.push_back(tDetect);
        estimateMs.push_back(tEstimate);
        solveMs.push_back(tSolve);
        latencyMs.push_back(latency);
        const vpServoNMPCSummary &sum = tracking.getLastSolveSummary();
        csv << frames - 1 << "," << (found ? 1 : 0) << "," << vpCsvNumber(found ? d.centre.get_u() : NAN) << ","
            << vpCsvNumber(found ? d.centre.get_v() : NAN) << "," << vpCsvNumber(range) << ","
            << (detector.getLastDetectionMode() == vpAprilTagFeatureDetector::DETECTION_ROI ? 1 : 0);
        for (unsigned int i = 0; i < 4; ++i)
          csv << "," << vpCsvNumber(i < u.size() ? u[i] : NAN);
        csv << "," << static_cast<int>(sum.status) << "," << vpCsvNumber(tDetect) << "," << vpCsvNumber(tEstimate)
            << "," << vpCsvNumber(tSolve) << "," << vpCsvNumber(latency) << "\n";
        if (o.display) {
          vpAnnotateFrame(I, C, bound, found, d, NAN, NAN, {});
          viewer.show(C);
        }
      }
      if (frames == 0)
        throw vpException(vpException::ioError, "no frame processed: no result to report");
      csv.commit();
      const double rate = frames > 0 ? static_cast<double>(detections) / frames : 0.0;
      vpJson js = vpDetectionSummaryJson("tutorial-nmpc-apriltag-live", frames, detections);
      js["width"] = W;
      js["height"] = H;
      js["roi_hints"] = hints;
      js["nan_commands"] = nanCommands;
      js["detect_ms_median"] = vpJsonNumber(vpMedian(detectMs), 9);
      js["estimate_ms_median"] = vpJsonNumber(vpMedian(estimateMs), 9);
      js["solve_ms_median"] = vpJsonNumber(vpMedian(solveMs), 9);
      js["latency_ms_median"] = vpJsonNumber(vpMedian(latencyMs), 9);
      folder.writeFile("summary.json", vpJsonText(js));
      std::cout << "frames " << frames << ", detections " << detections << " (rate " << rate << "), nan commands "
                << nanCommands << ", medians: detect " << vpMedian(detectMs) << " ms, estimate " << vpMedian(estimateMs)
                << " ms, solve " << vpMedian(solveMs) << " ms, frame->command " << vpMedian(latencyMs) << " ms"
                << std::endl;
    });
    return EXIT_SUCCESS;
  });
}
