// vpTargetMotionEstimator on simulated flights: the scenario targets of visp_quadrotor seen by vpCameraSensorModel
// (RMS errors against the truth, latency), a target at rest under heavy noise, manoeuvres (Singer IMM against its
// single models), the range bias under large range noise, the rest model on a stop-and-go target, and the default
// configuration's consistency on a gate and on a target at rest.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <visp3/core/vpException.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/quadrotor/vpCameraSensorModel.h>

#include "targetMotionTestSupport.h"

TEST(TargetMotionEstimator, AccuracyOnTheScenarioTargets)
{
  // Vehicle following 3 m behind, 1 px / 3 % noise, 20 s, errors after the first second.
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  vpColVector p0(3, 0.0);
  p0[2] = 1.0;
  const struct
  {
    const char *name;
    vpSimulatedTarget target;
  } targets[] = {{"stationary", vpSimulatedTarget::stationary(p0)},
                 {"constant velocity", vpSimulatedTarget::sPath(p0, 2.0, 0.0, 4.0, 0.0)},
                 {"sPath", vpSimulatedTarget::sPath(p0, 3.6, 3.0, 4.0, 1.0)},
                 {"gate", vpSimulatedTarget::gate(p0, 1.5, 2.0)}};
  unsigned int seed = 5;
  for (const auto &tg : targets) {
    const FlightResult r = fly(cfg, tg.target, 20.0, 0, false, seed++);
    std::printf("[accuracy %s] RMS position %.3f m (raw measurement %.3f m, filter std %.3f m), RMS velocity %.3f "
                "m/s (filter std %.3f m/s, target RMS speed %.2f m/s), gated %d, %d steps\n",
                tg.name, r.rmsPosition, r.rmsRaw, r.meanStdPosition, r.rmsVelocity, r.meanStdVelocity, r.rmsSpeed,
                r.rejected, r.used);
    // Bounds: filtering must beat the raw converted measurement; and the actual error must stay within twice the
    // filter's own std (equal for a matched model; the factor 2 covers the deterministic manoeuvres: the S path's
    // lateral acceleration peaks at 7.4 m/s^2, 2.5 sigma_a).
    EXPECT_LT(r.rmsPosition, r.rmsRaw) << tg.name;
    EXPECT_LT(r.rmsPosition, 2.0 * r.meanStdPosition) << tg.name;
    EXPECT_LT(r.rmsVelocity, 2.0 * r.meanStdVelocity) << tg.name;
  }
}

TEST(TargetMotionEstimator, IgnoringLatencyIsWorseOnAMovingTarget)
{
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  vpColVector p0(3, 0.0);
  p0[2] = 1.0;
  for (const vpSimulatedTarget &target :
       {vpSimulatedTarget::sPath(p0, 3.6, 3.0, 4.0, 1.0), vpSimulatedTarget::gate(p0, 1.5, 2.0)}) {
    const FlightResult withLatency = fly(cfg, target, 20.0, 3, false, 9u);
    const FlightResult ignored = fly(cfg, target, 20.0, 3, true, 9u);
    std::printf("[latency 3 steps, %s] RMS position %.3f m fused at their time vs %.3f m fused as current; RMS "
                "velocity %.3f vs %.3f m/s\n",
                target.getMotion() == vpSimulatedTarget::S_PATH ? "sPath" : "gate", withLatency.rmsPosition,
                ignored.rmsPosition, withLatency.rmsVelocity, ignored.rmsVelocity);
    // Measured: 0.198 vs 0.657 m (S path, 0.30x), 0.160 vs 0.318 m (gate, 0.50x); 0.7x keeps a margin on both.
    EXPECT_LT(withLatency.rmsPosition, 0.7 * ignored.rmsPosition);
  }
}

