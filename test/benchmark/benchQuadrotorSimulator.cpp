// Benchmark: CPU time of a simulated 20 s flight (20 Hz control, 1 kHz inner loop) and of one control period.
#include "benchMain.h"

#include <benchmark/benchmark.h>

#include <visp3/quadrotor/vpQuadrotorIbvsController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>
#include <visp3/quadrotor/vpQuadrotorSimulator.h>

static void BM_Flight20s(benchmark::State &state, const char *scenario)
{
  vpQuadrotorScenarioOptions o = vpQuadrotorScenarioOptions::preset(scenario);
  o.simulation.duration = 20;
  const vpQuadrotorScenario sc(o);
  vpQuadrotorIbvsController ibvs(sc.makeCamera().get_bMc(), sc.rStar(), sc.ibvsGains());
  for (auto _ : state) {
    std::vector<vpFlightRecord> log = sc.run(ibvs);
    benchmark::DoNotOptimize(log.data());
  }
}
BENCHMARK_CAPTURE(BM_Flight20s, stationary, "stationary")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight20s, moving, "moving")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight20s, gate, "gate")->Unit(benchmark::kMillisecond);

static void BM_SimulatorControlPeriod(benchmark::State &state)
{
  vpQuadrotorSimulator sim;
  sim.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
  vpColVector u(4, 0.0);
  u[0] = vpStandardGravity;
  u[1] = 0.1;
  for (auto _ : state)
    sim.step(u, 0.05); // 50 inner steps
}
BENCHMARK(BM_SimulatorControlPeriod)->Unit(benchmark::kMicrosecond);

int main(int argc, char **argv)
{
  return benchMain(argc, argv);
}
