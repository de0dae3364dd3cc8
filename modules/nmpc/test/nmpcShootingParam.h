/*
 * The vpServoNMPC behaviour tests run on both transcriptions of the horizon (single and multiple shooting): a test
 * TEST_P(Fixture, Name) on a fixture deriving from nmpcShootingTest builds its task from nmpcTestConfig(GetParam()),
 * and NMPC_INSTANTIATE_SHOOTING(Fixture) instantiates it as Fixture.Name/SingleShooting and
 * Fixture.Name/MultipleShooting.
 */
#ifndef NMPC_SHOOTING_PARAM_H
#define NMPC_SHOOTING_PARAM_H

#include <visp3/nmpc/vpServoNMPCConfig.h>

#include <gtest/gtest.h>

#include <ostream>
#include <string>

class nmpcShootingTest : public ::testing::TestWithParam<vpServoNMPCConfig::vpShootingType>
{
};

// How gtest (and the ctest names gtest_discover_tests makes) prints the parameter.
inline void PrintTo(vpServoNMPCConfig::vpShootingType shooting, std::ostream *os)
{
  *os << (shooting == vpServoNMPCConfig::SHOOTING_MULTIPLE ? "multiple" : "single");
}

inline std::string nmpcShootingName(const ::testing::TestParamInfo<vpServoNMPCConfig::vpShootingType> &info)
{
  return info.param == vpServoNMPCConfig::SHOOTING_MULTIPLE ? "MultipleShooting" : "SingleShooting";
}

#define NMPC_INSTANTIATE_SHOOTING(fixture)                                                                             \
  INSTANTIATE_TEST_SUITE_P(, fixture,                                                                                  \
                           ::testing::Values(vpServoNMPCConfig::SHOOTING_SINGLE, vpServoNMPCConfig::SHOOTING_MULTIPLE), \
                           nmpcShootingName)

#endif