namespace {
//! The three filters compared: the single Singer filter with sigma_a = 0.3 and with 6 m/s^2, and the IMM of both.
struct Filters
{
  vpTargetMotionEstimatorConfig quiet, manoeuvring, imm;
  Filters(double pixelNoise, double rangeNoise)
  {
    imm = singerImmConfig();
    imm.pixelNoise = pixelNoise;
    imm.rangeNoise = rangeNoise;
    quiet = manoeuvring = imm;
    quiet.interactingModels = manoeuvring.interactingModels = false;
    quiet.sigmaAcceleration = imm.sigmaAccelerationQuiet;
  }
};

struct RestResult
{
  double rmsPosition = 0.0, rmsVelocity = 0.0, rmsAcceleration = 0.0, meanManoeuvre = 0.0, fractionManoeuvre = 0.0;
};

/*!
  Target at rest, vehicle approaching it from 20 m to 2 m in \p duration (r(t) = 11 + 9 cos(pi t / T), along x, with
  a small lateral and vertical offset), yawing towards it with +-0.1 rad of pitch and roll; its position integrates
  its velocity with the trapezoid (the filter's input model). Measurements as vpCameraSensorModel with the given noise
  every step. Errors of the target velocity and acceleration (truth 0) after the first second, over \p M runs.
*/
RestResult restApproach(const vpTargetMotionEstimatorConfig &cfg, double sigmaPx, double sigmaR, int M, double duration,
                        unsigned int seed)
{
  RestResult res;
  std::mt19937_64 rng(seed);
  const int K = static_cast<int>(std::lround(duration / cfg.dt));
  const Vec3 pT(0.0, 0.0, 1.0);
  auto pVof = [duration](double t) {
    return Vec3(-(11.0 + 9.0 * std::cos(M_PI * t / duration)), 0.5 * std::sin(0.3 * t), 0.8);
  };
  auto vVof = [duration](double t) {
    return Vec3(9.0 * M_PI / duration * std::sin(M_PI * t / duration), 0.15 * std::cos(0.3 * t), 0.0);
  };
  double sp = 0, sv = 0, sa = 0, mu = 0, above = 0;
  int n = 0;
  for (int m = 0; m < M; ++m) {
    vpTargetMotionEstimator est(cfg);
    Vec3 pV = pVof(0.0);
    for (int k = 0; k < K; ++k) {
      const double t = k * cfg.dt;
      if (k > 0)
        pV += 0.5 * cfg.dt * (vVof(t - cfg.dt) + vVof(t));
      const Vec3 pRel = pT - pV;
      const Attitude att = attitude(std::atan2(pRel[1], pRel[0]), 0.1 * std::sin(1.1 * t + m), 0.1 * std::sin(0.7 * t));
      est.propagate(col(vVof(t)), att.q);
      const Measurement z = measure(cfg, pRel, att.R, sigmaPx, sigmaR, rng);
      if (z.valid)
        est.update(z.n, z.r);
      if (t >= 1.0) {
        sp += (eig(est.getRelativePosition()) - pRel).squaredNorm();
        sv += eig(est.getTargetVelocity()).squaredNorm();
        sa += eig(est.getTargetAcceleration()).squaredNorm();
        mu += est.getManoeuvreProbability();
        above += est.getManoeuvreProbability() > 0.5;
        ++n;
      }
    }
  }
  res.rmsPosition = std::sqrt(sp / n);
  res.rmsVelocity = std::sqrt(sv / n);
  res.rmsAcceleration = std::sqrt(sa / n);
  res.meanManoeuvre = mu / n;
  res.fractionManoeuvre = above / n;
  return res;
}
} // namespace

