/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpRecordedSequenceCli.h>

#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>

#include <cerrno>
#include <cstring>
#include <sys/stat.h>

void vpAddRecordedSequenceOptions(CLI::App &app, vpRecordedSequenceOptions &o)
{
  app.add_option("--input", o.input, "recorded sequence folder (required)")->type_name("DIR");
  app.add_option("--out", o.out, "output folder (required)")->type_name("DIR");
  vpAddIntegerOption(app, "--max-frames", o.maxFrames, 1, 10000000, "stop after N frames (-1: all)");
  vpAddIntegerOption(app, "--save-frames", o.saveFrames, 0, 2147483647,
                     "annotated frames to write, evenly spaced (at most one per frame)");
  app.add_flag("--display", o.display, "show the frames in a vpDisplayX window (needs an X server)");
  app.footer(vpOutputFolderHelp()); // commands.csv, annotated_*.png, then summary.json last
}

int vpParseRecordedSequenceCommandLine(CLI::App &app, int argc, char **argv, const vpRecordedSequenceOptions &o)
{
  if (const int rc = vpParseCommandLine(app, argc, argv); rc >= 0)
    return rc;
  if (o.input.empty() || o.out.empty())
    return vpReportUsageError(app, "--input DIR and --out DIR are required");
  // An input that cannot be used is a bad input (exit 2), named with the system's reason.
  struct stat st;
  if (stat(o.input.c_str(), &st) != 0)
    throw vpInputRefused("--input \"" + o.input + "\": " + std::strerror(errno));
  if (!S_ISDIR(st.st_mode))
    throw vpInputRefused("--input \"" + o.input + "\" is not a folder (a recorded sequence is a folder)");
  return -1;
}

std::string vpRecordedFrameHandlingHelp()
{
  return "Frame k is read from DIR/%06d.png by its index and paired with row k of states.csv: a missing,\n"
         "unreadable or wrongly sized frame is reported on stderr, counted in summary.json (bad_frames) and\n"
         "handled as an outage of that frame (commands.csv column frame_status says why); the run goes on.";
}
