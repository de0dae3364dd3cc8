/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \example servoSimuSphereSO3FourPointsCamVelocity.cpp
  Classical IBVS of a simulated 6-DOF camera (vpSimulatorCamera) on the four corners of a square, from an initial
  pose rotated by a large angle about the optical axis. The same loop runs twice: with vpFeatureSphereSO3 (tangent
  error on the sphere + range) and with ViSP's vpFeaturePoint (x, y). Writes to --out DIR:
  - metrics.json: for "sphere" and "point": converged, iterations, final_error (norm of the task error),
    max_retreat_m (largest camera displacement backwards along its initial optical axis), min_distance_m (smallest
    distance from the camera centre to the target centre);
  - trajectory.csv: per iteration and feature, the pixels of the four points, the camera position, the error norm;
  - image_trajectories_visp.png: the image trajectories drawn with ViSP (tools/plot_example_trajectories.py draws a
    nicer figure from trajectory.csv).
*/
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/common_app/vpFourPointsReport.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramJson.h>
#include <visp3/core/vpConfig.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/io/vpImageIo.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>
#if defined(VISP_HAVE_X11)
#include <visp3/core/vpDisplay.h>
#include <visp3/gui/vpDisplayX.h>
#endif

#include <visp3/sphere/vpFeatureBuilderSphereSO3.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>

namespace {
struct Options
{
  std::string out = "out-servoSimuSphereSO3";
  double rotationDeg = 150.0; // initial rotation about the optical axis
  double depth = 1.0;         // desired and initial depth of the target (m)
  double lambda = 0.5;
  double dt = 0.04;
  double tol = 1e-4; // convergence: norm of the task error
  int maxIter = 2000;
  bool display = false;
};

struct RunResult
{
  bool converged = false;
  int iterations = 0;
  double finalError = 0.0;
  double maxRetreat = 0.0;
  double minDistance = 0.0;
  std::vector<vpFourPointsSample> samples;
};

enum class Kind
{
  Sphere,
  Point
};

//! The command line; returns -1 to go on, else the exit code (0 after -h, 2 after a command-line error).
int parse(int argc, char **argv, Options &o)
{
  CLI::App app{"Classical IBVS on 4 points: vpFeatureSphereSO3 vs vpFeaturePoint from a rotation about the optical "
               "axis.",
               "servoSimuSphereSO3FourPointsCamVelocity"};
  app.add_option("--out", o.out, "output directory (default out-servoSimuSphereSO3)")->type_name("DIR");
  vpAddNumberOption(app, "--rotation", o.rotationDeg, -3600.0, 3600.0, "initial rotation about the optical axis [deg]");
  vpAddNumberOption(app, "--depth", o.depth, 1e-3, 1e3, "target depth at the initial and desired poses [m]");
  vpAddNumberOption(app, "--lambda", o.lambda, 1e-6, 1e3, "control gain");
  vpAddNumberOption(app, "--dt", o.dt, 1e-6, 10.0, "sampling time [s]");
  vpAddNumberOption(app, "--tol", o.tol, 1e-15, 1e3, "convergence threshold on the task error norm");
  vpAddIntegerOption(app, "--max-iter", o.maxIter, 1, 100000000, "iteration budget per feature");
  app.add_flag("--display", o.display, "show the image (X11) while servoing");
  return vpParseCommandLine(app, argc, argv);
}

RunResult run(Kind kind, const Options &o, const vpFourPointsScene &scene, vpImage<unsigned char> &I)
{
  const size_t n = scene.target.size();
  std::vector<vpPoint> P = scene.target;

  std::vector<vpFeatureSphereSO3> s(n), sd(n);
  std::vector<vpFeaturePoint> p(n), pd(n);
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT); // the sphere error lives in the current tangent plane
  task.setLambda(o.lambda);
  for (size_t i = 0; i < n; ++i) {
    P[i].track(scene.cdMo);
    if (kind == Kind::Sphere) {
      vpFeatureBuilderSphereSO3::create(sd[i], P[i]);
    } else {
      vpFeatureBuilder::create(pd[i], P[i]);
    }
    P[i].track(scene.c0Mo);
    if (kind == Kind::Sphere) {
      vpFeatureBuilderSphereSO3::create(s[i], P[i]);
      task.addFeature(s[i], sd[i]);
    } else {
      vpFeatureBuilder::create(p[i], P[i]);
      task.addFeature(p[i], pd[i]);
    }
  }

  vpSimulatorCamera robot;
  robot.setSamplingTime(o.dt);
  robot.setMaxTranslationVelocity(10.0); // no saturation: compare the control laws themselves
  robot.setMaxRotationVelocity(10.0);
  const vpHomogeneousMatrix wMo; // world = scene.target frame
  robot.setPosition(wMo * scene.c0Mo.inverse());

