/*
 * The vpServoNMPC behaviour tests run on both solvers of the horizon (the stage-wise default and the ceres::Solve()
 * reference): a test TEST_P(Fixture, Name) on a fixture deriving from nmpcSolverTest builds its task from
 * nmpcTestConfig(GetParam()), and NMPC_INSTANTIATE_SOLVERS(Fixture) instantiates it as Fixture.Name/Stagewise and
 * Fixture.Name/Ceres.
 */
#ifndef NMPC_SOLVER_PARAM_H
#define NMPC_SOLVER_PARAM_H

#include <visp3/nmpc/vpServoNMPCConfig.h>

#include <gtest/gtest.h>

#include <ostream>
#include <string>

class nmpcSolverTest : public ::testing::TestWithParam<vpServoNMPCConfig::vpSolverType>
{
};

// How gtest (and the ctest names gtest_discover_tests makes) prints the parameter.
inline void PrintTo(vpServoNMPCConfig::vpSolverType solver, std::ostream *os)
{
  *os << (solver == vpServoNMPCConfig::SOLVER_CERES ? "ceres" : "stagewise");
}

inline std::string nmpcSolverName(const ::testing::TestParamInfo<vpServoNMPCConfig::vpSolverType> &info)
{
  return info.param == vpServoNMPCConfig::SOLVER_CERES ? "Ceres" : "Stagewise";
}

#define NMPC_INSTANTIATE_SOLVERS(fixture)                                                                              \
  INSTANTIATE_TEST_SUITE_P(, fixture,                                                                                  \
                           ::testing::Values(vpServoNMPCConfig::SOLVER_STRUCTURED, vpServoNMPCConfig::SOLVER_CERES),   \
                           nmpcSolverName)

#endif
