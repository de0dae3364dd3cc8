// bench-nmpc-camera: wall time of vpServoNMPCCamera::computeControlLaw() per control step (N = 10, dt = 0.04 s, four
// points, single thread), measured inside the closed-loop flights of the hard initial poses (modules/nmpc/test/
// nmpcCameraLoop.h, vpSimulatorCamera) until convergence. Each benchmark iteration flies every pose once and pools
// the per-step times; the reported time is the median step, counters give p99, mean, max, the same statistics in
// thread CPU time (which other processes sharing the machine do not inflate) and the mean Ceres iterations, in ms.
#include "benchMain.h"
#include "nmpcCameraLoop.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <numeric>
#include <vector>

namespace {
double quantile(std::vector<double> v, double q)
{
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  return v[i];
}

void BM_NMPCCamera(benchmark::State &state)
{
  camLoopOptions o;
  o.nmpc.horizon = static_cast<unsigned int>(state.range(0));
  o.dt = 0.04;
  std::vector<double> ms, cpu;
  std::vector<int> iters;
  const std::vector<camLoopPose> poses = camLoopHardPoses();
  for (auto _ : state) {
    ms.clear();
    cpu.clear();
    iters.clear();
    for (const camLoopPose &p : poses) {
      const camLoopResult r = camLoopRun(camLoopController::Nmpc, p, o);
      ms.insert(ms.end(), r.solveMs.begin(), r.solveMs.end());
      cpu.insert(cpu.end(), r.cpuMs.begin(), r.cpuMs.end());
      iters.insert(iters.end(), r.iterationsLM.begin(), r.iterationsLM.end());
    }
    state.SetIterationTime(quantile(ms, 0.5) * 1e-3);
  }
  state.counters["steps"] = static_cast<double>(ms.size());
  state.counters["p50_ms"] = quantile(ms, 0.5);
  state.counters["p99_ms"] = quantile(ms, 0.99);
  state.counters["max_ms"] = *std::max_element(ms.begin(), ms.end());
  state.counters["mean_ms"] = std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size());
  state.counters["cpu_p50_ms"] = quantile(cpu, 0.5);
  state.counters["cpu_p99_ms"] = quantile(cpu, 0.99);
  state.counters["iterations"] = std::accumulate(iters.begin(), iters.end(), 0.0) / static_cast<double>(iters.size());
}
} // namespace

BENCHMARK(BM_NMPCCamera)->Arg(10)->Arg(20)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(2);

int main(int argc, char **argv)
{
  return benchMain(argc, argv);
}
