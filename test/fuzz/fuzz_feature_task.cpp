/*
 * libFuzzer target: arbitrary bytes -> feature / state / configuration -> the public API of vpSphereSO3,
 * vpFeatureSphereSO3 (also inside a classical vpServo task) and vpServoNMPC.
 *
 * Contract checked on every call: either a vpException-derived exception, or finite output (unit bearings, finite
 * errors and interaction matrices, finite velocity twists, NMPC commands finite and within the configured limits).
 * Any other exception, a NaN output, or a sanitizer report is a finding. The input is read as a sequence of
 * operations; numbers are either raw IEEE-754 bit patterns (NaN, inf, denormals, 1e308) or "plausible" values, so
 * that the fuzzer reaches both the rejection paths and the deep numerical paths.
 *
 * Build with clang (see test/fuzz/CMakeLists.txt, option VISPNMPC_BUILD_FUZZERS), or with any compiler as the
 * replay driver fuzz_feature_task_replay (fuzz_replay_main.cpp).
 */
#include <visp3/common_app/vpNewFile.h>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpPoint.h>
#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/sphere/vpSphereSO3.h>
#include <visp3/vs/vpServo.h>

#if __has_include(<glog/logging.h>)
#include <glog/logging.h> // only to silence Ceres' error log lines (one per rejected solve): they cost throughput
#define FUZZ_HAVE_GLOG 1
#endif

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>

