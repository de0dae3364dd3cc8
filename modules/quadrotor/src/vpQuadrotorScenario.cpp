#include <visp3/quadrotor/vpQuadrotorScenario.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <random>

#include <visp3/core/vpException.h>
#include <visp3/core/vpMath.h>
#include <visp3/quadrotor/vpQuadrotorSimulator.h>

vpQuadrotorScenario::vpQuadrotorScenario(const std::string &name)
    : m_options(vpQuadrotorScenarioOptions::preset(name)), m_vehicle()
{
}

vpQuadrotorScenario::vpQuadrotorScenario(const vpQuadrotorScenarioOptions &options) : m_options(options), m_vehicle()
{
  m_options.validate();
}

vpCameraSensorModel vpQuadrotorScenario::makeCamera() const
{
  const vpCameraSensorModelOptions &c = m_options.camera;
  vpCameraSensorModel cam(cameraParameters(), c.imageWidth, c.imageHeight, vpColVector({c.offsetX, 0.0, 0.0}),
                          c.tiltDeg);
  cam.setPixelNoise(c.pixelNoise);
  cam.setRangeNoise(c.rangeNoise);
  cam.setDropout(c.dropout, c.dropoutBurst);
  cam.setLatency(c.latencySteps);
  cam.setSeed(m_options.simulation.seed);
  return cam;
}

vpSimulatedTarget vpQuadrotorScenario::makeTarget() const
{
  const vpSimulatedTargetOptions &t = m_options.target;
  const vpColVector p0 = vpColVector({t.x, t.y, t.z});
  switch (t.motion) {
  case vpSimulatedTargetOptions::MOTION_S_PATH:
    return vpSimulatedTarget::sPath(p0, t.speed, t.amplitude, t.period, t.ramp);
  case vpSimulatedTargetOptions::MOTION_GATE:
    return vpSimulatedTarget::gate(p0, t.amplitude, t.speed, t.ramp, vpMath::rad(t.headingDeg));
  case vpSimulatedTargetOptions::MOTION_STATIONARY:
    break;
  }
  return vpSimulatedTarget::stationary(p0);
}

vpQuadrotorState vpQuadrotorScenario::startState() const
{
  const vpQuadrotorSimulationOptions &s = m_options.simulation;
  vpQuadrotorState x =
      vpQuadrotorState::atRest(s.startX, s.startY, s.startZ, vpMath::rad(s.startYawDeg), m_vehicle.gravity);
  x.v_W[0] = s.startVx;
  x.v_W[1] = s.startVy;
  x.v_W[2] = s.startVz;
  return x;
}

vpQuadrotorIbvsGains vpQuadrotorScenario::ibvsGains(const vpQuadrotorIbvsGains &gains) const
{
  vpQuadrotorIbvsGains g = gains;
  g.maxRate = m_options.simulation.rateXYMax;
  g.maxYawRate = m_options.simulation.rateZMax;
  g.maxThrust = m_options.simulation.thrustMax;
  g.useTargetVelocity = m_options.simulation.shareTargetVelocity;
  g.gravity = m_vehicle.gravity;
  return g;
}

std::vector<vpFlightRecord> vpQuadrotorScenario::run(vpQuadrotorController &controller) const
{
  return run(controller, vpMeasurementSource());
}

