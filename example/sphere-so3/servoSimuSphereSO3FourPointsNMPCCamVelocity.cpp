/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \example servoSimuSphereSO3FourPointsNMPCCamVelocity.cpp
  Model predictive IBVS of a simulated 6-DOF camera (vpSimulatorCamera) on the four corners of a square, from the
  initial pose of servoSimuSphereSO3FourPointsCamVelocity (a large rotation about the optical axis), flown three
  times: by vpServoNMPCCamera on four vpFeatureSphereSO3, by the classical vpServo on the same features and by the
  classical vpServo on four vpFeaturePoint. Every controller's twist is saturated to the same limits (the NMPC's
  hard bounds; vpSimulatorCamera scales a classical twist down as a whole). Writes to --out DIR:
  - metrics.json: for "nmpc", "sphere" and "point": converged, iterations, final_error (norm of the
    vpFeatureSphereSO3 task error, the convergence measure of all three), max_retreat_m, min_distance_m (camera
    centre to target centre), min_point_range_m, in_bound_fraction (steps with every point inside the image bound),
    max_translation_mps / max_rotation_radps (largest applied twist component) and, for the NMPC, the median and
    largest solve time;
  - trajectory.csv: per iteration and controller, the pixels of the four points, the camera position, the error;
  tools/plot_example_trajectories.py draws image_trajectories.png from them.
*/
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <visp3/common_app/vpFourPointsReport.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramJson.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpRobot.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include <visp3/nmpc/vpServoNMPCCamera.h>
#include <visp3/sphere/vpFeatureBuilderSphereSO3.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>

namespace {
struct Options
{
  std::string out = "out-servoSimuSphereSO3NMPC";
  double rotationDeg = 150.0; // initial rotation about the optical axis
  double depth = 1.0;         // desired and initial depth of the target (m)
  double lambda = 0.5;        // gain of the classical controllers
  double dt = 0.04;
  double tol = 1e-4; // convergence: norm of the vpFeatureSphereSO3 task error
  int maxIter = 2000;
  double vMax = 0.5, wMax = 1.0; // twist limits per axis (m/s, rad/s)
  unsigned int horizon = 10;
};

enum class Kind
{
  Nmpc,
  Sphere,
  Point
};

struct RunResult
{
  bool converged = false;
  int iterations = 0;
  double finalError = 0, maxRetreat = 0, minDistance = 1e9, minPointRange = 1e9, inBoundFraction = 0;
  double maxTranslation = 0, maxRotation = 0;
  std::vector<double> solveMs;
  std::vector<vpFourPointsSample> samples;
};

int parse(int argc, char **argv, Options &o)
{
  CLI::App app{"Eye-in-hand IBVS on 4 points from a rotation about the optical axis: vpServoNMPCCamera vs classical "
               "vpServo with vpFeatureSphereSO3 and with vpFeaturePoint.",
               "servoSimuSphereSO3FourPointsNMPCCamVelocity"};
  app.add_option("--out", o.out, "output directory (default out-servoSimuSphereSO3NMPC)")->type_name("DIR");
  vpAddNumberOption(app, "--rotation", o.rotationDeg, -3600.0, 3600.0, "initial rotation about the optical axis [deg]");
  vpAddNumberOption(app, "--depth", o.depth, 0.3, 100.0, "target depth at the initial and desired poses [m]");
  vpAddNumberOption(app, "--lambda", o.lambda, 1e-6, 1e3, "gain of the classical controllers");
  vpAddNumberOption(app, "--dt", o.dt, 1e-3, 1.0, "sampling time [s]");
  vpAddNumberOption(app, "--tol", o.tol, 1e-15, 1e3, "convergence threshold on the task error norm");
  vpAddIntegerOption(app, "--max-iter", o.maxIter, 1, 100000000, "iteration budget per controller");
  vpAddNumberOption(app, "--vmax", o.vMax, 1e-3, 1e3, "translation velocity limit per axis [m/s]");
  vpAddNumberOption(app, "--wmax", o.wMax, 1e-3, 1e3, "rotation velocity limit per axis [rad/s]");
  int N = static_cast<int>(o.horizon);
  vpAddIntegerOption(app, "--horizon", N, 1, 200, "NMPC horizon N (steps of dt)");
  const int rc = vpParseCommandLine(app, argc, argv);
  o.horizon = static_cast<unsigned int>(N);
  return rc;
}

RunResult run(Kind kind, const Options &o, const vpFourPointsScene &scene)
{
  const size_t n = scene.target.size();
  std::vector<vpPoint> P = scene.target;
  std::vector<vpFeatureSphereSO3> s(n), s_star(n);
  std::vector<vpFeaturePoint> p(n), p_star(n);
  const double uMin = 10, uMax = 630, vMin = 10, vMax = 470; // image bound, pixels

  //! [NMPC setup]
  vpServoNMPCCamera nmpc; // defaults: N = 10, dt = 0.04 s
  nmpc.setCameraParameters(scene.cam);
  nmpc.setImageBound(uMin, uMax, vMin, vMax);
  nmpc.setVelocityLimits(o.vMax, o.wMax);
  nmpc.setHorizon(o.horizon, o.dt);
  //! [NMPC setup]
  //! [Classical setup]
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT); // the sphere error lives in the current tangent plane
  task.setLambda(o.lambda);
  //! [Classical setup]
  vpServo sphereTask; // the vpFeatureSphereSO3 task error: the convergence measure of every controller
  sphereTask.setServo(vpServo::EYEINHAND_CAMERA);
  sphereTask.setInteractionMatrixType(vpServo::CURRENT);
  for (size_t i = 0; i < n; ++i) {
    P[i].track(scene.cdMo);
    vpFeatureBuilderSphereSO3::create(s_star[i], P[i]);
    vpFeatureBuilder::create(p_star[i], P[i]);
    P[i].track(scene.c0Mo);
    vpFeatureBuilderSphereSO3::create(s[i], P[i]);
    vpFeatureBuilder::create(p[i], P[i]);
    sphereTask.addFeature(s[i], s_star[i]);
    if (kind == Kind::Nmpc) {
      //! [NMPC features]
      nmpc.addFeature(s[i], s_star[i]);
      //! [NMPC features]
    } else if (kind == Kind::Sphere) {
      task.addFeature(s[i], s_star[i]);
    } else {
      task.addFeature(p[i], p_star[i]);
    }
  }

