// Uses the installed VISPNMPC package: builds a spherical feature and checks its error and interaction matrix, and
// validates the default AprilTag detector settings (module apriltag, generated <visp3/vispnmpc_config.h>).
#include <cmath>
#include <iostream>

#include <visp3/apriltag/vpAprilTagDetectorOptions.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/vispnmpc_config.h>

int main()
{
  vpFeatureSphereSO3 s, s_star;
  s.buildFrom(0.1, -0.2, 1.5);
  s_star.buildFrom(vpColVector({0.0, 0.0, 1.0}), 0.5);
  const vpColVector e = s.error(s_star);
  const vpMatrix L = s.interaction();
  const bool ok = e.size() == 3 && L.getRows() == 3 && L.getCols() == 6 && std::isfinite(e.frobeniusNorm()) &&
                  std::abs(e[2] - (s.getRange() - 0.5)) < 1e-12;
  vpAprilTagDetectorOptions tagOptions;
  tagOptions.validate(); // throws on bad defaults
  std::cout << "downstream (VISPNMPC " << VISPNMPC_VERSION_STR << "): e = " << e.t() << (ok ? " OK" : " FAILED")
            << std::endl;
  return ok ? 0 : 1;
}
