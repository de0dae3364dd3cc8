/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpProgramCli.h
  \brief The command line of every program (CLI11): numeric options parsed whole and range-checked, and one rule for
  help, errors and exit codes.
*/
#ifndef VP_PROGRAM_CLI_H
#define VP_PROGRAM_CLI_H

#include <CLI/CLI.hpp>

#include <visp3/common_app/vpProgramArgs.h>
#include <visp3/core/vpException.h>

#include <string>

/*!
  Exit codes shared by the programs: 0 success or `-h`, 1 a run that failed at run time (a write error, an error
  while flying), 2 a command-line error (unknown option, missing or malformed value, value out of range), an input
  that cannot be used (vpInputRefused: a missing, malformed or oversized input file, a FIFO or a device as a file,
  an absent camera) or an output folder that is refused (vpOutputFolderRefused: it holds files this program did not
  write, or another run uses it).
*/
enum vpProgramExit
{
  vpExitSuccess = 0,
  vpExitFailure = 1,
  vpExitUsage = 2
};

/*!
  What every program does first (vpParseCommandLine() calls it): SIGPIPE and SIGXFSZ are ignored (a closed stdout or
  a file-size limit is a write error, never a killed run; a write error on stdout is not a failure of the run), and
  a standard stream started closed (>&-) is opened on /dev/null, so that no output file takes its descriptor.
*/
void vpProgramStart();

/*!
  Parses the command line with \e app. `-h` / `--help` prints the help on stdout (return 0); a command-line error
  prints `error: <message>` and `Run with --help for more information.` on stderr (return 2).

  \return -1 when the program should go on, else the exit code to return from main().

  \code
  CLI::App app{"What the program does", "my-program"};
  double duration = 10;
  vpAddNumberOption(app, "--duration", duration, 1e-3, 3600, "flight duration [s]");
  if (const int rc = vpParseCommandLine(app, argc, argv); rc >= 0)
    return rc;
  \endcode
*/
int vpParseCommandLine(CLI::App &app, int argc, char **argv);

//! The message of \e e: a vpException's own message (without ViSP's type prefix), else what().
std::string vpExceptionText(const std::exception &e);

/*!
  The exit code of a run that ends with \e e: 2 for a refused output folder (vpOutputFolderRefused), 1 otherwise;
  prints `error: <message>` on stderr.
*/
int vpReportRunError(const std::exception &e);

/*!
  \class vpInputRefused
  \brief An input the program cannot use (a missing, unreadable, oversized or malformed file, a FIFO or a device
  given as a file, a stream that gives no frame): the programs exit with status 2, as for a bad command-line value
  (vpReportRunError()).
*/
class vpInputRefused : public vpException
{
public:
  explicit vpInputRefused(const std::string &msg) : vpException(vpException::badValue, msg) {}
};

//! Runs \e read, which opens or parses an input, and returns what it returns; whatever it throws is rethrown as a
//! vpInputRefused with the same message.
template <typename Read> auto vpReadInput(Read read) -> decltype(read())
{
  try {
    return read();
  } catch (const vpInputRefused &) {
    throw;
  } catch (const std::exception &e) {
    throw vpInputRefused(vpExceptionText(e));
  }
}

//! Runs a program's main body; an exception escaping it is printed and gives its exit code (vpReportRunError()).
template <typename Body> int vpRunReportingErrors(Body body)
{
  try {
    return body();
  } catch (const std::exception &e) {
    return vpReportRunError(e); // 2 for a refused output folder or input, else 1
  }
}

//! Prints `error: <message>` and the help hint on stderr, as vpParseCommandLine() does; returns 2.
int vpReportUsageError(const CLI::App &app, const std::string &message);

/*!
  Adds option \e name whose value is a finite number in [lo, hi], parsed whole by vpParseNumber() ("30deg", "nan",
  "" are refused with a message naming the option and the text). \e value keeps its default when the option is
  absent; the help shows the default and the range.
*/
CLI::Option *vpAddNumberOption(CLI::App &app, const std::string &name, double &value, double lo, double hi,
                               const std::string &help);

//! Adds option \e name whose value is any finite number (vpParseNumber()); a NaN \e value means "no default".
CLI::Option *vpAddNumberOption(CLI::App &app, const std::string &name, double &value, const std::string &help);

/*!
  Adds option \e name whose value is a decimal integer in [lo, hi] (vpParseInteger(): "2.5", "1e3", "0x10",
  "5xyz" are refused).
*/
template <typename Int>
CLI::Option *vpAddIntegerOption(CLI::App &app, const std::string &name, Int &value, long long lo, long long hi,
                                const std::string &help)
{
  CLI::Option *opt = app.add_option_function<std::string>(
      name,
      [&value, name, lo, hi](const std::string &text) {
        try {
          value = static_cast<Int>(vpParseInteger(name, text, lo, hi));
        } catch (const vpException &e) {
          throw CLI::ValidationError(e.getStringMessage());
        }
      },
      help + " (integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], default " + std::to_string(value) +
          ")");
  opt->type_name("INT");
  return opt;
}

#endif
