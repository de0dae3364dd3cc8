// Tests of vpSphereSO3: manifold identities checked against independent geometry (angles between bearings, finite
// differences), edge cases (equal / antipodal bearings) and input validation.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <visp3/core/vpException.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/sphere/vpSphereSO3.h>

namespace {
std::mt19937 &rng()
{
  static std::mt19937 g(12345);
  return g;
}

vpColVector randomUnit()
{
  std::normal_distribution<double> N(0.0, 1.0);
  vpColVector n(3);
  do {
    n[0] = N(rng());
    n[1] = N(rng());
    n[2] = N(rng());
  } while (n.frobeniusNorm() < 1e-3);
  return n / n.frobeniusNorm();
}

vpSphereSO3 randomElement()
{
  std::normal_distribution<double> N(0.0, 1.0);
  return vpSphereSO3(vpQuaternionVector(N(rng()), N(rng()), N(rng()), N(rng())));
}

double angleBetween(const vpColVector &a, const vpColVector &b)
{
  return std::atan2(vpColVector::crossProd(a, b).frobeniusNorm(), vpColVector::dotProd(a, b));
}

// Element with a bearing at angle `eps` from `n` (eps in [0, pi]).
vpColVector perturbed(const vpColVector &n, double eps)
{
  vpColVector t = vpColVector::crossProd(n, randomUnit());
  t /= t.frobeniusNorm();
  return std::cos(eps) * n + std::sin(eps) * t;
}

void expectNear(const vpColVector &a, const vpColVector &b, double tol)
{
  ASSERT_EQ(a.size(), b.size());
  for (unsigned int i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i], b[i], tol) << "entry " << i;
  }
}
} // namespace

TEST(vpSphereSO3, IdentityIsOpticalAxis)
{
  const vpSphereSO3 q;
  expectNear(q.bearing(), vpColVector({0.0, 0.0, 1.0}), 0.0);
  const vpMatrix N = q.tangentBasis();
  EXPECT_EQ(N[0][0], 1.0);
  EXPECT_EQ(N[1][1], 1.0);
}

TEST(vpSphereSO3, FromBearingNormalisesAndBasisIsOrthonormal)
{
  for (int k = 0; k < 2000; ++k) {
    const vpColVector u = randomUnit();
    const double scale = std::pow(10.0, std::uniform_real_distribution<double>(-6, 6)(rng()));
    const vpSphereSO3 q = vpSphereSO3::fromBearing(scale * u);
    expectNear(q.bearing(), u, 1e-12);
    const vpMatrix N = q.tangentBasis();
    vpMatrix M(3, 3);
    for (unsigned int i = 0; i < 3; ++i) {
      M[i][0] = N[i][0];
      M[i][1] = N[i][1];
      M[i][2] = u[i];
    }
    const vpMatrix I = M.t() * M;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        EXPECT_NEAR(I[i][j], i == j ? 1.0 : 0.0, 1e-12);
    const vpQuaternionVector qv = q.quaternion();
    EXPECT_NEAR(qv.x() * qv.x() + qv.y() * qv.y() + qv.z() * qv.z() + qv.w() * qv.w(), 1.0, 1e-14);
  }
}

TEST(vpSphereSO3, FromBearingAntipodeOfOpticalAxis)
{
  const vpSphereSO3 q = vpSphereSO3::fromBearing(vpColVector({0.0, 0.0, -2.0}));
  expectNear(q.bearing(), vpColVector({0.0, 0.0, -1.0}), 1e-15);
}

TEST(vpSphereSO3, QuaternionInputIsNormalised)
{
  const vpSphereSO3 q(vpQuaternionVector(0.0, 0.0, 0.0, 5.0));
  expectNear(q.bearing(), vpColVector({0.0, 0.0, 1.0}), 1e-15);
  const vpSphereSO3 r(vpQuaternionVector(3.0, 0.0, 0.0, 3.0)); // 90 deg about x: e_z -> -e_y
  expectNear(r.bearing(), vpColVector({0.0, -1.0, 0.0}), 1e-15);
}

// The defining identity of the boxminus sign: n(q2 [+] (q1 [-] q2)) = n(q1), and |q1 [-] q2| = angle(n1, n2).
TEST(vpSphereSO3, BoxplusOfBoxminusRecoversBearing)
{
  for (int k = 0; k < 3000; ++k) {
    const vpSphereSO3 q2 = randomElement();
    const vpColVector n2 = q2.bearing();
    vpColVector n1;
    switch (k % 5) {
    case 0:
      n1 = randomUnit();
      break;
    case 1: // near-equal
      n1 = perturbed(n2, std::pow(10.0, std::uniform_real_distribution<double>(-12, -3)(rng())));
      break;
    case 2: // near-antipodal
      n1 = perturbed(n2, M_PI - std::pow(10.0, std::uniform_real_distribution<double>(-12, -3)(rng())));
      break;
    case 3: // exactly equal
      n1 = n2;
      break;
    default: // exactly antipodal
      n1 = -n2;
      break;
    }
    const vpSphereSO3 q1 = vpSphereSO3::fromBearing(n1);
    const vpColVector a = q1.boxminus(q2);
    ASSERT_TRUE(std::isfinite(a[0]) && std::isfinite(a[1]));
    expectNear(q2.boxplus(a).bearing(), q1.bearing(), 1e-9);
    EXPECT_NEAR(a.frobeniusNorm(), angleBetween(q1.bearing(), n2), 1e-9);
  }
}