std::vector<vpFlightRecord> vpQuadrotorScenario::run(vpQuadrotorController &controller,
                                                     const vpMeasurementSource &source) const
{
  validate();
  vpQuadrotorSimulator sim(m_vehicle);
  sim.setState(startState());
  vpCameraSensorModel camera = makeCamera();
  const vpSimulatedTarget target = makeTarget();
  controller.reset();

  // Separate generator for the state sensor so that it does not perturb the camera's random sequence.
  const vpQuadrotorSimulationOptions &so = m_options.simulation;
  std::mt19937 rng(so.seed + 7919u);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double velNoise = so.velocityNoise, attNoise = vpMath::rad(so.attitudeNoiseDeg);
  const bool shareTargetVel = so.shareTargetVelocity;
  const double dt = so.dt;
  const int n = std::max(1, static_cast<int>(std::lround(so.duration / dt)));
  const double g = m_vehicle.gravity;

  const size_t latency = static_cast<size_t>(m_options.camera.latencySteps);
  std::deque<vpCameraMeasurement> sourceDelay;
  std::vector<vpFlightRecord> log;
  log.reserve(static_cast<size_t>(n));
  vpQuadrotorObservation obs;
  vpColVector hover(4, 0.0);
  hover[0] = g;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const vpQuadrotorState x = sim.getState();
    const vpHomogeneousMatrix wMb = x.wMb();
    const vpColVector pT = target.position(t), vT = target.velocity(t);
    const vpCameraMeasurement truth = camera.project(wMb, pT);
    // A measurement source (image in the loop) is delayed by latency_steps like the simulated camera's own
    // measurements, so that the controller's latency model holds whichever source measures.
    vpCameraMeasurement meas;
    if (source) {
      sourceDelay.push_back(source(wMb, pT, t));
      if (sourceDelay.size() > latency) {
        meas = sourceDelay.front();
        sourceDelay.pop_front();
      } // else: nothing has arrived yet (meas.valid is false)
    } else {
      meas = camera.measure(wMb, pT);
    }

    obs.time = t;
    obs.measurementValid = meas.valid;
    if (meas.valid) {
      obs.u = meas.u;
      obs.v = meas.v;
      obs.bearing = meas.bearing;
      obs.range = meas.range;
    }
    for (unsigned int i = 0; i < 3; ++i)
      obs.v_W[i] = x.v_W[i] + velNoise * normal(rng);
    if (attNoise > 0.0) {
      const vpThetaUVector tu(attNoise * normal(rng), attNoise * normal(rng), attNoise * normal(rng));
      obs.q_WB = vpQuaternionVector(vpRotationMatrix(tu) * x.wRb());
    } else {
      obs.q_WB = x.q_WB;
    }
    obs.targetVelocityKnown = shareTargetVel;
    obs.targetVelocity_W = shareTargetVel ? vT : vpColVector(3, 0.0);

    vpColVector u;
    bool ok = true, threw = false, fallback = false;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      u = controller.computeCommand(obs, t);
      ok = controller.lastSolveOk();
      fallback = controller.lastSolveUsedFallback();
    } catch (const vpException &) {
      u = hover;
      ok = false;
      threw = true;
    }
    const auto t1 = std::chrono::steady_clock::now();

    vpFlightRecord r;
    r.t = t;
    const vpColVector rpy = x.rollPitchYaw();
    for (unsigned int i = 0; i < 3; ++i) {
      r.p[i] = x.p_W[i];
      r.v[i] = x.v_W[i];
      r.rpy[i] = rpy[i];
      r.w[i] = x.w_B[i];
      r.target[i] = pT[i];
      r.targetVel[i] = vT[i];
    }
    r.q[0] = x.q_WB.x();
    r.q[1] = x.q_WB.y();
    r.q[2] = x.q_WB.z();
    r.q[3] = x.q_WB.w();
    r.thrust = x.thrust;
    r.trueInFront = truth.inFront;
    r.trueU = truth.u;
    r.trueV = truth.v;
    r.trueRange = truth.range;
    r.measValid = meas.valid;
    r.measU = meas.u;
    r.measV = meas.v;
    r.measRange = meas.range;
    bool finite = u.size() == 4;
    for (unsigned int i = 0; i < 4; ++i) {
      r.cmd[i] = (i < u.size()) ? u[i] : std::numeric_limits<double>::quiet_NaN();
      finite = finite && std::isfinite(r.cmd[i]);
    }
    r.solveMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
    r.solveOk = ok && finite;
    r.controllerThrew = threw;
    r.solverFallback = fallback;
    log.push_back(r);

    sim.step(finite ? u : hover, dt);
  }
  return log;
}

vpFlightMetrics vpQuadrotorScenario::metrics(const std::vector<vpFlightRecord> &log) const
{
  // The desired feature is on the optical axis: the principal point.
  const vpCameraParameters cam = cameraParameters();
  const vpCameraSensorModelOptions &c = m_options.camera;
  const vpQuadrotorSimulationOptions &s = m_options.simulation;
  vpFlightMetrics m = vpFlightMetrics::compute(log, s.rStar, c.imageWidth, c.imageHeight, c.boundWidth, c.boundHeight,
                                               cam.get_u0(), cam.get_v0());
  if (s.hasRoom())
    m.roomViolations = vpFlightMetrics::countRoomViolations(log, vpColVector({*s.roomXMin, *s.roomYMin, *s.roomZMin}),
                                                            vpColVector({*s.roomXMax, *s.roomYMax, *s.roomZMax}));
  return m;
}