namespace {
const bool g_trace = std::getenv("FUZZ_TRACE") != nullptr; // print the NMPC inputs (debugging a finding)
const char *g_op = "setup";                                // operation being checked, for the report
const uint8_t *g_input = nullptr;
size_t g_inputSize = 0;

[[noreturn]] void finding(const char *what, int line)
{
  std::fprintf(stderr, "FUZZ FINDING (line %d) in operation '%s': %s\n", line, g_op, what);
  // libFuzzer saves the input itself (crash-*); the replay driver relies on this copy, a new file of its own name.
  try {
    const std::string path = vpWriteNewUniqueFile(".", "fuzz-finding", "bin", g_input, g_inputSize);
    std::fprintf(stderr, "input written to %s (%zu bytes)\n", path.c_str(), g_inputSize);
  } catch (const vpException &e) {
    std::fprintf(stderr, "input not written: %s\n", e.getStringMessage().c_str());
  }
  std::abort();
}
#define FUZZ_CHECK(cond)                                                                                               \
  do {                                                                                                                 \
    if (!(cond))                                                                                                       \
      finding(#cond, __LINE__);                                                                                        \
  } while (0)

// Consumes the fuzz input; past the end it returns zeros (so every input is a complete program).
class Bytes
{
public:
  Bytes(const uint8_t *d, size_t n) : m_d(d), m_n(n) {}
  bool empty() const { return m_i >= m_n; }
  uint8_t byte() { return m_i < m_n ? m_d[m_i++] : 0; }
  uint64_t u64()
  {
    uint64_t v = 0;
    for (int k = 0; k < 8; ++k)
      v = (v << 8) | byte();
    return v;
  }
  // 1 selector byte: raw bits (1/8), a special value (1/8), or a plausible value in about [-20, 20].
  double num()
  {
    const uint8_t sel = byte();
    if (sel < 32) {
      const uint64_t bits = u64();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
    if (sel < 64) {
      static const double special[] = {0.0,    -0.0,   1.0,      -1.0,  NAN,    INFINITY, -INFINITY, 1e308,
                                       -1e308, 1e-308, 4.9e-324, 1e150, 1e-150, 0.05,     9.81,      376.0};
      return special[sel % 16];
    }
    const int16_t raw = static_cast<int16_t>((byte() << 8) | byte());
    return raw / 1600.0;
  }
  vpColVector vec(unsigned n)
  {
    vpColVector v(n);
    for (unsigned i = 0; i < n; ++i)
      v[i] = num();
    return v;
  }

private:
  const uint8_t *m_d;
  size_t m_n;
  size_t m_i = 0;
};

bool finite(const vpColVector &v)
{
  for (unsigned i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      return false;
  return true;
}

bool finite(const vpMatrix &M)
{
  for (unsigned i = 0; i < M.getRows(); ++i)
    for (unsigned j = 0; j < M.getCols(); ++j)
      if (!std::isfinite(M[i][j]))
        return false;
  return true;
}

void checkSphere(const vpSphereSO3 &q)
{
  const vpColVector n = q.bearing();
  FUZZ_CHECK(finite(n));
  FUZZ_CHECK(std::abs(n.frobeniusNorm() - 1.0) < 1e-6);
  FUZZ_CHECK(finite(q.tangentBasis()));
  FUZZ_CHECK(finite(q.bearingJacobian()));
}

void checkFeature(vpFeatureSphereSO3 &s)
{
  if (g_trace)
    std::fprintf(stderr, "feature: n = (%g %g %g) r = %g\n", s.getBearing()[0], s.getBearing()[1], s.getBearing()[2],
                 s.getRange());
  checkSphere(s.getSphereElement());
  FUZZ_CHECK(std::isfinite(s.getRange()) && s.getRange() > 0);
  FUZZ_CHECK(finite(s.get_s()));
  FUZZ_CHECK(finite(s.interaction()));
}

vpQuaternionVector quaternion(Bytes &b)
{
  // Mostly unit quaternions (what a caller should pass), sometimes raw.
  if (b.byte() < 200) {
    const double x = b.num(), y = b.num(), z = b.num(), w = b.num();
    const double n = std::sqrt(x * x + y * y + z * z + w * w);
    if (std::isfinite(n) && n > 1e-6)
      return vpQuaternionVector(x / n, y / n, z / n, w / n);
    return vpQuaternionVector(x, y, z, w);
  }
  return vpQuaternionVector(b.num(), b.num(), b.num(), b.num());
}

vpServoNMPCConfig baseConfig()
{
  vpServoNMPCConfig cfg;
  cfg.horizon = 6; // keep executions fast; setHorizon() may change it within an input
  cfg.maxIterations = 4;
  return cfg;
}

// \e plausible: the inputs of the call were of physical magnitude (|v_W| < 1e6 m/s, 1e-6 < r < 1e6 m).
void checkCommand(const vpColVector &u, const vpServoNMPC &task, bool plausible)
{
  const vpServoNMPCConfig &c = task.getConfig();
  FUZZ_CHECK(u.size() == 4);
  FUZZ_CHECK(finite(u));
  FUZZ_CHECK(u[0] >= c.thrustMin - 1e-9 && u[0] <= c.thrustMax + 1e-9);
  FUZZ_CHECK(std::abs(u[1]) <= c.rateXYMax + 1e-9 && std::abs(u[2]) <= c.rateXYMax + 1e-9);
  FUZZ_CHECK(std::abs(u[3]) <= c.rateZMax + 1e-9);
  FUZZ_CHECK(finite(task.getPredictedInputs()));
#ifndef VISPNMPC_FUZZ_REPORT_KNOWN_BUGS
  // Known bug (reported to visp_nmpc, reproducer corpus/known_nmpc_huge_velocity): an accepted but absurd input such
  // as v_W = (14, 8, -1.6e184), or a range r = 1.25e-149, gives a finite command but a non-finite predicted trajectory
  // (tests BadInputWalk.DISABLED_NMPCPredictionFiniteFor*).
  if (!plausible)
    return;
#endif
  (void)plausible;
  if (g_trace && !finite(task.getPredictedStates()))
    std::cerr << "status " << task.getLastSolveStatus() << " predicted states:\n" << task.getPredictedStates() << "\n";
  FUZZ_CHECK(finite(task.getPredictedStates()));
  FUZZ_CHECK(finite(task.getPredictedRelativePositions()));
}

bool plausible(const vpColVector &v, double r = 1.0)
{
  return v.size() == 3 && finite(v) && v.frobeniusNorm() < 1e6 && std::isfinite(r) && r < 1e6 && r > 1e-6;
}

void nmpcSetter(Bytes &b, vpServoNMPC &task)
{
  switch (b.byte() % 12) {
  case 0: {
    vpRotationMatrix R; // identity unless the fuzzer writes elements
    if (b.byte() & 1) {
      const unsigned k = b.byte() % 9;
      R[k / 3][k % 3] = b.num();
    }
    task.setCameraExtrinsics(b.vec(3), R);
    break;
  }
  case 1: {
    vpCameraParameters cam;
    cam.initPersProjWithoutDistortion(b.num(), b.num(), b.num(), b.num());
    task.setCameraParameters(cam);
    break;
  }
  case 2:
    task.setImageBound(b.num(), b.num(), b.num(), b.num());
    break;
  case 3:
    task.setHorizon(b.byte() % 9, b.num()); // N in [0, 8]
    break;
  case 4:
    task.setLimits(b.num(), b.num(), b.num(), b.num());
    break;
  case 5:
    task.setWeights(b.vec(3), b.vec(3), b.num(), b.num(), b.num(), b.vec(3));
    break;
  case 6:
    task.setPenaltyWeights(b.num(), b.num(), b.num());
    break;
  case 7:
    task.setConstraint(static_cast<vpServoNMPCConfig::vpConstraintType>(b.byte() % 3), b.num());
    break;
  case 8:
    task.setVisibility(static_cast<vpServoNMPCConfig::vpVisibilityType>(b.byte() % 3));
    break;
  case 9:
    task.setDesiredRelativePosition(b.vec(3));
    break;
  case 10: {
    const unsigned rows = task.getConfig().horizon + (b.byte() % 3) - 1;
    vpMatrix P(rows, 3);
    for (unsigned i = 0; i < rows; ++i)
      for (unsigned j = 0; j < 3; ++j)
        P[i][j] = b.num();
    task.setDesiredRelativePositionHorizon(P);
    break;
  }
  default:
    if (b.byte() & 1)
      task.setTargetVelocity(b.vec(3));
    else
      task.resetTargetVelocity();
  }
}

vpServoNMPC &sharedTask()
{
  // One task for the whole fuzzing session (building one per input would dominate the run time); it is reset to the
  // base configuration at the start of every input so that an input's outcome does not depend on its predecessors.
#ifdef FUZZ_HAVE_GLOG
  static const bool quiet = [] {
    FLAGS_minloglevel = 3; // FATAL only
    return true;
  }();
  (void)quiet;
#endif
  static vpServoNMPC task(baseConfig());
  return task;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  g_input = data;
  g_inputSize = size;
  Bytes b(data, size);
  vpServoNMPC &task = sharedTask();
  task.setConfig(baseConfig());
  task.reset();
  task.resetTargetVelocity();
  task.setDesiredRelativePosition(vpColVector({2.1, 0.0, 0.0}));

  vpSphereSO3 q1, q2;
  vpFeatureSphereSO3 s, sStar;
  bool tainted = false; // the task's current state came from an absurd (though finite) input
  for (int op = 0; op < 24 && !b.empty(); ++op) {
    try {
      const int opcode = b.byte() % 14;
      if (g_trace)
        std::fprintf(stderr, "op %d\n", opcode);
      switch (opcode) {
      case 0:
        g_op = "vpSphereSO3(quaternion)";
        q1 = vpSphereSO3(vpQuaternionVector(b.num(), b.num(), b.num(), b.num()));
        checkSphere(q1);
        break;
      case 1:
        g_op = "vpSphereSO3::fromBearing";
        q2 = vpSphereSO3::fromBearing(b.vec(b.byte() % 5));
        checkSphere(q2);
        break;
      case 2:
        g_op = "vpSphereSO3::fromImagePoint";
        q1 = vpSphereSO3::fromImagePoint(b.num(), b.num());
        checkSphere(q1);
        break;
      case 3:
        g_op = "vpSphereSO3::boxplus";
        {
          const vpColVector a = b.vec(2 + (b.byte() == 255 ? 1 : 0));
          q2 = q1.boxplus(a);
          checkSphere(q2);
          break;
        }
      case 4: {
        g_op = "vpSphereSO3::boxminus/angleTo";
        const vpColVector a = q1.boxminus(q2);
        FUZZ_CHECK(a.size() == 2 && finite(a));
        FUZZ_CHECK(a.frobeniusNorm() <= M_PI + 1e-9);
        FUZZ_CHECK(std::isfinite(q1.angleTo(q2)));
        break;
      }
      case 5:
        g_op = "vpFeatureSphereSO3::buildFrom(n, r)";
        s.buildFrom(b.vec(3), b.num());
        checkFeature(s);
        break;
      case 6:
        g_op = "vpFeatureSphereSO3::buildFrom(x, y, Z)";
        s.buildFrom(b.num(), b.num(), b.num());
        checkFeature(s);
        break;
      case 7: {
        g_op = "vpFeatureSphereSO3::buildFrom(ip, cam, r)";
        vpCameraParameters cam;
        cam.initPersProjWithoutDistortion(b.num(), b.num(), b.num(), b.num());
        sStar.buildFrom(vpImagePoint(b.num(), b.num()), cam, b.num());
        checkFeature(sStar);
        break;
      }
      case 8: {
        g_op = "vpFeatureSphereSO3::buildFrom(vpPoint)";
        vpPoint P;
        P.set_X(b.num());
        P.set_Y(b.num());
        P.set_Z(b.num());
        sStar.buildFrom(P);
        checkFeature(sStar);
        break;
      }
      case 9: {
        g_op = "vpFeatureSphereSO3::error/interaction";
        const unsigned select = b.byte() & 7u;
        const vpColVector e = s.error(sStar, select ? select : static_cast<unsigned>(vpBasicFeature::FEATURE_ALL));
        FUZZ_CHECK(finite(e));
        FUZZ_CHECK(finite(s.interaction(select ? select : static_cast<unsigned>(vpBasicFeature::FEATURE_ALL))));
        break;
      }
      case 10: {
        g_op = "vpServo with vpFeatureSphereSO3";
        // Classical task with the spherical feature (doc/sphere_so3.md: current interaction matrix).
        vpFeatureSphereSO3 cur = s, des = sStar;
        if (g_trace)
          std::fprintf(stderr, "vpServo: s = (%g %g %g), n = (%g %g %g), s* = (%g %g %g), |L| = %g\n", s.get_s()[0],
                       s.get_s()[1], s.get_s()[2], s.getBearing()[0], s.getBearing()[1], s.getBearing()[2],
                       sStar.get_s()[0], sStar.get_s()[1], sStar.get_s()[2], s.interaction().frobeniusNorm());
#ifndef VISPNMPC_FUZZ_REPORT_KNOWN_BUGS
        // Known problems (reported), both from ranges that vpFeatureSphereSO3::buildFrom accepts (any finite r > 0):
        // - r = 3.7e-79 m gives |L| ~ 4e78 and ViSP 3.5's GSL-based pseudo-inverse abort()s the process (GSL's
        //   default error handler: "SVD decomposition failed to converge");
        // - r* = 1e308 gives a finite error -1e308 and vpServo's -lambda L^+ e overflows to inf.
        // The classical task is therefore only fuzzed with ranges in [1e-6, 1e6] m.
        if (!(s.getRange() >= 1e-6 && s.getRange() <= 1e6 && sStar.getRange() >= 1e-6 && sStar.getRange() <= 1e6))
          break;
#endif
        vpServo servo;
        servo.setServo(vpServo::EYEINHAND_CAMERA);
        servo.setInteractionMatrixType(vpServo::CURRENT);
        const double lambda = std::abs(b.num()); // the gain is the caller's business: keep it sane
        servo.setLambda(std::isfinite(lambda) && lambda < 100 ? lambda + 0.1 : 1.0);
        servo.addFeature(cur, des);
        const vpColVector v = servo.computeControlLaw();
        servo.kill();
        FUZZ_CHECK(v.size() == 6);
        FUZZ_CHECK(finite(v));
        break;
      }
      case 11:
        g_op = "vpServoNMPC setter";
        nmpcSetter(b, task);
        break;
      case 12: {
        g_op = "vpServoNMPC::computeControlLaw(s, ...)";
        const vpColVector v = b.vec(b.byte() == 255 ? 2 : 3);
        const bool ownRange = b.byte() & 1;
        const double r = ownRange ? s.getRange() : b.num();
        const vpQuaternionVector q = quaternion(b);
        if (g_trace)
          std::fprintf(stderr, "computeControlLaw: n = (%g %g %g) r = %g v_W = (%s) q_WB = (%g %g %g %g)\n",
                       s.getBearing()[0], s.getBearing()[1], s.getBearing()[2], r,
                       v.size() == 3
                           ? (std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2])).c_str()
                           : "size 2",
                       q.x(), q.y(), q.z(), q.w());
        const vpColVector u = task.computeControlLaw(s, r, v, q);
        tainted = !plausible(v, r); // a measured solve restarts the prediction from this measurement
        checkCommand(u, task, !tainted);
        break;
      }
      default: {
        g_op = "vpServoNMPC::computeControlLawWithoutMeasurement(v_W, q_WB) (outage)";
        const vpColVector v = b.vec(3);
        const vpColVector u = task.computeControlLawWithoutMeasurement(v, quaternion(b));
        tainted = tainted || !plausible(v); // an outage step propagates from the previous state
        checkCommand(u, task, !tainted);
        break;
      }
      }
    } catch (const vpException &e) {
      // Rejected input: the documented behaviour.
      if (g_trace)
        std::fprintf(stderr, "  %s rejected: %s\n", g_op, e.getMessage());
    }
  }
  return 0;
}
