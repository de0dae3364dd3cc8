/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpProgramCli.h>

#include <visp3/common_app/vpOutputFolder.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <iostream>
#include <limits>
#include <sstream>
#include <unistd.h>

int vpReportUsageError(const CLI::App &app, const std::string &message)
{
  std::cerr << "error: " << message << "\nRun " << app.get_name() << " --help for more information.\n";
  return vpExitUsage;
}

void vpProgramStart()
{
  // A closed stdout (| head -c1) gives EPIPE on the write instead of killing the run; a file-size limit gives EFBIG,
  // reported by the checked writes of the output folder.
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);
  // A program started with a standard stream closed (>&-) must not write its output files through descriptor 1 or
  // 2 when an output file is opened: the closed ones lead to /dev/null.
  for (int fd = 0; fd <= 2; ++fd)
    if (fcntl(fd, F_GETFD) < 0 && errno == EBADF) {
      const int n = open("/dev/null", O_RDWR);
      if (n >= 0 && n != fd) {
        dup2(n, fd);
        close(n);
      }
    }
}

int vpParseCommandLine(CLI::App &app, int argc, char **argv)
{
  vpProgramStart();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp &) {
    std::cout << app.help();
    return vpExitSuccess;
  } catch (const CLI::CallForAllHelp &) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return vpExitSuccess;
  } catch (const CLI::ParseError &e) {
    return vpReportUsageError(app, e.what());
  }
  return -1;
}

CLI::Option *vpAddNumberOption(CLI::App &app, const std::string &name, double &value, const std::string &help)
{
  return vpAddNumberOption(app, name, value, -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::infinity(), help);
}

CLI::Option *vpAddNumberOption(CLI::App &app, const std::string &name, double &value, double lo, double hi,
                               const std::string &help)
{
  std::ostringstream h;
  h << help << " (";
  if (std::isinf(lo) && std::isinf(hi))
    h << "finite number";
  else
    h << "number in [" << vpNumberText(lo) << ", " << vpNumberText(hi) << "]";
  if (!std::isnan(value))
    h << ", default " << vpNumberText(value);
  h << ")";
  CLI::Option *opt = app.add_option_function<std::string>(
      name,
      [&value, name, lo, hi](const std::string &text) {
        try {
          value = vpParseNumber(name, text, lo, hi);
        } catch (const vpException &e) {
          throw CLI::ValidationError(e.getStringMessage());
        }
      },
      h.str());
  opt->type_name("FLOAT");
  return opt;
}

std::string vpExceptionText(const std::exception &e)
{
  const vpException *ve = dynamic_cast<const vpException *>(&e);
  return ve ? ve->getStringMessage() : std::string(e.what());
}

int vpReportRunError(const std::exception &e)
{
  std::cerr << "error: " << vpExceptionText(e) << std::endl;
  const bool refused =
      dynamic_cast<const vpOutputFolderRefused *>(&e) != nullptr || dynamic_cast<const vpInputRefused *>(&e) != nullptr;
  return refused ? vpExitUsage : vpExitFailure;
}
