// bench-apriltag: time of vpAprilTagFeatureDetector::detect() on rendered camera frames of the three scenarios of
// doc/simulator.md (gate, moving, stationary, flown once each by the NMPC controller on the point target; every
// control step, 20 Hz, is one frame), at 376 x 240, 752 x 480 and 1280 x 640 (the scenario's own intrinsics,
// vpQuadrotorScenario::cameraParameters(), scaled by the width ratio: same horizontal field of view), in four modes:
// - full_dec1, full_dec2: the full frame at quad decimation 1, 2;
// - roi: the region of interest (vpAprilTagDetectorOptions::useRoi) seeded by the previous frame's detection,
//   searched at decimation 1, full-frame fallback at decimation 1;
// - roi_adaptive: the same with adaptiveDecimationSide = 48 px (tutorial-nmpc-quadrotor --target apriltag);
// - roi_fast: roi_adaptive with the full-frame fallback at the decimation that leaves about 376 px of width
//   (1, 2, 3 at the three sizes).
// The frames are rendered inside the loop (not timed). Reported: the median detection time (wall, ms) as the time,
// counters median_ms, p99_ms, mean_ms (wall), cpu_median_ms, cpu_p99_ms (thread CPU time, which the other processes
// of a shared machine do not inflate), det_rate (frames with the tag detected), in_image (frames whose four tag
// corners project inside the image: the truth's upper bound of det_rate), centre_err_px (median distance of the
// detected centre to the true projection of the tag centre), preempted (frames whose wall time exceeds their thread
// CPU time by more than 1 ms: the detection waited for a core) and, for the ROI modes, roi_only (frames the ROI
// answered without the full frame).
// --pace_ms=P (0 <= P <= 10000) sleeps P ms before each detection, as a camera loop blocks until its frame arrives;
// by default the frames are detected back to back (the process never sleeps).
// --frames_csv=DIR writes DIR/<resolution>_<mode>.csv for every benchmark the filter selects, one row per frame of
// its last run: scenario, frame, wall and thread CPU time (ms), detection mode, searched ROI, detected, tag in image,
// centre error, true tag box side (px): which frames are slow, and whether they spent the time detecting (CPU) or
// waiting for a core. Each file is new (vpNewFile): an existing name, a link or a missing DIR is refused with exit
// status 2 before any benchmark runs, and the files take their names when the run is complete.
#include "benchMain.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagMeasurement.h>
#include <visp3/apriltag/vpAprilTagRenderer.h>
#include <visp3/common_app/vpInputFile.h>
#include <visp3/common_app/vpNewFile.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/nmpc/vpNMPCSolver.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