TEST(TargetMotionEstimator, ImmKeepsATargetAtRestQuietUnderHeavyNoise)
{
  // Worst noise: 1.7 px, 8.8 % of the range, the vehicle approaching from 20 m to 2 m over 15 s; 8 runs.
  const Filters f(1.7, 0.088);
  const RestResult q = restApproach(f.quiet, 1.7, 0.088, 8, 15.0, 31u);
  const RestResult m = restApproach(f.manoeuvring, 1.7, 0.088, 8, 15.0, 31u);
  const RestResult i = restApproach(f.imm, 1.7, 0.088, 8, 15.0, 31u);
  std::printf("[IMM at rest, 1.7 px / 8.8 %%, 20 -> 2 m] RMS position / velocity / acceleration: single 0.3 %.3f m "
              "%.3f m/s %.3f m/s^2 | single 6 %.3f m %.3f m/s %.3f m/s^2 | IMM %.3f m %.3f m/s %.3f m/s^2; manoeuvre "
              "probability mean %.3f, > 0.5 at %.1f %% of the steps\n",
              q.rmsPosition, q.rmsVelocity, q.rmsAcceleration, m.rmsPosition, m.rmsVelocity, m.rmsAcceleration,
              i.rmsPosition, i.rmsVelocity, i.rmsAcceleration, i.meanManoeuvre, 100.0 * i.fractionManoeuvre);
  // Measured: IMM / single sigma_a = 6: velocity 0.57 / 1.41 m/s (0.40x), acceleration 0.51 / 2.43 m/s^2 (0.21x),
  // position 0.39 / 0.51 m; manoeuvre probability mean 0.105 (bound 0.2: a quiet target mostly believed quiet), above
  // 0.5 at 0.4 % of the steps (bound 10 %).
  EXPECT_LT(i.rmsVelocity, 0.5 * m.rmsVelocity);
  EXPECT_LT(i.rmsAcceleration, 0.5 * m.rmsAcceleration);
  EXPECT_LT(i.rmsPosition, m.rmsPosition);
  EXPECT_LT(i.meanManoeuvre, 0.2);
  EXPECT_LT(i.fractionManoeuvre, 0.1);
}

TEST(TargetMotionEstimator, ImmFollowsTheManoeuvresLikeTheManoeuvringModel)
{
  // Vehicle following 3 m behind (as AccuracyOnTheScenarioTargets), 20 s, errors after the first second. S path:
  // lateral acceleration up to 7.4 m/s^2; gate: 1 m amplitude, 2 m/s peak speed, reversing at 4 m/s^2.
  vpColVector p0(3, 0.0);
  p0[2] = 1.0;
  const struct
  {
    const char *name;
    vpSimulatedTarget target;
  } targets[] = {{"sPath", vpSimulatedTarget::sPath(p0, 3.6, 3.0, 4.0, 1.0)},
                 {"gate", vpSimulatedTarget::gate(p0, 1.0, 2.0)}};
  const struct
  {
    const char *name;
    double camPx, camR, filterPx, filterR;
  } noises[] = {{"noise-free (filter floors 0.5 px / 0.5 %)", 0.0, 0.0, 0.5, 0.005},
                {"1 px / 3 %", 1.0, 0.03, 1.0, 0.03}};
  for (const auto &nz : noises) {
    const Filters f(nz.filterPx, nz.filterR);
    for (const auto &tg : targets) {
      const FlightResult q = fly(f.quiet, tg.target, 20.0, 0, false, 41u, nz.camPx, nz.camR);
      const FlightResult m = fly(f.manoeuvring, tg.target, 20.0, 0, false, 41u, nz.camPx, nz.camR);
      const FlightResult i = fly(f.imm, tg.target, 20.0, 0, false, 41u, nz.camPx, nz.camR);
      std::printf("[IMM %s, %s] RMS position / velocity: single 0.3 %.3f m %.3f m/s (gated %d) | single 6 %.3f m "
                  "%.3f m/s (gated %d) | IMM %.3f m %.3f m/s (gated %d); manoeuvre probability %.2f where |a_T| > 2 "
                  "m/s^2, %.2f where < 0.5\n",
                  tg.name, nz.name, q.rmsPosition, q.rmsVelocity, q.rejected, m.rmsPosition, m.rmsVelocity, m.rejected,
                  i.rmsPosition, i.rmsVelocity, i.rejected, i.muManoeuvring, i.muQuiet);
      // Measured (see doc/target_estimation.md): with 1 px / 3 % the IMM is within 1.45x of the single sigma_a = 6
      // filter (better on the S path); noise-free, its velocity error is 1.7x (S path) to 4.3x (gate) that of the
      // sigma_a = 6 filter, whose errors there are tiny, because measurements better than the assumed floors cannot
      // tell the quiet model wrong. Always better than the single sigma_a = 0.3 filter.
      EXPECT_LT(i.rmsVelocity, q.rmsVelocity) << tg.name << " " << nz.name;
      EXPECT_LT(i.rmsPosition, q.rmsPosition) << tg.name << " " << nz.name;
      if (nz.camPx > 0.0) {
        EXPECT_LT(i.rmsPosition, 1.5 * m.rmsPosition) << tg.name << " " << nz.name;
        EXPECT_LT(i.rmsVelocity, 1.45 * m.rmsVelocity) << tg.name << " " << nz.name;
        EXPECT_LT(i.rmsVelocity, 0.6 * q.rmsVelocity) << tg.name << " " << nz.name;
      }
      // The manoeuvre is noticed where |a_T| > 2 m/s^2: measured probability 0.21 to 0.54 there, against 0.105 on a
      // quiet target (ImmKeepsATargetAtRestQuietUnderHeavyNoise). The smallest, 0.21, leaves a margin of only 0.01
      // over 0.2: the runs are seeded, so the value is reproducible, not a noise margin.
      EXPECT_GT(i.muManoeuvring, 0.2) << tg.name << " " << nz.name;
    }
  }
}

