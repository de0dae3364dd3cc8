// bench-nmpc: wall time of vpServoNMPC::computeControlLaw() per control step, measured inside closed-loop flights
// (stationary and moving scenarios of doc/simulator.md, flown against the 1 kHz truth plant of apps/nmpc-closed-loop),
// for N = 10, 20, 40, single thread, for both solvers (the library default, the stage-wise solver, and the
// ceres::Solve() reference on the dense block). Each benchmark flies the scenario `kFlights` times and pools the
// per-step times; the reported time is the median step, counters give p99, mean, max,
// mean Ceres iterations and where the time went (Ceres preprocessor, Jacobian evaluations incl. Ceres' own passes,
// linear solver), all in ms. cpu_* are the same statistics in thread CPU time, which the other processes sharing the
// machine do not inflate.
#include "benchMain.h"
#include "nmpcClosedLoop.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include <visp3/nmpc/vpNMPCSolver.h>

namespace {
constexpr int kFlights = 3;

double quantile(std::vector<double> v, double q)
{
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  return v[i];
}
double mean(const std::vector<double> &v)
{
  return std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

void BM_NMPC(benchmark::State &state, bool moving, bool predicted, bool ceres)
{
  const unsigned N = static_cast<unsigned>(state.range(0));
  std::vector<double> ms, cpu, pre, jac, lin;
  std::vector<double> iters;
  for (auto _ : state) {
    ms.clear();
    cpu.clear();
    for (int f = 0; f < kFlights; ++f) {
      vpServoNMPCConfig cfg; // the library defaults
      cfg.horizon = N;
      if (ceres)
        cfg.solver = vpServoNMPCConfig::SOLVER_CERES;
      if (N < 20)
        cfg.weightVelocity = vpColVector(3, 0.5); // a 0.5 s horizon needs more damping (doc/nmpc.md, tuning)
      nmpcLoopOptions opt;
      if (moving) {
        opt.moving = true;
        opt.predictTarget = predicted;
        opt.rStar = 3.0;
        opt.duration = 20.0;
      }
      vpServoNMPC task(cfg);
      const nmpcLoopResult r = nmpcRunClosedLoop(task, opt);
      ms.insert(ms.end(), r.solveMs.begin(), r.solveMs.end());
      cpu.insert(cpu.end(), r.cpuMs.begin(), r.cpuMs.end());
      pre.insert(pre.end(), r.preMs.begin(), r.preMs.end());
      jac.insert(jac.end(), r.jacMs.begin(), r.jacMs.end());
      lin.insert(lin.end(), r.linMs.begin(), r.linMs.end());
      for (int it : r.iterations)
        iters.push_back(it);
      if (r.nanCommands > 0)
        state.SkipWithError("non-finite command");
    }
    state.SetIterationTime(1e-3 * quantile(ms, 0.5));
  }
  state.counters["median_ms"] = quantile(ms, 0.5);
  state.counters["p99_ms"] = quantile(ms, 0.99);
  state.counters["mean_ms"] = mean(ms);
  state.counters["max_ms"] = *std::max_element(ms.begin(), ms.end());
  state.counters["cpu_median_ms"] = quantile(cpu, 0.5);
  state.counters["cpu_p99_ms"] = quantile(cpu, 0.99);
  state.counters["iters"] = mean(iters);
  state.counters["pre_ms"] = mean(pre);
  state.counters["jac_ms"] = mean(jac);
  state.counters["lin_ms"] = mean(lin);
  state.counters["steps"] = static_cast<double>(ms.size());
}

// BM_NMPC/<scenario>[_ceres]/<N>: both scenarios, N = 10, 20, 40, the library defaults; _ceres: solved by
// ceres::Solve() on the dense horizon block (vpServoNMPCConfig::SOLVER_CERES) instead of the stage-wise solver.
const bool kRegistered = [] {
  struct Case
  {
    const char *name;
    bool moving, predicted, ceres;
  };
  // moving: the target's current velocity held over the horizon; moving_predicted: its per-stage future motion
  // (setTargetPrediction, with the tilt and thrust references that follow its acceleration).
  for (const Case &c :
       {Case{"BM_NMPC/stationary", false, false, false}, Case{"BM_NMPC/moving", true, false, false},
        Case{"BM_NMPC/moving_predicted", true, true, false}, Case{"BM_NMPC/stationary_ceres", false, false, true},
        Case{"BM_NMPC/moving_ceres", true, false, true}})
    benchmark::RegisterBenchmark(c.name, BM_NMPC, c.moving, c.predicted, c.ceres)
        ->Arg(10)
        ->Arg(20)
        ->Arg(40)
        ->Iterations(1)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  return true;
}();
} // namespace

int main(int argc, char **argv)
{
  benchMainHooks hooks;
  hooks.beforeRun = &vpNMPCSolver::tuneProcessForRealTime; // measured as a control program runs it
  return benchMain(argc, argv, hooks);
}
