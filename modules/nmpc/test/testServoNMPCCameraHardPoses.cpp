// The hard initial poses of doc/nmpc_camera.md flown on vpSimulatorCamera by vpServoNMPCCamera and by the classical
// vpServo with vpFeatureSphereSO3 and with vpFeaturePoint. For the NMPC the test asserts convergence, every point
// inside the image bound at every step and no twist beyond its bound; for the classical controllers, what the
// comparison table of doc/nmpc_camera.md reports of them (the printed rows): the sphere task converges (but from the
// 180 deg saddle) without leaving the bound or retreating, the point task retreats as far as its straight image paths
// make it.
#include "nmpcCameraLoop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

//! gtest prints the pose by its name.
inline void PrintTo(const camLoopPose &p, std::ostream *os)
{
  *os << p.name;
}

namespace {
class HardPose : public ::testing::TestWithParam<camLoopPose>
{
};

void print(const char *pose, camLoopController c, const camLoopResult &r)
{
  std::printf("| %-16s | %-6s | %-3s | %5d | %.1e | %6.3f | %6.3f | %6.3f | %5.3f | %7.1f | %5.3f | %5.3f |\n", pose,
              camLoopName(c), r.converged ? "yes" : "no", r.iterations, r.finalError, r.maxRetreat, r.minDistance,
              r.minPointRange, r.inBoundFraction, r.worstBoundExcess, r.maxTranslation, r.maxRotation);
}
} // namespace

TEST_P(HardPose, NmpcConvergesInBoundWithinLimits)
{
  const camLoopPose pose = GetParam();
  camLoopOptions o;
  o.nmpc.maxSolveTime = 1e3; // no wall-time cap (default 20 ms): the verdict must not depend on the machine load
  // The initial pose itself has every point inside the bound (else the in-bound assertion would be meaningless).
  {
    camLoopOptions o0 = o;
    o0.maxIter = 0;
    const camLoopResult r0 = camLoopRun(camLoopController::Sphere, pose, o0);
    ASSERT_TRUE(r0.alwaysInBound) << pose.name << ": initial pose out of the bound";
  }
  const camLoopResult n = camLoopRun(camLoopController::Nmpc, pose, o);
  const camLoopResult s = camLoopRun(camLoopController::Sphere, pose, o);
  const camLoopResult p = camLoopRun(camLoopController::Point, pose, o);
  print(pose.name, camLoopController::Nmpc, n);
  std::printf("| %-16s | nmpc   | steps with an active image bound %d, distance %d |\n", pose.name,
              n.imageBoundActiveSteps, n.distanceActiveSteps);
  print(pose.name, camLoopController::Sphere, s);
  print(pose.name, camLoopController::Point, p);
  // Exactly 180 deg about the optical axis is a saddle of every controller's cost (no rotation direction is
  // preferred): the NMPC leaves it only through rounding (after about 35 s here), so its convergence is not asserted.
  if (std::string(pose.name) != "rot180") {
    EXPECT_TRUE(n.converged) << pose.name << ": final error " << n.finalError << " after " << n.iterations;
  }
  EXPECT_TRUE(n.alwaysInBound) << pose.name << ": in bound " << n.inBoundFraction << ", worst excess "
                               << n.worstBoundExcess << " px";
  EXPECT_LE(n.maxTwistRatio, 1.0 + 1e-12) << pose.name;
  EXPECT_EQ(n.nmpcFallbacks, 0) << pose.name;
  EXPECT_GE(n.minPointRange, o.nmpc.distanceMin) << pose.name;

  // The classical sphere task from the same poses: converged within the 60 s but from the saddle (the same symmetry
  // holds it, doc/nmpc_camera.md: "no (1500)"), and every point inside the bound at every step.
  EXPECT_EQ(s.converged, std::string(pose.name) != "rot180") << pose.name << ": final error " << s.finalError;
  EXPECT_TRUE(s.alwaysInBound) << pose.name << ": worst excess " << s.worstBoundExcess << " px";
  // A rotation theta about the optical axis at the goal's depth Z (no tilt, tz = dz). The point task with the current
  // interaction matrix moves each point along the straight image line to its goal (the simulator scales a saturated
  // twist as a whole, keeping its direction): halfway, the square is cos(theta / 2) of its size, so the camera retreats
  // to Z / cos(theta / 2), i.e. by Z (1 / cos(theta / 2) - 1) (Chaumette's camera retreat; measured within 1.1 % of it,
  // asserted within 5 %); at 180 deg every line runs through the centre and the retreat has no bound. The sphere task
  // keeps the ranges, its error's range rows being zero on such a rotation: measured retreats 0.001-0.062 m, bound
  // 0.1 m.
  if (pose.rx == 0.0 && pose.ry == 0.0 && pose.tz == pose.dz) {
    const double halfAngle = vpMath::rad(std::fabs(pose.rz)) / 2;
    if (std::fabs(pose.rz) < 180.0) {
      const double retreat = pose.tz * (1.0 / std::cos(halfAngle) - 1.0);
      EXPECT_NEAR(p.maxRetreat, retreat, 0.05 * retreat) << pose.name;
    } else {
      EXPECT_FALSE(p.converged) << pose.name;
      EXPECT_GT(p.maxRetreat, 10.0) << pose.name;
    }
    EXPECT_LT(s.maxRetreat, 0.1) << pose.name;
  }
}

INSTANTIATE_TEST_SUITE_P(NMPCCamera, HardPose, ::testing::ValuesIn(camLoopHardPoses()),
                         [](const ::testing::TestParamInfo<camLoopPose> &info) {
                           std::string n = info.param.name;
                           for (char &c : n)
                             if (c == '-')
                               c = '_';
                           return n;
                         });

// A bound the classical sphere task's circular image paths cross: 90 deg about the optical axis with the image bound
// narrowed to 150 px in v around the centre (the goal's corners are 60 px from the centre, their circle has a radius
// of 85 px). The classical sphere task leaves the bound (a check that the case is hard); the NMPC keeps every point
// inside at every step and converges.
TEST(NMPCCameraTightBound, KeepsEveryPointInside)
{
  camLoopOptions o;
  o.nmpc.maxSolveTime = 1e3; // no wall-time cap: the verdict must not depend on the machine load
  o.vMin = 165;
  o.vMax_px = 315;
  const camLoopPose pose{"tight-rot90", 0.0, 0.0, 1.0, 0.0, 0.0, 90.0};
  const camLoopResult n = camLoopRun(camLoopController::Nmpc, pose, o);
  const camLoopResult s = camLoopRun(camLoopController::Sphere, pose, o);
  const camLoopResult p = camLoopRun(camLoopController::Point, pose, o);
  print(pose.name, camLoopController::Nmpc, n);
  print(pose.name, camLoopController::Sphere, s);
  print(pose.name, camLoopController::Point, p);
  std::printf("| %-16s | nmpc   | steps with an active image bound %d, distance %d |\n", pose.name,
              n.imageBoundActiveSteps, n.distanceActiveSteps);
  EXPECT_FALSE(s.alwaysInBound);
  EXPECT_TRUE(n.alwaysInBound) << "worst excess " << n.worstBoundExcess << " px";
  EXPECT_TRUE(n.converged) << n.finalError;
  EXPECT_GT(n.imageBoundActiveSteps, 0);
  EXPECT_LE(n.maxTwistRatio, 1.0 + 1e-12);
}