namespace {
/*!
  Mean and RMS of the estimated minus the true range over \p M runs of \p K steps (after the first 2 s): a target
  \p r0 ahead on the optical axis, the vehicle level and both moving with \p speed along x (the relative position
  constant), bearing and range measured every step as vpCameraSensorModel.
*/
std::pair<double, double> rangeBias(const vpTargetMotionEstimatorConfig &cfg, double r0, double speed, double sigmaR,
                                    int M, int K, unsigned int seed)
{
  std::mt19937_64 rng(seed);
  const Attitude att = attitude(0.0, 0.0, 0.0);
  const Vec3 pRel = eig(att.R) * (eig(cfg.R_BC) * Vec3(0, 0, r0) + eig(cfg.p_BC));
  double s = 0, s2 = 0;
  int n = 0;
  for (int m = 0; m < M; ++m) {
    vpTargetMotionEstimator est(cfg);
    for (int k = 0; k < K; ++k) {
      est.propagate(col(Vec3(speed, 0, 0)), att.q);
      const Measurement z = measure(cfg, pRel, att.R, 0.5, sigmaR, rng);
      est.update(z.n, z.r);
      if (k * cfg.dt >= 2.0) {
        const Vec3 pC = eig(cfg.R_BC).transpose() * (eig(est.getRelativePosition()) - eig(cfg.p_BC));
        const double e = pC.norm() - r0;
        s += e;
        s2 += e * e;
        ++n;
      }
    }
  }
  return {s / n, std::sqrt(s2 / n)};
}
} // namespace

TEST(TargetMotionEstimator, RangeEstimateIsUnbiasedUnderLargeRangeNoise)
{
  // 10 % range noise (the Monte-Carlo's worst), 3 m, target and vehicle at rest or both moving at 3.6 m/s.
  for (auto model : {vpTargetMotionEstimatorConfig::MOTION_SINGER_ACCELERATION,
                     vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_JERK}) {
    for (double speed : {0.0, 3.6}) {
      vpTargetMotionEstimatorConfig cfg = singerImmConfig();
      cfg.motionModel = model;
      cfg.sigmaAccelerationQuiet = 2.0;
      cfg.pixelNoise = 0.5;
      cfg.rangeNoise = 0.1;
      const std::pair<double, double> b = rangeBias(cfg, 3.0, speed, 0.1, 20, 200, 5u);
      std::printf("[range bias, 10 %% noise, r = 3 m, model %d, speed %.1f] mean %+.3f m, RMS %.3f m\n",
                  static_cast<int>(model), speed, b.first, b.second);
      EXPECT_LT(std::abs(b.first), 0.05); // measured |bias| 0.010-0.011 m; 0.05 m is 1.7 % of the 3 m range
    }
  }
}