  vpSimulatorCamera robot;
  robot.setSamplingTime(o.dt);
  robot.setMaxTranslationVelocity(o.vMax);
  robot.setMaxRotationVelocity(o.wMax);
  const vpHomogeneousMatrix wMo; // world = scene.target frame
  robot.setPosition(wMo * scene.c0Mo.inverse());
  vpColVector vLim(6);
  for (unsigned int j = 0; j < 6; ++j) {
    vLim[j] = j < 3 ? o.vMax : o.wMax;
  }

  RunResult res;
  int inBound = 0;
  for (int it = 0; it <= o.maxIter; ++it) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
    vpFourPointsSample smp = vpFourPointsSampleAt(it, o.dt, cMo, scene.c0Mo);
    bool allIn = true;
    for (size_t i = 0; i < n; ++i) {
      P[i].track(cMo);
      vpFeatureBuilderSphereSO3::create(s[i], P[i]);
      vpFeatureBuilder::create(p[i], P[i]);
      res.minPointRange = std::min(res.minPointRange, vpFourPointsRange(P[i]));
      double u, v;
      vpFourPointsPixel(scene.cam, P[i], u, v);
      allIn = allIn && u >= uMin && u <= uMax && v >= vMin && v <= vMax; // false for NaN
      if (i < 4) {
        smp.u[i] = u;
        smp.v[i] = v;
      }
    }
    inBound += allIn ? 1 : 0;
    sphereTask.computeControlLaw();
    if (vpFourPointsRecordStep(res, smp, it, sphereTask.getError().frobeniusNorm(), o.tol)) {
      break;
    }
    vpColVector v_c;
    if (kind == Kind::Nmpc) {
      const auto t0 = std::chrono::steady_clock::now();
      //! [NMPC loop]
      // s[i].buildFrom(...) for every point (done above), then:
      v_c = nmpc.computeControlLaw(); // (v, w) in the camera frame, within the bounds
      robot.setVelocity(vpRobot::CAMERA_FRAME, v_c);
      //! [NMPC loop]
      res.solveMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    } else {
      //! [Classical loop]
      v_c = task.computeControlLaw();
      v_c = vpRobot::saturateVelocities(v_c, vLim); // as vpSimulatorCamera would (silently here)
      robot.setVelocity(vpRobot::CAMERA_FRAME, v_c);
      //! [Classical loop]
    }
    vpFourPointsTwistMaxima(v_c, res.maxTranslation, res.maxRotation);
  }
  res.inBoundFraction = static_cast<double>(inBound) / static_cast<double>(res.samples.size());
  task.kill();
  sphereTask.kill();
  return res;
}

