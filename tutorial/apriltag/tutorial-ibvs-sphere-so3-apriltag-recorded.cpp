/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
//! \example tutorial-ibvs-sphere-so3-apriltag-recorded.cpp
//! Classical IBVS with vpFeatureSphereSO3 on a recorded AprilTag sequence: per frame, detect the tag, build the
//! spherical feature (tag centre bearing, range from the tag pose) and compute the camera velocity with vpServo
//! (eye-in-hand, current interaction matrix, desired feature = tag on the optical axis at r*). The velocity is what
//! a velocity-controlled camera would be sent; the recorded vehicle does not follow it (open loop on the recording),
//! which is the point: the same images for every controller.
#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagSequence.h>
#include <visp3/common_app/vpAnnotatedFrames.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpRecordedFrames.h>
#include <visp3/common_app/vpRecordedRunSummary.h>
#include <visp3/common_app/vpRecordedSequenceCli.h>
#include <visp3/common_app/vpRunStatistics.h>
#include <visp3/vs/vpServo.h>

#include <cstdlib>
#include <limits>
#include <string>

namespace {
std::string description()
{
  return "Reads a sequence recorded by tutorial-apriltag-record-sequence (DIR/%06d.png, camera.xml,\n"
         "sequence.json, states.csv), detects the tag in every frame, builds a vpFeatureSphereSO3 and runs\n"
         "vpServo (EYEINHAND_CAMERA, CURRENT interaction matrix) towards the tag on the optical axis at r*.\n"
         "Writes OUT/commands.csv (one row per frame: camera velocity, zero on an outage), OUT/summary.json\n"
         "(frames, detections, detection_rate, nan_commands, detect_ms_median) and, headless, a few annotated\n"
         "frames OUT/annotated_%06d.png (yellow: image bound, green: detection, blue: true target).\n" +
         vpRecordedFrameHandlingHelp();
}
} // namespace

int main(int argc, char **argv)
{
  return vpRunReportingErrors([&]() {
    vpRecordedSequenceOptions o;
    double lambda = 0.5;
    CLI::App app{description(), "tutorial-ibvs-sphere-so3-apriltag-recorded"};
    vpAddRecordedSequenceOptions(app, o);
    vpAddNumberOption(app, "--lambda", lambda, 1e-6, 1e3, "vpServo gain");
    if (const int rc = vpParseRecordedSequenceCommandLine(app, argc, argv, o); rc >= 0)
      return rc;

    const vpAprilTagSequence seq = vpReadInput([&] { return vpAprilTagSequence(o.input); }); // bad input: exit 2
    vpImage<unsigned char> I(seq.getHeight(), seq.getWidth());
    const int nFrames = vpRecordedFrameCount(seq, o.maxFrames);

    vpAprilTagFeatureDetector detector(seq.getCameraParameters(), seq.getTagSize(), seq.getFamily());
    vpFeatureSphereSO3 s, sStar;
    sStar.buildFrom(vpColVector({0.0, 0.0, 1.0}), seq.getRStar());
    vpServo task;
    task.setServo(vpServo::EYEINHAND_CAMERA);
    task.setInteractionMatrixType(vpServo::CURRENT);
    task.setLambda(lambda);
    task.addFeature(s, sStar);

    vpAnnotatedFrames annotated(o.display, o.saveFrames, nFrames, seq);

    // Outputs only after every input has been checked: a refused input leaves the output folder untouched.
    vpOutputFolder folder(o.out, "tutorial-ibvs-sphere-so3-apriltag-recorded");
    vpWriteOutputs(folder, [&]() {
      vpOutputFile csv(folder, "commands.csv");
      csv << "frame,time,detected,u,v,range,error_norm,v_x,v_y,v_z,w_x,w_y,w_z,detect_ms,frame_status\n";
      vpRecordedRunSummary summary;
      for (int k = 0; k < nFrames; ++k) {
        // Frame k: read, detected, counted (a bad frame is an outage).
        const vpAprilTagSequence::vpFrameState &x = seq.getState(static_cast<unsigned int>(k));
        vpAprilTagDetection d;
        const vpRecordedFrame f = vpDetectRecordedFrame(seq, static_cast<unsigned int>(k), detector, I, d);
        summary.count(f);

        // The camera velocity: vpServo on the spherical feature, zero on an outage.
        vpColVector v(6, 0.0);
        double errorNorm = std::numeric_limits<double>::quiet_NaN();
        if (f.found) {
          detector.buildFeature(d, s);
          v = task.computeControlLaw();
          errorNorm = task.getError().frobeniusNorm();
        }
        if (!vpAllFinite(v))
          ++summary.nanCommands;

        vpWriteDetectionColumns(csv, k, x.time, f.found, d, s);
        csv << "," << vpCsvNumber(errorNorm);
        for (unsigned int i = 0; i < 6; ++i)
          csv << "," << vpCsvNumber(v[i]);
        csv << "," << vpCsvNumber(f.detectMs) << "," << vpRecordedFrameStatus(f.problem) << "\n";
        if (annotated.wanted(k, f.ok))
          annotated.draw(k, I, f.found, d, x, {}, folder);
      }
      vpFinishRecordedRun(csv, folder, summary, "tutorial-ibvs-sphere-so3-apriltag-recorded");
    });
    return EXIT_SUCCESS;
  });
}