namespace {
std::string g_framesDir; // --frames_csv=DIR, empty: no per-frame output
// The per-frame tables of the selected benchmarks, by csv name: the file (created before the run) and the rows of
// the benchmark's last run, written into it when the run is complete.
struct FramesCsv
{
  std::unique_ptr<vpNewFile> file;
  std::string rows;
};
std::map<std::string, FramesCsv> g_framesCsv;
const char *kFramesCsvHeader =
    "scenario,frame,wall_ms,cpu_ms,mode,roi_u0,roi_v0,roi_w,roi_h,detected,in_image,centre_err_px,tag_side_px\n";
double g_paceMs = 0.0; // --pace_ms=P: sleep P ms before each detection (a camera loop waiting for its frame)

struct Frame
{
  vpHomogeneousMatrix wMc, wMo;
};
struct Flight
{
  std::string scenario;
  double tagSize = 1.0;
  vpCameraParameters cam; // the scenario's camera
  unsigned int width = 0, height = 0;
  std::vector<Frame> frames;
};

// The three scenarios, flown once (NMPC, point target) and kept: the camera and target poses of every step.
const std::vector<Flight> &flights()
{
  static const std::vector<Flight> all = [] {
    std::vector<Flight> out;
    for (const char *name : {"gate", "moving", "stationary"}) {
      vpQuadrotorScenario sc(name);
      sc.validate();
      vpQuadrotorNMPCController controller(sc);
      const std::vector<vpFlightRecord> log = sc.run(controller);
      const vpHomogeneousMatrix bMc = sc.makeCamera().get_bMc();
      Flight f;
      f.scenario = name;
      f.tagSize = sc.options().camera.tagSize; // as tutorial-nmpc-quadrotor --target apriltag
      f.cam = sc.cameraParameters();
      f.width = sc.options().camera.imageWidth;
      f.height = sc.options().camera.imageHeight;
      for (const vpFlightRecord &r : log) {
        const vpHomogeneousMatrix wMb(vpTranslationVector(r.p[0], r.p[1], r.p[2]),
                                      vpQuaternionVector(r.q[0], r.q[1], r.q[2], r.q[3]));
        f.frames.push_back(
            {wMb * bMc, vpAprilTagMeasurement::targetPose(vpColVector({r.target[0], r.target[1], r.target[2]}))});
      }
      out.push_back(f);
    }
    return out;
  }();
  return all;
}

double quantile(std::vector<double> v, double q)
{
  if (v.empty())
    return NAN;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  return v[i];
}

// The four corners of the tag's black border project in front of the camera and inside the image, 2 px from its
// border (the detector's margin).
bool tagInImage(const vpCameraParameters &cam, unsigned int W, unsigned int H, const vpHomogeneousMatrix &cMo,
                double tagSize)
{
  const double h = 0.5 * tagSize;
  for (const double X : {-h, h})
    for (const double Y : {-h, h}) {
      const vpColVector p = cMo * vpColVector({X, Y, 0.0, 1.0});
      if (!(p[2] > 0.0))
        return false;
      double u = 0.0, v = 0.0;
      vpMeterPixelConversion::convertPoint(cam, p[0] / p[2], p[1] / p[2], u, v);
      if (u < 2.0 || v < 2.0 || u > W - 3.0 || v > H - 3.0)
        return false;
    }
  return true;
}

// Side (px) of the box of the tag's four projected corners (0 when a corner is behind the camera).
double tagBoxSide(const vpCameraParameters &cam, const vpHomogeneousMatrix &cMo, double tagSize)
{
  const double h = 0.5 * tagSize;
  double umin = 1e30, umax = -1e30, vmin = 1e30, vmax = -1e30;
  for (const double X : {-h, h})
    for (const double Y : {-h, h}) {
      const vpColVector p = cMo * vpColVector({X, Y, 0.0, 1.0});
      if (!(p[2] > 0.0))
        return 0.0;
      double u = 0.0, v = 0.0;
      vpMeterPixelConversion::convertPoint(cam, p[0] / p[2], p[1] / p[2], u, v);
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
  return std::max(umax - umin, vmax - vmin);
}

enum Mode
{
  FULL_DEC1,
  FULL_DEC2,
  ROI,
  ROI_ADAPTIVE,
  ROI_FAST
};

double threadCpuMs()
{
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

void BM_AprilTag(benchmark::State &state, unsigned int width, unsigned int height, Mode mode, std::string csvName)
{
  vpAprilTagDetectorOptions o;
  o.decimation = mode == FULL_DEC2 ? 2.0 : 1.0;
  o.useRoi = mode == ROI || mode == ROI_ADAPTIVE || mode == ROI_FAST;
  if (mode == ROI_ADAPTIVE || mode == ROI_FAST)
    o.adaptiveDecimationSide = 48.0; // a box over 96 px is searched at decimation 2, over 144 px at 3
  // The full-frame fallback at the decimation that leaves about 376 px of width (1, 2, 3 here): the tags a 376 px
  // wide frame detects at decimation 1 stay detectable, and a frame without the tag costs about a quarter.
  if (mode == ROI_FAST)
    o.decimation = std::max(1.0, std::floor(width / 376.0));
  std::vector<double> ms, cpu, err;
  int frames = 0, detections = 0, roiOnly = 0, inImage = 0, preempted = 0;
  vpImage<unsigned char> I;
  const auto csvIt = g_framesCsv.find(csvName);
  std::string *csv = csvIt == g_framesCsv.end() ? nullptr : &csvIt->second.rows;
  for (auto _ : state) {
    ms.clear();
    cpu.clear();
    err.clear();
    frames = detections = roiOnly = inImage = preempted = 0;
    if (csv)
      *csv = kFramesCsvHeader;
    for (const Flight &f : flights()) {
      // The scenario's intrinsics scaled to the benchmarked width (same field of view; the principal point keeps
      // its relative place, the vertical one follows the height).
      const double sx = static_cast<double>(width) / f.width, sy = static_cast<double>(height) / f.height;
      const vpCameraParameters cam(f.cam.get_px() * sx, f.cam.get_py() * sx, f.cam.get_u0() * sx, f.cam.get_v0() * sy);
      vpAprilTagRenderer renderer(cam, width, height);
      renderer.setTarget(vpDetectorAprilTag::TAG_36h11, 0, f.tagSize, 1.5 * f.tagSize);
      renderer.setBackground("", 30.0, 3.0); // as vpAprilTagMeasurement
      vpAprilTagFeatureDetector detector(cam, f.tagSize, o);
      int k = 0;
      for (const Frame &fr : f.frames) {
        const vpHomogeneousMatrix cMo = fr.wMc.inverse() * fr.wMo;
        renderer.render(cMo, I);
        vpAprilTagDetection d;
        if (g_paceMs > 0.0)
          std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(g_paceMs));
        const double c0 = threadCpuMs();
        const bool found = detector.detect(I, 0, d) && (d.poseValid || std::isfinite(d.rangeSize));
        cpu.push_back(threadCpuMs() - c0);
        ms.push_back(detector.getLastDetectionTime());
        preempted += ms.back() > cpu.back() + 1.0 ? 1 : 0;
        ++frames;
        const bool in = tagInImage(cam, width, height, cMo, f.tagSize);
        inImage += in ? 1 : 0;
        double e = NAN;
        if (found) {
          ++detections;
          const vpTranslationVector t = cMo.getTranslationVector();
          double u = 0.0, v = 0.0;
          vpMeterPixelConversion::convertPoint(cam, t[0] / t[2], t[1] / t[2], u, v);
          e = std::hypot(d.centre.get_u() - u, d.centre.get_v() - v);
          err.push_back(e);
        }
        if (detector.getLastDetectionMode() == vpAprilTagFeatureDetector::DETECTION_ROI)
          ++roiOnly;
        if (csv) {
          const vpRect &r = detector.getLastRoi();
          char row[512];
          std::snprintf(row, sizeof(row), "%s,%d,%.4f,%.4f,%d,%.0f,%.0f,%.0f,%.0f,%d,%d,%.4f,%.1f\n",
                        f.scenario.c_str(), k, ms.back(), cpu.back(), static_cast<int>(detector.getLastDetectionMode()),
                        r.getLeft(), r.getTop(), r.getWidth(), r.getHeight(), found ? 1 : 0, in ? 1 : 0, e,
                        tagBoxSide(cam, cMo, f.tagSize));
          *csv += row;
        }
        ++k;
      }
    }
    state.SetIterationTime(1e-3 * quantile(ms, 0.5));
  }
  state.counters["median_ms"] = quantile(ms, 0.5);
  state.counters["p99_ms"] = quantile(ms, 0.99);
  state.counters["mean_ms"] = std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size();
  state.counters["cpu_median_ms"] = quantile(cpu, 0.5);
  state.counters["cpu_p99_ms"] = quantile(cpu, 0.99);
  state.counters["frames"] = frames;
  state.counters["det_rate"] = static_cast<double>(detections) / frames;
  state.counters["in_image"] = static_cast<double>(inImage) / frames;
  state.counters["centre_err_px"] = quantile(err, 0.5);
  state.counters["preempted"] = static_cast<double>(preempted) / frames;
  if (o.useRoi)
    state.counters["roi_only"] = static_cast<double>(roiOnly) / frames;
}

void registerAll()
{
  const unsigned int sizes[3][2] = {{376, 240}, {752, 480}, {1280, 640}};
  for (const auto &sz : sizes) {
    const std::string res = std::to_string(sz[0]) + "x" + std::to_string(sz[1]);
    for (Mode m : {FULL_DEC1, FULL_DEC2, ROI, ROI_ADAPTIVE, ROI_FAST}) {
      const char *names[] = {"full_dec1", "full_dec2", "roi", "roi_adaptive", "roi_fast"};
      const char *name = names[m];
      benchmark::RegisterBenchmark(("BM_AprilTag/" + res + "/" + name).c_str(), BM_AprilTag, sz[0], sz[1], m,
                                   res + "_" + name)
          ->Iterations(1)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
  }
}

// The csv name of a benchmark ("BM_AprilTag/376x240/roi/iterations:1/manual_time" -> "376x240_roi").
std::string csvNameOf(const std::string &benchmark)
{
  const size_t a = benchmark.find('/'), b = benchmark.find('/', a + 1), c = benchmark.find('/', b + 1);
  return benchmark.substr(a + 1, b - a - 1) + "_" + benchmark.substr(b + 1, c - b - 1);
}
} // namespace

int main(int argc, char **argv)
{
  // Our own options first (Google Benchmark rejects the options it does not know).
  for (const auto &o : benchTakeOptions(argc, argv, {"--frames_csv=", "--pace_ms="})) {
    if (o.first == "--frames_csv=") {
      g_framesDir = o.second;
      if (g_framesDir.empty())
        return benchUsage(argv[0], "--frames_csv: a folder is required");
    } else if (!vpStrictNumber(o.second, g_paceMs) || !(g_paceMs >= 0.0 && g_paceMs <= 1e4)) {
      return benchUsage(argv[0], "--pace_ms=" + o.second + ": expected a number of ms in [0, 10000]");
    }
  }
  registerAll();
  benchMainHooks hooks;
  hooks.beforeRun = &vpNMPCSolver::tuneProcessForRealTime; // the closed-loop flights fly the NMPC as a program does
  hooks.help = "\nbench-apriltag's own options:\n"
               "  --frames_csv=DIR  DIR/<resolution>_<mode>.csv for every selected benchmark, one row per frame of\n"
               "                    its last run; new files only (refused with exit status 2 before any benchmark\n"
               "                    runs when a name is taken), named when the run is complete\n"
               "  --pace_ms=P       sleep P ms (0 to 10000) before each detection, as a camera loop waits\n";
  if (!g_framesDir.empty()) {
    hooks.prepare = [](const std::vector<std::string> &names) {
      for (const std::string &n : names)
        g_framesCsv[csvNameOf(n)].file = std::make_unique<vpNewFile>(g_framesDir + "/" + csvNameOf(n) + ".csv");
    };
    hooks.finish = [] {
      for (auto &c : g_framesCsv) {
        *c.second.file << c.second.rows;
        c.second.file->commit();
      }
    };
  }
  return benchMain(argc, argv, hooks);
}