  RunResult res;
  res.minDistance = std::numeric_limits<double>::infinity();
  for (int it = 0; it <= o.maxIter; ++it) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
    vpFourPointsSample smp = vpFourPointsSampleAt(it, o.dt, cMo, scene.c0Mo);
    for (size_t i = 0; i < n; ++i) {
      P[i].track(cMo);
      if (kind == Kind::Sphere) {
        vpFeatureBuilderSphereSO3::create(s[i], P[i]);
      } else {
        vpFeatureBuilder::create(p[i], P[i]);
      }
      if (i < 4) {
        vpFourPointsPixel(scene.cam, P[i], smp.u[i], smp.v[i]);
      }
    }
    const vpColVector v = task.computeControlLaw();
    const bool done = vpFourPointsRecordStep(res, smp, it, task.getError().frobeniusNorm(), o.tol);

#if defined(VISP_HAVE_X11)
    if (o.display) {
      vpDisplay::display(I);
      for (size_t i = 0; i < n; ++i) {
        if (kind == Kind::Sphere) {
          sd[i].display(scene.cam, I, vpColor::red);
          s[i].display(scene.cam, I, vpColor::green);
        } else {
          pd[i].display(scene.cam, I, vpColor::red);
          p[i].display(scene.cam, I, vpColor::green);
        }
      }
      vpDisplay::displayText(I, 20, 20, kind == Kind::Sphere ? "vpFeatureSphereSO3" : "vpFeaturePoint", vpColor::white);
      vpDisplay::flush(I);
    }
#else
    (void)I;
#endif
    if (done) {
      break;
    }
    robot.setVelocity(vpRobot::CAMERA_FRAME, v);
  }
  task.kill();
  return res;
}

void drawTrajectories(vpImage<vpRGBa> &I, const RunResult &r, const vpColor &color)
{
  for (size_t k = 1; k < r.samples.size(); ++k) {
    for (int i = 0; i < 4; ++i) {
      const vpFourPointsSample &a = r.samples[k - 1], &b = r.samples[k];
      if (std::isfinite(a.u[i]) && std::isfinite(b.u[i])) {
        vpImageDraw::drawLine(I, vpImagePoint(a.v[i], a.u[i]), vpImagePoint(b.v[i], b.u[i]), color, 2);
      }
    }
  }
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
    RunResult sphere, point;
    vpOutputFolder folder(o.out, "servoSimuSphereSO3FourPointsCamVelocity");
    vpWriteOutputs(folder, [&]() {
      vpImage<unsigned char> I(480, 640, 128);
#if defined(VISP_HAVE_X11)
      std::unique_ptr<vpDisplayX> disp;
      if (o.display) {
        disp = std::make_unique<vpDisplayX>(I, 0, 0, "servoSimuSphereSO3FourPointsCamVelocity");
      }
#else
      if (o.display) {
        std::cerr << "No X11 display available in this ViSP build; running headless." << std::endl;
      }
#endif

      sphere = run(Kind::Sphere, o, scene, I);
      point = run(Kind::Point, o, scene, I);

      vpJson j;
      j["scenario"] = vpFourPointsScenarioJson(o.rotationDeg, o.depth, o.lambda, o.dt, o.tol, o.maxIter);
      j["sphere"] = vpFourPointsMetricsJson(sphere);
      j["point"] = vpFourPointsMetricsJson(point);
      folder.writeFile("metrics.json", vpJsonText(j));
      vpFourPointsWriteTrajectory(folder, {{"sphere", &sphere.samples}, {"point", &point.samples}});
      vpImage<vpRGBa> Ifig(480, 640, vpRGBa(255, 255, 255));
      drawTrajectories(Ifig, point, vpColor::red);
      drawTrajectories(Ifig, sphere, vpColor::blue);
      for (const vpPoint &X : scene.target) {
        vpPoint Pd = X;
        Pd.track(scene.cdMo);
        vpImagePoint ip;
        vpMeterPixelConversion::convertPoint(scene.cam, Pd.get_x(), Pd.get_y(), ip);
        vpImageDraw::drawCross(Ifig, ip, 14, vpColor::darkGreen, 2);
      }
      folder.writeImage("image_trajectories_visp.png", Ifig);
    });
    vpFourPointsReport(std::cout, "sphere", sphere) << std::endl;
    vpFourPointsReport(std::cout, "point ", point) << std::endl;
    std::cout << "Wrote " << o.out << "/metrics.json, trajectory.csv, image_trajectories_visp.png" << std::endl;
    return EXIT_SUCCESS;
  });
}
