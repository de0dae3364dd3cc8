/*
 * nmpc-montecarlo: K randomised flights (scenario, start, target path, camera noise, dropouts, latency, truth-model
 * mismatch) with the NMPC or the classical IBVS baseline; writes summary.json, runs.csv and a figure.
 * GPL-2.0-or-later.
 *
 * Usage: nmpc-montecarlo --runs K --seed S --controller nmpc|ibvs --out DIR [--threads T] [--duration D]
 *                        [--target-velocity shared|none] [--no-plot]
 * --target-velocity: whether the observation of a moving target carries its true velocity (default none: both
 * controllers estimate the target's motion from the measurements; with shared the NMPC holds the true velocity
 * constant over its horizon, the IBVS baseline ignores it).
 * --no-disturbances: same scenarios, starts and target paths, but no camera noise, dropouts, latency or model
 * mismatch (separates what the controller cannot do at all from what the disturbances cost).
 * --nmpc-time-cap S: wall-time cap of one NMPC solve (default 0 = none: only its iteration cap bounds the work, which
 * keeps the results independent of machine load and thread count; 0.04 reproduces the real-time configuration).
 * --nmpc-shooting single|multiple, --nmpc-horizon N: the NMPC's transcription and horizon (defaults single, 20).
 * Each run's parameters and camera noise come from (S, run index) only, and the outputs are written in run order:
 * the files are identical for any thread count (except the timing columns).
 */
#include "mcFlight.h"

#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramSpawn.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/nmpc/vpServoNMPC.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#ifndef VISPNMPC_TOOLS_DIR
#define VISPNMPC_TOOLS_DIR "tools"
#endif

namespace {
struct Options
{
  int runs = 200;
  std::uint64_t seed = 1;
  std::string controller = "nmpc";
  std::string out = "montecarlo";
  unsigned int threads = std::max(1u, std::thread::hardware_concurrency());
  double duration = 0; // scenario default
  bool plot = true;
  bool shareTargetVelocity = false;
  bool disturbances = true;
  double nmpcTimeCap = 0;
  std::string nmpcShooting = "single";
  unsigned int nmpcHorizon = 0;
};

const char *usageText()
{
  return "usage: nmpc-montecarlo --runs K --seed S --controller nmpc|ibvs --out DIR [--threads T] [--duration D]\n"
         "                       [--target-velocity shared|none] [--no-disturbances] [--nmpc-time-cap S]\n"
         "                       [--nmpc-shooting single|multiple] [--nmpc-horizon N] [--no-plot] [-h]\n"
         "Output folder DIR: created if needed; an existing one must be empty or hold only a previous run of this\n"
         "program (summary.json, runs.csv, *.png), whose files are deleted first; anything else is refused.\n"
         "runs.csv then summary.json are written under temporary names and renamed when complete; until the run\n"
         "(plot included) has finished, DIR holds INCOMPLETE. A run that fails in a folder it created removes it.\n";
}

struct HelpRequested
{
};

[[noreturn]] void usage(const std::string &msg)
{
  throw std::invalid_argument(msg + "\n" + usageText());
}

long parseInt(const std::string &s, const char *what, long lo, long hi)
{
  char *end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < lo || v > hi)
    usage(std::string("bad value '") + s + "' for " + what);
  return v;
}

Options parse(int argc, char **argv)
{
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc)
        usage("missing value after " + a);
      return argv[++i];
    };
    if (a == "--runs")
      o.runs = static_cast<int>(parseInt(value(), "--runs", 1, 1000000));
    else if (a == "--seed")
      o.seed = static_cast<std::uint64_t>(parseInt(value(), "--seed", 0, 2147483647L));
    else if (a == "--controller") {
      o.controller = value();
      if (o.controller != "nmpc" && o.controller != "ibvs")
        usage("unknown controller '" + o.controller + "'");
    } else if (a == "--out") {
      o.out = value();
      if (o.out.empty())
        usage("--out needs a folder name");
    } else if (a == "--threads")
      o.threads = static_cast<unsigned int>(parseInt(value(), "--threads", 1, 256));
    else if (a == "--duration") {
      const std::string s = value();
      char *end = nullptr;
      o.duration = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0' || !std::isfinite(o.duration) || o.duration <= 0 || o.duration > 3600)
        usage("bad value '" + s + "' for --duration");
    } else if (a == "--target-velocity") {
      const std::string v = value();
      if (v != "shared" && v != "none")
        usage("bad value '" + v + "' for --target-velocity (expected shared or none)");
      o.shareTargetVelocity = v == "shared";
    } else if (a == "--nmpc-time-cap") {
      const std::string v = value();
      char *end = nullptr;
      o.nmpcTimeCap = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(o.nmpcTimeCap) || o.nmpcTimeCap < 0)
        usage("bad value '" + v + "' for --nmpc-time-cap");
    } else if (a == "--nmpc-shooting") {
      o.nmpcShooting = value();
      if (o.nmpcShooting != "single" && o.nmpcShooting != "multiple")
        usage("bad value '" + o.nmpcShooting + "' for --nmpc-shooting (expected single or multiple)");
    } else if (a == "--nmpc-horizon") {
      const std::string v = value();
      char *end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < 1 || n > 500)
        usage("bad value '" + v + "' for --nmpc-horizon (expected an integer in [1, 500])");
      o.nmpcHorizon = static_cast<unsigned int>(n);
    } else if (a == "--no-disturbances")
      o.disturbances = false;
    else if (a == "--no-plot")
      o.plot = false;
    else if (a == "-h" || a == "--help")
      throw HelpRequested();
    else
      usage("unknown option '" + a + "'");
  }
  return o;
}