namespace {
//! The flight adapter's motion models (quiet acceleration model of 2 m/s^2 and the harmonic bank), with or without
//! the rest model.
vpTargetMotionEstimatorConfig flightModels(double pixelNoise, double rangeNoise, bool rest)
{
  vpTargetMotionEstimatorConfig c = singerImmConfig();
  c.pixelNoise = pixelNoise;
  c.rangeNoise = rangeNoise;
  c.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
  c.sigmaAccelerationQuiet = 2.0;
  c.restModel = rest;
  c.restEntryRate = 1e-4;
  return c;
}

/*!
  A target that moves, stops and moves again along y at 2 m/s: rest at t = 0, a 1 s half-cosine ramp up, cruise, a
  1 s ramp down ending at \p tStop, at rest until \p tGo, ramp up again and cruise to the end.
*/
struct StopAndGoTarget
{
  double tStop = 6.0, tGo = 14.0, speed = 2.0;
  // Distance covered by a half-cosine ramp from 0 to 1 over 1 s, after tau in [0, 1] of it (times the speed).
  static double rampUp(double tau) { return 0.5 * (tau - std::sin(M_PI * tau) / M_PI); }
  double distance(double t) const
  {
    const double stopStart = tStop - 1.0;
    double d = 0.0;
    d += rampUp(std::min(std::max(t, 0.0), 1.0));
    d += std::max(0.0, std::min(t, stopStart) - 1.0);
    if (t > stopStart) {
      const double tau = std::min(t - stopStart, 1.0);
      d += tau - rampUp(tau);
    }
    if (t > tGo) {
      d += rampUp(std::min(t - tGo, 1.0));
      d += std::max(0.0, t - tGo - 1.0);
    }
    return speed * d;
  }
  double velocity(double t) const
  {
    auto ramp = [](double tau) { return 0.5 * (1.0 - std::cos(M_PI * std::min(std::max(tau, 0.0), 1.0))); };
    if (t < tStop - 1.0)
      return speed * ramp(t);
    if (t < tGo)
      return speed * (1.0 - ramp(t - (tStop - 1.0)));
    return speed * ramp(t - tGo);
  }
};

struct StopAndGoResult
{
  double restWhileMoving = 0.0; //!< mean rest probability over the cruise before the stop
  double secondsToRest = 0.0;   //!< from tStop until the rest probability first exceeds 0.5
  double rmsAtRest = 0.0;       //!< position RMS from tStop + 2 s to tGo
  double secondsToMove = 0.0;   //!< from tGo until the rest probability first drops below 0.5
  double rmsAfterStart = 0.0;   //!< position RMS over the 3 s after tGo
};

/*!
  The vehicle hovers 3 m from the target's line (x) at its height, yawing towards it; measurements every step from
  vpCameraSensorModel (752 x 480); \p M runs, the results averaged.
*/
StopAndGoResult stopAndGo(const vpTargetMotionEstimatorConfig &cfg, double sigmaPx, double sigmaR, int M)
{
  const StopAndGoTarget target;
  StopAndGoResult res;
  const int K = static_cast<int>(std::lround(20.0 / cfg.dt));
  for (int m = 0; m < M; ++m) {
    vpCameraSensorModel camera(cfg.cam, 752, 480, cfg.p_BC, 0.0);
    camera.setPixelNoise(sigmaPx);
    camera.setRangeNoise(sigmaR);
    camera.setSeed(100u + static_cast<unsigned int>(m));
    vpTargetMotionEstimator est(cfg);
    const Vec3 pV(-3.0, 0.0, 1.0);
    double sMoving = 0, sRest = 0, sStart = 0, toRest = -1, toMove = -1;
    int nMoving = 0, nRest = 0, nStart = 0;
    for (int k = 0; k < K; ++k) {
      const double t = k * cfg.dt;
      const Vec3 pT(0.0, target.distance(t), 1.0);
      const Vec3 pRel = pT - pV;
      const Attitude att = attitude(std::atan2(pRel[1], pRel[0]), 0.0, 0.0);
      est.propagate(col(Vec3::Zero()), att.q);
      const vpHomogeneousMatrix wMb(vpTranslationVector(pV[0], pV[1], pV[2]), att.R);
      const vpCameraMeasurement z = camera.measure(wMb, col(pT));
      if (z.valid)
        est.update(z.bearing, z.range);
      const double rest = est.getRestProbability();
      const double e2 = (eig(est.getRelativePosition()) - pRel).squaredNorm();
      if (t >= 2.0 && t < target.tStop - 1.0) {
        sMoving += rest;
        ++nMoving;
      }
      if (t >= target.tStop && toRest < 0 && rest > 0.5)
        toRest = t - target.tStop;
      if (t >= target.tStop + 2.0 && t < target.tGo) {
        sRest += e2;
        ++nRest;
      }
      if (t >= target.tGo && toMove < 0 && rest < 0.5)
        toMove = t - target.tGo;
      if (t >= target.tGo && t < target.tGo + 3.0) {
        sStart += e2;
        ++nStart;
      }
    }
    res.restWhileMoving += sMoving / nMoving / M;
    res.secondsToRest += (toRest < 0 ? 1e3 : toRest) / M;
    res.rmsAtRest += std::sqrt(sRest / nRest) / M;
    res.secondsToMove += (toMove < 0 ? 1e3 : toMove) / M;
    res.rmsAfterStart += std::sqrt(sStart / nStart) / M;
  }
  return res;
}
} // namespace

