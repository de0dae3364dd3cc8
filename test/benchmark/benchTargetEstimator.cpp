// Benchmark: CPU time of one control step of vpTargetMotionEstimator (propagate() + update()) on a gate seen with
// range noise, with the default adaptive frequency (frequency fit every 5 steps, periodic model) and with a fixed
// bank, and of one frequency fit over a full window (FrequencyFit, internal).
#include "benchMain.h"

#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <visp3/estimation/vpTargetMotionEstimator.h>

#include "vpTargetFrequencyFit.h"

namespace {
//! A 30 s stream at 20 Hz: the vehicle at rest at the origin, level, the camera looking along x (the estimator's
//! default camera), a gate along the line of sight at 4 m (amplitude 1.2 m, 1.3 rad/s), 1 px / 5 % of range noise.
struct Stream
{
  std::vector<vpColVector> bearing;
  std::vector<double> range;
  Stream()
  {
    std::mt19937 rng(1);
    std::normal_distribution<double> n(0.0, 1.0);
    const vpTargetMotionEstimatorConfig cfg;
    for (int k = 0; k < 600; ++k) {
      const double t = k * cfg.dt;
      // Target relative to the camera, camera axes (z forward, x right, y down): 4 m ahead, 0.3 m left, 0.2 m up.
      const double z = 4.0 + 1.2 * std::sin(1.3 * t), x = -0.3, y = -0.2;
      const double r = std::sqrt(x * x + y * y + z * z);
      const double px = 1.0 / cfg.cam.get_px();
      vpColVector b({x / z + px * n(rng), y / z + px * n(rng), 1.0});
      b.normalize();
      bearing.push_back(b);
      range.push_back(r * (1.0 + 0.05 * n(rng)));
    }
  }
};

void BM_TargetEstimatorStep(benchmark::State &state, bool adaptive)
{
  static const Stream stream;
  vpTargetMotionEstimatorConfig cfg;
  cfg.rangeNoise = 0.05;
  cfg.adaptiveFrequency = adaptive;
  if (!adaptive)
    cfg.manoeuvreFrequencies = {0.7, 1.4};
  vpTargetMotionEstimator estimator(cfg);
  const vpColVector vW(3, 0.0);
  const vpQuaternionVector qWB(0, 0, 0, 1);
  size_t k = 0;
  for (auto _ : state) {
    estimator.propagate(vW, qWB);
    benchmark::DoNotOptimize(estimator.update(stream.bearing[k], stream.range[k]));
    if (++k == stream.range.size()) { // one flight replayed over and over
      k = 0;
      state.PauseTiming();
      estimator.reset();
      state.ResumeTiming();
    }
  }
}
BENCHMARK_CAPTURE(BM_TargetEstimatorStep, adaptive, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TargetEstimatorStep, fixed_bank, false)->Unit(benchmark::kMicrosecond);

void BM_FrequencyFit(benchmark::State &state)
{
  const vpTargetMotionEstimatorConfig cfg; // window 8 s: 161 samples
  vpTargetEstimation::FrequencyFit fit(cfg);
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0.0, 0.2);
  for (long long k = 0; k < 161; ++k)
    fit.add(k, vpTargetEstimation::Vec3(4.0 + std::sin(1.3 * k * cfg.dt) + n(rng), n(rng), n(rng)));
  double w = 0.0;
  for (auto _ : state)
    benchmark::DoNotOptimize(fit.fit(160, w));
}
BENCHMARK(BM_FrequencyFit)->Unit(benchmark::kMicrosecond);
} // namespace

int main(int argc, char **argv)
{
  return benchMain(argc, argv);
}