double percentile(std::vector<double> v, double p)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const size_t rank = static_cast<size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)]; // nearest rank
}

std::string fmt(double v)
{
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

void writeCsv(const std::string &path, const std::vector<mcRunParameters> &P, const std::vector<mcRunResult> &R)
{
  std::ofstream f(path);
  if (!f)
    throw std::runtime_error("cannot write " + path);
  std::vector<std::string> cols = mcRunParameters::csvColumns();
  for (const std::string &c : mcRunResult::csvColumns())
    cols.push_back(c);
  for (size_t i = 0; i < cols.size(); ++i)
    f << (i ? "," : "") << cols[i];
  f << "\n";
  for (size_t k = 0; k < P.size(); ++k) {
    std::vector<std::string> v = P[k].csvValues();
    for (const std::string &s : R[k].csvValues())
      v.push_back(s);
    for (size_t i = 0; i < v.size(); ++i)
      f << (i ? "," : "") << v[i];
    f << "\n";
  }
}

void writeSummary(const std::string &path, const Options &o, const std::vector<mcRunResult> &R, double wall)
{
  int crashes = 0, nan = 0, success = 0, collisions = 0, exceptions = 0, flown = 0;
  double visMin = 1.0, visSum = 0.0, rangeMin = 1e300;
  std::vector<double> ms;
  for (const mcRunResult &r : R) {
    if (r.crashed) {
      ++crashes;
      continue;
    }
    ++flown;
    nan += r.nanCommands;
    exceptions += r.controllerExceptions;
    success += r.success() ? 1 : 0;
    collisions += r.collision() ? 1 : 0;
    visMin = std::min(visMin, r.visibleFraction);
    visSum += r.visibleFraction;
    rangeMin = std::min(rangeMin, r.minRange);
    ms.insert(ms.end(), r.solveMs.begin(), r.solveMs.end());
  }
  std::ofstream f(path);
  if (!f)
    throw std::runtime_error("cannot write " + path);
  f << "{\n"
    << "  \"controller\": \"" << o.controller << "\",\n"
    << "  \"seed\": " << o.seed << ",\n"
    << "  \"runs\": " << R.size() << ",\n"
    << "  \"crashes\": " << crashes << ",\n"
    << "  \"nan_commands\": " << nan << ",\n"
    << "  \"controller_exceptions\": " << exceptions << ",\n"
    << "  \"success_rate\": " << fmt(R.empty() ? 0.0 : static_cast<double>(success) / R.size()) << ",\n"
    << "  \"visible_fraction_min\": " << fmt(flown ? visMin : 0.0) << ",\n"
    << "  \"visible_fraction_mean\": " << fmt(flown ? visSum / flown : 0.0) << ",\n"
    << "  \"min_range_m_min\": " << fmt(flown ? rangeMin : 0.0) << ",\n"
    << "  \"collisions\": " << collisions << ",\n"
    << "  \"solve_ms_p50\": " << fmt(percentile(ms, 0.5)) << ",\n"
    << "  \"solve_ms_p99\": " << fmt(percentile(ms, 0.99)) << ",\n"
    << "  \"solve_ms_max\": " << fmt(ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end())) << ",\n"
    << "  \"duration_override_s\": " << fmt(o.duration) << ",\n"
    << "  \"nmpc_time_cap_s\": " << fmt(o.nmpcTimeCap) << ",\n"
    << "  \"nmpc_shooting\": \"" << o.nmpcShooting << "\",\n"
    << "  \"nmpc_horizon\": " << (o.nmpcHorizon > 0 ? o.nmpcHorizon : 20u) << ",\n"
    << "  \"disturbances\": " << (o.disturbances ? "true" : "false") << ",\n"
    << "  \"target_velocity\": \"" << (o.shareTargetVelocity ? "shared" : "none") << "\",\n"
    << "  \"threads\": " << o.threads << ",\n"
    << "  \"wall_s\": " << fmt(wall) << "\n"
    << "}\n";
}
} // namespace