TEST(TargetMotionEstimator, RestModelAveragesTheNoiseOfATargetAtRest)
{
  // Worst noise: 1.7 px, 8.8 % of the range, the vehicle approaching from 20 m to 2 m over 15 s; 8 runs.
  const RestResult without = restApproach(flightModels(1.7, 0.088, false), 1.7, 0.088, 8, 15.0, 31u);
  const RestResult with = restApproach(flightModels(1.7, 0.088, true), 1.7, 0.088, 8, 15.0, 31u);
  std::printf("[rest model, target at rest, 1.7 px / 8.8 %%, 20 -> 2 m] RMS position / velocity / acceleration: "
              "without %.3f m %.3f m/s %.3f m/s^2 | with %.3f m %.3f m/s %.3f m/s^2; manoeuvre probability %.3f -> "
              "%.3f\n",
              without.rmsPosition, without.rmsVelocity, without.rmsAcceleration, with.rmsPosition, with.rmsVelocity,
              with.rmsAcceleration, without.meanManoeuvre, with.meanManoeuvre);
  // Measured: 0.426 -> 0.166 m, 0.804 -> 0.180 m/s, manoeuvre probability 0.82 -> 0.11 (without it, the harmonic
  // models explain the range noise as a slow oscillation; the rest model starts at probability 0 and is earned).
  EXPECT_LT(with.rmsPosition, 0.5 * without.rmsPosition);
  EXPECT_LT(with.rmsVelocity, 0.35 * without.rmsVelocity);
  EXPECT_LT(with.meanManoeuvre, 0.3);
}