TEST(vpSphereSO3, EqualAndAntipodalLimits)
{
  const vpSphereSO3 q2 = randomElement();
  const vpColVector zero = q2.boxminus(q2);
  EXPECT_EQ(zero[0], 0.0);
  EXPECT_EQ(zero[1], 0.0);
  const vpSphereSO3 anti = vpSphereSO3::fromBearing(-1.0 * q2.bearing());
  const vpColVector a = anti.boxminus(q2);
  EXPECT_NEAR(a[0], M_PI, 1e-9); // documented: pi along the first tangent direction
  EXPECT_NEAR(a[1], 0.0, 1e-9);
}

// The chart is a bijection on the open disc |a| < pi: (q [+] a) [-] q = a.
TEST(vpSphereSO3, BoxminusOfBoxplusRecoversTangentVector)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 3000; ++k) {
    const vpSphereSO3 q = randomElement();
    vpColVector a(2);
    a[0] = U(rng());
    a[1] = U(rng());
    const double radius = (k % 3 == 0) ? 1e-9 : (k % 3 == 1 ? 3.1 : 2.0 * std::abs(U(rng())));
    a *= radius / a.frobeniusNorm();
    const vpColVector b = q.boxplus(a).boxminus(q);
    expectNear(b, a, 1e-8);
    // The rotation moved the bearing along the great circle by |a|.
    EXPECT_NEAR(angleBetween(q.boxplus(a).bearing(), q.bearing()), radius, 1e-9);
  }
}

TEST(vpSphereSO3, BearingJacobianMatchesCentralDifferences)
{
  const double h = 1e-6;
  for (int k = 0; k < 500; ++k) {
    const vpSphereSO3 q = randomElement();
    const vpMatrix J = q.bearingJacobian();
    for (unsigned int j = 0; j < 2; ++j) {
      vpColVector da(2, 0.0);
      da[j] = h;
      const vpColVector fd = (q.boxplus(da).bearing() - q.boxplus(-1.0 * da).bearing()) / (2.0 * h);
      for (unsigned int i = 0; i < 3; ++i) {
        EXPECT_NEAR(J[i][j], fd[i], 1e-8);
      }
    }
    // And the closed form -[n]x N of doc/sphere_so3.md.
    const vpMatrix N = q.tangentBasis();
    const vpColVector n = q.bearing();
    const vpMatrix expected = -1.0 * (vpColVector::skew(n) * N);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 2; ++j)
        EXPECT_NEAR(J[i][j], expected[i][j], 1e-12);
  }
}

TEST(vpSphereSO3, FromImagePointAndPixel)
{
  const vpSphereSO3 q = vpSphereSO3::fromImagePoint(0.3, -0.4);
  const double nrm = std::sqrt(0.09 + 0.16 + 1.0);
  expectNear(q.bearing(), vpColVector({0.3 / nrm, -0.4 / nrm, 1.0 / nrm}), 1e-15);
  const vpCameraParameters cam(600.0, 610.0, 320.0, 240.0);
  const vpImagePoint ip(100.0, 500.0); // (i = v, j = u)
  const vpSphereSO3 p = vpSphereSO3::fromPixel(ip, cam);
  const vpColVector n = p.bearing();
  EXPECT_NEAR(n[0] / n[2], (500.0 - 320.0) / 600.0, 1e-12);
  EXPECT_NEAR(n[1] / n[2], (100.0 - 240.0) / 610.0, 1e-12);
}

TEST(vpSphereSO3, RotationMatchesBearingAndBasis)
{
  const vpSphereSO3 q = randomElement();
  const vpRotationMatrix R = q.rotation();
  const vpColVector n = q.bearing();
  const vpMatrix N = q.tangentBasis();
  for (unsigned int i = 0; i < 3; ++i) {
    EXPECT_NEAR(R[i][2], n[i], 1e-14);
    EXPECT_NEAR(R[i][0], N[i][0], 1e-14);
    EXPECT_NEAR(R[i][1], N[i][1], 1e-14);
  }
  const vpSphereSO3 back(R);
  expectNear(back.bearing(), n, 1e-12);
}

TEST(vpSphereSO3, BadInputThrows)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(vpSphereSO3(vpQuaternionVector(0.0, 0.0, 0.0, 0.0)), vpException);
  EXPECT_THROW(vpSphereSO3(vpQuaternionVector(nan, 0.0, 0.0, 1.0)), vpException);
  EXPECT_THROW(vpSphereSO3::fromBearing(vpColVector({0.0, 0.0, 0.0})), vpException);
  EXPECT_THROW(vpSphereSO3::fromBearing(vpColVector({inf, 0.0, 1.0})), vpException);
  EXPECT_THROW(vpSphereSO3::fromBearing(vpColVector({1.0, 0.0})), vpException);
  EXPECT_THROW(vpSphereSO3::fromImagePoint(nan, 0.0), vpException);
  vpSphereSO3 q = vpSphereSO3::fromImagePoint(0.1, 0.2);
  const vpColVector before = q.bearing();
  EXPECT_THROW(q = q.boxplus(vpColVector({nan, 0.0})), vpException);
  EXPECT_THROW(q = q.boxplus(vpColVector({1.0, 0.0, 0.0})), vpException);
  expectNear(q.bearing(), before, 0.0);
}
