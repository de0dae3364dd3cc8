/*
 * The main() body of the NMPC benchmarks after their own set-up: the process-wide real-time tuning of the NMPC
 * (vpNMPCSolver::tuneProcessForRealTime(), so that a solve is measured as a control program runs it), then Google
 * Benchmark's initialisation, run and shutdown.
 *
 *   int main(int argc, char **argv) { return benchRunNMPC(argc, argv); }
 */
#ifndef BENCH_MAIN_H
#define BENCH_MAIN_H

#include <visp3/nmpc/vpNMPCSolver.h>

#include <benchmark/benchmark.h>

//! Runs the registered benchmarks; 1 on an argument Google Benchmark does not know.
inline int benchRunNMPC(int argc, char **argv)
{
  vpNMPCSolver::tuneProcessForRealTime();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

#endif
