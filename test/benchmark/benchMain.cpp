/*
 * The main() of every benchmark program (benchMain.h): Google Benchmark's run with the report file written new.
 * Google Benchmark 1.7.1 opens --benchmark_out's file itself with std::ofstream (truncating a file, following a
 * link), so the two options never reach it: the file reporter is a reporter of this program, fed alongside the
 * console one, whose stream is a vpNewFile.
 */
#include "benchMain.h"

#include <visp3/common_app/vpNewFile.h>
#include <visp3/common_app/vpProgramCli.h>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>

namespace benchmark {
// Google Benchmark's flags (commandlineflags.h, exported by the library): their value from the environment
// (BENCHMARK_OUT, BENCHMARK_OUT_FORMAT) and --benchmark_list_tests.
extern std::string FLAGS_benchmark_out;
extern std::string FLAGS_benchmark_out_format;
extern bool FLAGS_benchmark_list_tests;
} // namespace benchmark

namespace {
// Every report goes to the console reporter and to the file reporter; the report is complete once both finalised.
class TeeReporter : public benchmark::BenchmarkReporter
{
public:
  TeeReporter(benchmark::BenchmarkReporter &display, benchmark::BenchmarkReporter &file)
      : m_display(display), m_file(file)
  {
  }
  bool ReportContext(const Context &context) override
  {
    const bool display = m_display.ReportContext(context);
    return m_file.ReportContext(context) && display;
  }
  void ReportRuns(const std::vector<Run> &report) override
  {
    m_display.ReportRuns(report);
    m_file.ReportRuns(report);
  }
  void Finalize() override
  {
    m_display.Finalize();
    m_file.Finalize();
    m_complete = true;
  }
  bool complete() const { return m_complete; }

private:
  benchmark::BenchmarkReporter &m_display, &m_file;
  bool m_complete = false;
};

std::unique_ptr<benchmark::BenchmarkReporter> fileReporter(const std::string &format)
{
  if (format == "json")
    return std::make_unique<benchmark::JSONReporter>();
  if (format == "console")
    return std::make_unique<benchmark::ConsoleReporter>(benchmark::ConsoleReporter::OO_None);
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
  return std::make_unique<benchmark::CSVReporter>();
#pragma GCC diagnostic pop
}

// The benchmarks the filter selects (Google Benchmark's own matching, through its listing).
std::vector<std::string> selectedBenchmarks()
{
  benchmark::ConsoleReporter lister;
  std::ostringstream names, errors;
  lister.SetOutputStream(&names);
  lister.SetErrorStream(&errors);
  benchmark::FLAGS_benchmark_list_tests = true;
  benchmark::RunSpecifiedBenchmarks(&lister);
  benchmark::FLAGS_benchmark_list_tests = false;
  std::vector<std::string> out;
  std::istringstream in(names.str());
  for (std::string line; std::getline(in, line);)
    if (!line.empty())
      out.push_back(line);
  return out;
}

std::string g_help; // the program's own options

void printHelp()
{
  benchmark::PrintDefaultHelp();
  std::printf("\n--benchmark_out=FILE writes the report to a new file only: an existing name (a file, a link), a\n"
              "missing folder or an unknown --benchmark_out_format is refused with exit status 2 before any\n"
              "benchmark runs. The report is written as FILE's stem.partial-PID.ext and takes its name when the\n"
              "run is complete, never over an existing name.\n%s",
              g_help.c_str());
}

} // namespace

std::vector<std::pair<std::string, std::string>> benchTakeOptions(int &argc, char **argv,
                                                                  const std::vector<std::string> &names)
{
  std::vector<std::pair<std::string, std::string>> taken;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    bool mine = false;
    for (const std::string &n : names)
      if (!mine && std::strncmp(argv[i], n.c_str(), n.size()) == 0) {
        taken.emplace_back(n, argv[i] + n.size());
        mine = true;
      }
    if (!mine)
      argv[kept++] = argv[i];
  }
  argc = kept;
  return taken;
}

int benchUsage(const char *program, const std::string &message)
{
  std::fprintf(stderr, "error: %s\n", message.c_str());
  std::fprintf(stderr, "Run %s --help for more information.\n", program);
  return vpExitUsage;
}

int benchMain(int argc, char **argv, const benchMainHooks &hooks)
{
  vpProgramStart(); // SIGPIPE and SIGXFSZ ignored (write errors are reported), closed standard streams on /dev/null
  // --benchmark_out=FILE and --benchmark_out_format=F are this program's (the last one given counts, as in Google
  // Benchmark); without them, the environment's value Google Benchmark read.
  std::string out, format;
  bool outGiven = false, formatGiven = false;
  for (const auto &o : benchTakeOptions(argc, argv, {"--benchmark_out=", "--benchmark_out_format="})) {
    const bool isOut = o.first == "--benchmark_out=";
    (isOut ? out : format) = o.second;
    (isOut ? outGiven : formatGiven) = true;
  }
  g_help = hooks.help;
  benchmark::Initialize(&argc, argv, &printHelp);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return vpExitUsage;
  if (!outGiven)
    out = benchmark::FLAGS_benchmark_out;
  if (!formatGiven)
    format = benchmark::FLAGS_benchmark_out_format;
  benchmark::FLAGS_benchmark_out.clear(); // Google Benchmark never opens the file
  if (outGiven && out.empty())
    return benchUsage(argv[0], "--benchmark_out: a file name is required");
  if (format.empty())
    format = "json";
  if (format != "json" && format != "csv" && format != "console")
    return benchUsage(argv[0], "--benchmark_out_format=" + format + ": expected json, csv or console");
  if (benchmark::FLAGS_benchmark_list_tests) { // only the names are printed: no report, no output
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return vpExitSuccess;
  }
  std::unique_ptr<vpNewFile> file;
  try {
    if (!out.empty() || hooks.prepare) {
      const std::vector<std::string> names = selectedBenchmarks();
      if (names.empty() && !out.empty())
        return benchUsage(argv[0], "no benchmark matches --benchmark_filter=" + benchmark::GetBenchmarkFilter() + ": " +
                                       out + " would hold no result");
      if (!out.empty())
        file = std::make_unique<vpNewFile>(out);
      if (hooks.prepare)
        hooks.prepare(names);
    }
  } catch (const vpException &e) { // refused, or not writable (e.g. no permission): nothing has run
    return benchUsage(argv[0], e.getStringMessage());
  }
  if (hooks.beforeRun)
    hooks.beforeRun();
  int status = vpExitSuccess;
  try {
    if (file) {
      // The library's reporter of --benchmark_format (it owns it).
      benchmark::BenchmarkReporter *display = benchmark::CreateDefaultDisplayReporter();
      std::unique_ptr<benchmark::BenchmarkReporter> report = fileReporter(format);
      report->SetOutputStream(file.get());
      report->SetErrorStream(file.get());
      TeeReporter tee(*display, *report);
      benchmark::RunSpecifiedBenchmarks(&tee);
      if (hooks.finish)
        hooks.finish();
      if (!tee.complete())
        throw vpException(vpException::ioError, "the benchmarks did not complete: %s is not written", out.c_str());
      file->commit();
    } else {
      benchmark::RunSpecifiedBenchmarks();
      if (hooks.finish)
        hooks.finish();
    }
  } catch (const vpException &e) {
    std::fprintf(stderr, "error: %s\n", e.getStringMessage().c_str());
    status = vpExitFailure;
  }
  benchmark::Shutdown();
  return status;
}