int main(int argc, char **argv)
{
  Options o;
  try {
    if (argc < 2) // a 200-run campaign needs to be asked for: no arguments prints the usage
      usage("no arguments");
    o = parse(argc, argv);
  } catch (const HelpRequested &) {
    std::cout << usageText();
    return 0;
  } catch (const std::exception &e) {
    std::cerr << "error: " << e.what();
    return 2;
  }
  vpOutputFolder folder(o.out, "nmpc-montecarlo", {"summary.json", "runs.csv", "*.png"});
  try {
    folder.prepare();
    {
      vpServoNMPC allocatorTuning;
    } // applies the NMPC's process-wide allocator tuning once, before the threads
    std::vector<mcRunParameters> P(static_cast<size_t>(o.runs));
    for (int k = 0; k < o.runs; ++k) {
      P[static_cast<size_t>(k)] = mcRunParameters::sample(o.seed, k, o.duration);
      P[static_cast<size_t>(k)].shareTargetVelocity = o.shareTargetVelocity;
      P[static_cast<size_t>(k)].nmpcTimeCap = o.nmpcTimeCap;
      P[static_cast<size_t>(k)].nmpcShooting = o.nmpcShooting;
      P[static_cast<size_t>(k)].nmpcHorizon = o.nmpcHorizon;
      if (!o.disturbances)
        P[static_cast<size_t>(k)].removeDisturbances();
    }
    std::vector<mcRunResult> R(P.size());

    std::atomic<int> next{0};
    std::mutex progressMutex;
    int done = 0, crashes = 0, successes = 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto worker = [&]() {
      for (int k = next++; k < o.runs; k = next++) {
        R[static_cast<size_t>(k)] = mcFly(P[static_cast<size_t>(k)], o.controller);
        std::lock_guard<std::mutex> lock(progressMutex);
        ++done;
        crashes += R[static_cast<size_t>(k)].crashed ? 1 : 0;
        successes += R[static_cast<size_t>(k)].success() ? 1 : 0;
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::cerr << "\r[nmpc-montecarlo] " << o.controller << " " << done << "/" << o.runs << " runs, " << successes
                  << " successes, " << crashes << " crashes, " << fmt(el) << " s elapsed, ETA "
                  << fmt(el / done * (o.runs - done)) << " s   " << std::flush;
      }
    };
    const unsigned int nt = std::min<unsigned int>(o.threads, static_cast<unsigned int>(o.runs));
    std::vector<std::thread> pool;
    for (unsigned int i = 0; i < nt; ++i)
      pool.emplace_back(worker);
    for (std::thread &t : pool)
      t.join();
    std::cerr << "\n";
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    writeCsv(folder.partialPath("runs.csv"), P, R);
    folder.commit("runs.csv");
    writeSummary(folder.partialPath("summary.json"), o, R, wall); // last: the summary of complete results
    folder.commit("summary.json");
    for (const mcRunResult &r : R)
      if (r.crashed)
        std::cerr << "crash: " << r.error << "\n";
    std::ifstream s(o.out + "/summary.json");
    std::cout << s.rdbuf();
    if (o.plot) {
      // No shell: the output folder reaches the script as one argument, whatever characters it holds.
      const std::vector<std::string> cmd = {"/usr/bin/python3", VISPNMPC_TOOLS_DIR "/plot_montecarlo.py", o.out};
      const int rc = vpSpawnAndWait(cmd);
      if (rc != 0) {
        std::cerr << "error: plotting failed with status " << rc << " (" << vpQuoteCommandLine(cmd) << ")\n";
        folder.fail("plotting failed");
        return 1;
      }
    }
    folder.finish();
  } catch (const vpException &e) {
    std::cerr << "error: " << e.getStringMessage() << "\n";
    folder.fail(e.getStringMessage());
    return 1;
  } catch (const std::exception &e) {
    std::cerr << "error: " << e.what() << "\n";
    folder.fail(e.what());
    return 1;
  }
  return 0;
}
