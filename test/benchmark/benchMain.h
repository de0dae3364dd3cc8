/*
 * The main() of every benchmark program: Google Benchmark's command line, with the report file of
 * --benchmark_out=FILE (and the BENCHMARK_OUT environment variable) written by the program under the output policy
 * of doc/robustness.md: FILE must be a new name (an existing file, a link or a missing folder is refused with exit
 * status 2 before any benchmark runs), the report is written under a temporary name next to it and takes its name
 * (link(2), never over an existing name) only when complete. --benchmark_out_format is json (default), csv or
 * console, as Google Benchmark's.
 *
 *   int main(int argc, char **argv) { return benchMain(argc, argv); }
 */
#ifndef BENCH_MAIN_H
#define BENCH_MAIN_H

#include <functional>
#include <string>
#include <utility>
#include <vector>

//! What a program adds to the run (all optional).
struct benchMainHooks
{
  //! Process-wide set-up before the first benchmark runs (e.g. vpNMPCSolver::tuneProcessForRealTime).
  std::function<void()> beforeRun;
  //! Given the names of the benchmarks the filter selects, before any runs: creates the program's own outputs
  //! (throws vpOutputFolderRefused to refuse the command line, exit 2).
  std::function<void(const std::vector<std::string> &)> prepare;
  //! After the run, before the report takes its name: completes the program's own outputs (throws on an error).
  std::function<void()> finish;
  //! The program's own options, for --help (printed after Google Benchmark's).
  std::string help;
};

/*!
  Takes the options of a program's own (each "--name=value", \p names listed with their "--" and "=") out of argv,
  which keeps the others in their order (Google Benchmark rejects options it does not know); returns each one taken,
  (name, value), in the order given.
*/
std::vector<std::pair<std::string, std::string>> benchTakeOptions(int &argc, char **argv,
                                                                  const std::vector<std::string> &names);

//! Prints `error: <message>` and the help hint on stderr; returns 2 (a usage error).
int benchUsage(const char *program, const std::string &message);

/*!
  Runs the benchmarks the command line selects. Exit status: 0; 2 on a usage error, before any benchmark runs (an
  unknown argument, a bad --benchmark_out value or format, an output refused or not creatable, no benchmark matching
  the filter when a report is asked for); 1 when the report or an output cannot be written after the run.
*/
int benchMain(int argc, char **argv, const benchMainHooks &hooks = {});

#endif
