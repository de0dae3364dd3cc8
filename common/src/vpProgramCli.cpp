/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpProgramCli.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

int vpReportUsageError(const CLI::App &app, const std::string &message)
{
  std::cerr << "error: " << message << "\nRun " << app.get_name() << " --help for more information.\n";
  return vpExitUsage;
}

int vpParseCommandLine(CLI::App &app, int argc, char **argv)
{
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
    h << "number in [" << lo << ", " << hi << "]";
  if (!std::isnan(value))
    h << ", default " << value;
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