vpJson metricsJson(const RunResult &r)
{
  vpJson j = vpFourPointsMetricsJson(r);
  j["min_point_range_m"] = vpJsonNumber(r.minPointRange, 10);
  j["in_bound_fraction"] = vpJsonNumber(r.inBoundFraction, 10);
  j["max_translation_mps"] = vpJsonNumber(r.maxTranslation, 10);
  j["max_rotation_radps"] = vpJsonNumber(r.maxRotation, 10);
  if (!r.solveMs.empty()) {
    std::vector<double> t = r.solveMs;
    std::sort(t.begin(), t.end());
    j["solve_ms_median"] = vpJsonNumber(t[t.size() / 2], 6);
    j["solve_ms_max"] = vpJsonNumber(t.back(), 6);
  }
  return j;
}

} // namespace

int main(int argc, char **argv)
{
  return vpRunReportingErrors([&]() {
    Options o;
    if (const int rc = parse(argc, argv, o); rc >= 0) {
      return rc;
    }
    const vpFourPointsScene scene = vpFourPointsSceneAt(o.depth, o.rotationDeg);
    RunResult nmpc, sphere, point;
    vpOutputFolder folder(o.out, "servoSimuSphereSO3FourPointsNMPCCamVelocity");
    vpWriteOutputs(folder, [&]() {
      nmpc = run(Kind::Nmpc, o, scene);
      sphere = run(Kind::Sphere, o, scene);
      point = run(Kind::Point, o, scene);

      vpJson j;
      j["scenario"] = vpFourPointsScenarioJson(o.rotationDeg, o.depth, o.lambda, o.dt, o.tol, o.maxIter);
      j["scenario"]["vmax_mps"] = vpJsonNumber(o.vMax, 10);
      j["scenario"]["wmax_radps"] = vpJsonNumber(o.wMax, 10);
      j["scenario"]["horizon"] = o.horizon;
      j["scenario"]["image_bound_px"] = {10, 630, 10, 470};
      j["scenario"]["title"] = "Eye-in-hand IBVS, 4 points, " + std::to_string(static_cast<int>(o.rotationDeg)) +
                               " deg about the optical axis, twist limits " + vpJsonNumber(o.vMax, 3).dump() +
                               " m/s, " + vpJsonNumber(o.wMax, 3).dump() + " rad/s";
      j["nmpc"] = metricsJson(nmpc);
      j["sphere"] = metricsJson(sphere);
      j["point"] = metricsJson(point);
      vpFourPointsWriteTrajectory(folder,
                                  {{"nmpc", &nmpc.samples}, {"sphere", &sphere.samples}, {"point", &point.samples}});
      folder.writeFile("metrics.json", vpJsonText(j));
    });
    for (const auto &run :
         {std::make_pair("nmpc  ", &nmpc), std::make_pair("sphere", &sphere), std::make_pair("point ", &point)}) {
      const RunResult &r = *run.second;
      vpFourPointsReport(std::cout, run.first, r) << " in_bound=" << r.inBoundFraction << " max_v=" << r.maxTranslation
                                                  << " max_w=" << r.maxRotation << std::endl;
    }
    std::cout << "Wrote " << o.out << "/metrics.json, trajectory.csv" << std::endl;
    return EXIT_SUCCESS;
  });
}
