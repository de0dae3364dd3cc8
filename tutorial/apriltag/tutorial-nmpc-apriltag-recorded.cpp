/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
//! \example tutorial-nmpc-apriltag-recorded.cpp
//! vpServoNMPCTracking on a recorded AprilTag sequence: per frame, detect the tag, build the vpFeatureSphereSO3 (tag
//! centre bearing, range from the tag pose), filter it with the target-motion estimator and solve the NMPC with the
//! recorded vehicle velocity and attitude (what an IMU/VIO gives). On a frame without detection the tracking handles
//! the outage (the estimator's prediction, then the safe hover).
//! The recorded vehicle does not follow the commands (open loop on the recording): this exercises detection,
//! feature building and the solver on real image timing, for every controller on the same images.
#include "apriltag-recorded-common.h"

#include <visp3/core/vpMeterPixelConversion.h>

#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagSequence.h>
#include <visp3/nmpc/vpServoNMPCTracking.h>
#include <visp3/sphere/vpSphereSO3.h>

namespace {
std::string description()
{
  return "Reads a sequence recorded by tutorial-apriltag-record-sequence (DIR/%06d.png, camera.xml,\n"
         "sequence.json, states.csv), detects the tag in every frame, builds a vpFeatureSphereSO3 and solves\n"
         "vpServoNMPCTracking (desired relative position (r* + p_BC,x, 0, 0), the sequence's camera, extrinsics and "
         "image "
         "bound)\n"
         "with the recorded v_W and q_WB. Writes OUT/commands.csv (one row per frame: [c, wx, wy, wz], solve\n"
         "status and time), OUT/summary.json (frames, detections, detection_rate, nan_commands,\n"
         "solve_ms_median, detect_ms_median) and, headless, a few annotated frames OUT/annotated_%06d.png\n"
         "(yellow: image bound, green: detection, blue: true target, red: predicted feature path).\n" +
         apriltag_recorded::frameHandlingHelp();
}
} // namespace

int main(int argc, char **argv)
{
  using namespace apriltag_recorded;
  return runReportingErrors([&]() {
    Options o;
    int horizon = -1;
    CLI::App app{description(), "tutorial-nmpc-apriltag-recorded"};
    addCommonOptions(app, o);
    vpAddIntegerOption(app, "--horizon", horizon, 1, 500, "NMPC horizon (-1: vpServoNMPCConfig's, 20)");
    if (const int rc = parseCommandLine(app, argc, argv, o); rc >= 0)
      return rc;

    const vpAprilTagSequence seq(o.input);
    vpImage<unsigned char> I(seq.getHeight(), seq.getWidth());
    const int nFrames = frameCount(seq, o.maxFrames);
    const vpCameraParameters &cam = seq.getCameraParameters();

    vpServoNMPCTrackingConfig cfg; // the library defaults
    if (horizon > 0)
      cfg.task.horizon = static_cast<unsigned int>(horizon);
    const vpColVector b = seq.getImageBound();
    cfg.buildFrom(cam, seq.get_bMc(), b[0], b[1], b[2], b[3], seq.getRStar(), seq.getDt()); // p* = (r* + p_BC,x, 0, 0)
    cfg.estimator.pixelNoise = vpAprilTagFeatureDetector::assumedPixelNoise;                // the detector's noise
    cfg.estimator.rangeNoise = vpAprilTagFeatureDetector::assumedRangeNoise;
    vpServoNMPCTracking tracking(cfg);      // validates cfg (throws vpException)
    vpNMPCSolver::tuneProcessForRealTime(); // this program is the whole process: keep Ceres' buffers

    vpAprilTagFeatureDetector detector(cam, seq.getTagSize(), seq.getFamily());
    vpFeatureSphereSO3 s;
    AnnotatedFrames annotated(o, nFrames, seq);

    // Outputs only after every input has been checked: a refused input leaves the output folder untouched.
    vpOutputFolder folder = outputFolder(o.out, "tutorial-nmpc-apriltag-recorded");
    writeOutputs(folder, [&]() {
      vpOutputFile csv(folder, "commands.csv");
      csv << "frame,time,detected,u,v,range,c,w_x,w_y,w_z,status,iterations,solve_ms,detect_ms,frame_status\n";
      int detections = 0, nanCommands = 0, frames = 0, badFrames = 0;
      std::vector<double> detectMs, solveMs;
      for (int k = 0; k < nFrames; ++k) {
        const vpAprilTagSequence::vpFrameState &x = seq.getState(static_cast<unsigned int>(k));
        vpAprilTagDetection d;
        const FrameDetection fd = detectFrame(seq, static_cast<unsigned int>(k), detector, I, d, badFrames, detectMs);
        const bool found = fd.found;
        const auto t0 = std::chrono::steady_clock::now();
        vpColVector u(4, NAN);
        if (found) {
          ++detections;
          detector.buildFeature(d, s);
          u = tracking.computeControlLaw(s, x.v_W, x.q_WB);
        } else if (x.valid) {
          u = tracking.computeControlLawWithoutMeasurement(x.v_W, x.q_WB);
        } // else no vehicle state: no command for this frame (frame_status bad_state)
        const double solveTime =
            x.valid ? std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() : NAN;
        if (x.valid) {
          solveMs.push_back(solveTime);
          if (u.size() != 4 || !allFinite(u))
            ++nanCommands;
        }
        ++frames;
        vpServoNMPCSummary sum = tracking.getLastSolveSummary();
        if (!x.valid)
          sum = vpServoNMPCSummary();
        writeDetectionColumns(csv, k, x.time, found, d, s);
        for (unsigned int i = 0; i < 4; ++i)
          csv << "," << num(i < u.size() ? u[i] : NAN);
        csv << "," << static_cast<int>(sum.status) << "," << sum.iterations << "," << num(solveTime) << ","
            << num(fd.detectMs) << "," << frameStatusToken(fd.problem) << "\n";

        if (annotated.wanted(k, fd.ok)) {
          // Predicted feature path: bearings of the plan's feature states, projected when in front of the camera.
          std::vector<vpImagePoint> path;
          const vpNMPCPlan &plan = tracking.getTask().getPlan();
          for (unsigned int i = 0; !plan.empty() && i <= plan.getHorizon(); ++i) {
            const vpColVector n = plan.feature(i).getBearing();
            if (n[2] > 1e-3) {
              double pu = 0.0, pv = 0.0;
              vpMeterPixelConversion::convertPoint(cam, n[0] / n[2], n[1] / n[2], pu, pv);
              path.emplace_back(pv, pu);
            }
          }
          annotated.draw(k, I, found, d, x, path, folder);
        }
      }
      finishRun(csv, folder, Summary{frames, detections, nanCommands, badFrames, detectMs, solveMs, true},
                "tutorial-nmpc-apriltag-recorded");
    });
    return EXIT_SUCCESS;
  });
}