TEST(TargetMotionEstimator, RestModelSeesAStopAndLetsGoAtTheStart)
{
  for (const double sigmaR : {0.03, 0.088}) {
    const StopAndGoResult without = stopAndGo(flightModels(1.0, sigmaR, false), 1.0, sigmaR, 8);
    const StopAndGoResult with = stopAndGo(flightModels(1.0, sigmaR, true), 1.0, sigmaR, 8);
    std::printf("[rest model, stop and go at 2 m/s, 1 px / %.1f %%] rest probability while moving %.3f; seconds to "
                "rest %.2f, to move %.2f; RMS position at rest %.3f -> %.3f m, 3 s after the start %.3f -> %.3f m\n",
                100 * sigmaR, with.restWhileMoving, with.secondsToRest, with.secondsToMove, without.rmsAtRest,
                with.rmsAtRest, without.rmsAfterStart, with.rmsAfterStart);
    // Measured (3 % / 8.8 %): 0.74 / 0.81 s to rest, 0.53 / 0.52 s to move (the start ramps up over 1 s), at rest
    // 3.3x / 3.0x more precise, the 3 s after the start 1.12x / 1.14x less (the price of the rest hypothesis).
    EXPECT_LT(with.restWhileMoving, 0.01) << sigmaR; // measured 3e-6
    EXPECT_LT(with.secondsToRest, 1.5) << sigmaR;
    EXPECT_LT(with.secondsToMove, 1.0) << sigmaR;
    EXPECT_LT(with.rmsAtRest, 0.5 * without.rmsAtRest) << sigmaR;
    EXPECT_LT(with.rmsAfterStart, 1.3 * without.rmsAfterStart) << sigmaR;
  }
}

// The gate is the union of the models' gates: a target at rest for 5 s (the rest model holds the track, confident),
// then charging the hovering vehicle at 6 m/s^2 from 3 m, measured with a 0.5 % range noise (the flight
// controller's floor for exact ranges). The combined estimate, still at rest, rejects the first measurements of the
// charge (NIS far above the gate); the manoeuvring models explain them, so they are kept and the estimate follows
// the truth. Gated on the combined estimate alone, five in a row were rejected (steps 4-8 of the charge, NIS up to
// 126) and the position error grew to 0.45 m before the track restarted.
TEST(TargetMotionEstimator, GateKeepsWhatAManoeuvringModelExplains)
{
  vpTargetMotionEstimatorConfig cfg;
  cfg.pixelNoise = 1.0;
  cfg.rangeNoise = 0.005;
  vpTargetMotionEstimator e(cfg);
  std::mt19937_64 rng(5);
  const Attitude level = attitude(0.0, 0.0, 0.0);
  const vpColVector hover(3, 0.0);
  const int atRest = 100, charge = 17; // steps of 0.05 s: 5 s at rest, 0.8 s of the charge (3 m -> 1.08 m)
  double maxError = 0.0, maxCombinedNis = 0.0;
  for (int k = 0; k < atRest + charge; ++k) {
    const double t = std::max(0, k - atRest) * cfg.dt;
    const Vec3 pRel(3.0 - 3.0 * t * t, 0.1, -0.05); // 6 m/s^2 towards the vehicle
    e.propagate(hover, level.q);
    const Measurement z = measure(cfg, pRel, level.R, cfg.pixelNoise, cfg.rangeNoise, rng);
    ASSERT_TRUE(z.valid);
    const vpTargetMotionEstimator::vpUpdateStatus status = e.update(z.n, z.r);
    if (k < atRest)
      continue;
    EXPECT_EQ(status, vpTargetMotionEstimator::UPDATE_ACCEPTED) << "step " << k - atRest << " of the charge";
    maxCombinedNis = std::max(maxCombinedNis, e.getLastNIS());
    maxError = std::max(maxError, (eig(e.getRelativePosition()) - pRel).norm());
  }
  std::printf("[gate, rest then a 6 m/s^2 charge] largest NIS of the combined estimate %.1f (gate %.2f), largest "
              "position error %.3f m, outliers %u\n",
              maxCombinedNis, cfg.gateThreshold, maxError, e.getOutlierCount());
  EXPECT_GT(maxCombinedNis, cfg.gateThreshold); // the combined estimate alone would have rejected it
  EXPECT_EQ(e.getOutlierCount(), 0u);
  EXPECT_LT(maxError, 0.15); // the charge moves the target by 0.12 m in its first 0.2 s and 1.9 m in 0.8 s
}
