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
#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagSequence.h>
#include <visp3/common_app/vpAnnotatedFrames.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpRecordedFrames.h>
#include <visp3/common_app/vpRecordedRunSummary.h>
#include <visp3/common_app/vpRecordedSequenceCli.h>
#include <visp3/common_app/vpRunStatistics.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/nmpc/vpServoNMPCTracking.h>
#include <visp3/sphere/vpSphereSO3.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace {
// Predicted feature path of the current plan: the bearings of its feature states, projected when in front of the
// camera.
std::vector<vpImagePoint> predictedPath(const vpServoNMPCTracking &tracking, const vpCameraParameters &cam)
{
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
  return path;
}

std::string description()
{
  return "Reads a sequence recorded by tutorial-apriltag-record-sequence (DIR/%06d.png, camera.xml,\n"
         "sequence.json, states.csv), detects the tag in every frame, builds a vpFeatureSphereSO3 and solves\n"
         "vpServoNMPCTracking (desired relative position (r* + p_BC,x, 0, 0), the sequence's camera, extrinsics and "
         "image bound)\n"
         "with the recorded v_W and q_WB. Writes OUT/commands.csv (one row per frame: [c, wx, wy, wz], solve\n"
         "status and time), OUT/summary.json (frames, detections, detection_rate, nan_commands,\n"
         "solve_ms_median, detect_ms_median) and, headless, a few annotated frames OUT/annotated_%06d.png\n"
         "(yellow: image bound, green: detection, blue: true target, red: predicted feature path).\n" +
         vpRecordedFrameHandlingHelp();
}
} // namespace

int main(int argc, char **argv)
{
  return vpRunReportingErrors([&]() {
    vpRecordedSequenceOptions o;
    int horizon = -1;
    CLI::App app{description(), "tutorial-nmpc-apriltag-recorded"};
    vpAddRecordedSequenceOptions(app, o);
    vpAddIntegerOption(app, "--horizon", horizon, 1, 500, "NMPC horizon (-1: vpServoNMPCConfig's, 20)");
    if (const int rc = vpParseRecordedSequenceCommandLine(app, argc, argv, o); rc >= 0)
      return rc;

    const vpAprilTagSequence seq = vpReadInput([&] { return vpAprilTagSequence(o.input); }); // bad input: exit 2
    vpImage<unsigned char> I(seq.getHeight(), seq.getWidth());
    const int nFrames = vpRecordedFrameCount(seq, o.maxFrames);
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
    vpAnnotatedFrames annotated(o.display, o.saveFrames, nFrames, seq);

    // Outputs only after every input has been checked: a refused input leaves the output folder untouched.
    vpOutputFolder folder(o.out, "tutorial-nmpc-apriltag-recorded");
    vpWriteOutputs(folder, [&]() {
      vpOutputFile csv(folder, "commands.csv");
      csv << "frame,time,detected,u,v,range,c,w_x,w_y,w_z,status,iterations,solve_ms,detect_ms,frame_status\n";
      vpRecordedRunSummary summary;
      summary.hasSolver = true;
      for (int k = 0; k < nFrames; ++k) {
        // Frame k: read, detected, counted (a bad frame is an outage).
        const vpAprilTagSequence::vpFrameState &x = seq.getState(static_cast<unsigned int>(k));
        vpAprilTagDetection d;
        const vpRecordedFrame f = vpDetectRecordedFrame(seq, static_cast<unsigned int>(k), detector, I, d);
        summary.count(f);

        // The command: the tracking with the detection, or through the outage; none without a vehicle state.
        const auto t0 = std::chrono::steady_clock::now();
        vpColVector u(4, NAN);
        if (f.found) {
          detector.buildFeature(d, s);
          u = tracking.computeControlLaw(s, x.v_W, x.q_WB);
        } else if (x.valid) {
          u = tracking.computeControlLawWithoutMeasurement(x.v_W, x.q_WB);
        } // else no vehicle state: no command for this frame (frame_status bad_state)
        const double solveTime =
            x.valid ? std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() : NAN;
        if (x.valid) {
          summary.solveMs.push_back(solveTime);
          if (u.size() != 4 || !vpAllFinite(u))
            ++summary.nanCommands;
        }
        const vpServoNMPCSummary sum = x.valid ? tracking.getLastSolveSummary() : vpServoNMPCSummary();

        vpWriteDetectionColumns(csv, k, x.time, f.found, d, s);
        for (unsigned int i = 0; i < 4; ++i)
          csv << "," << vpCsvNumber(i < u.size() ? u[i] : NAN);
        csv << "," << static_cast<int>(sum.status) << "," << sum.iterations << "," << vpCsvNumber(solveTime) << ","
            << vpCsvNumber(f.detectMs) << "," << vpRecordedFrameStatus(f.problem) << "\n";
        if (annotated.wanted(k, f.ok))
          annotated.draw(k, I, f.found, d, x, predictedPath(tracking, cam), folder);
      }
      vpFinishRecordedRun(csv, folder, summary, "tutorial-nmpc-apriltag-recorded");
    });
    return EXIT_SUCCESS;
  });
}
