/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpRecordedSequenceCli.h
  \brief The command line every recorded-sequence tutorial has: --input, --out, --max-frames, --save-frames,
  --display.
*/
#ifndef VP_RECORDED_SEQUENCE_CLI_H
#define VP_RECORDED_SEQUENCE_CLI_H

#include <visp3/common_app/vpProgramCli.h>

#include <string>

//! The options of a recorded-sequence tutorial (vpAddRecordedSequenceOptions()).
struct vpRecordedSequenceOptions
{
  std::string input, out;
  int maxFrames = -1; //!< all frames
  bool display = false;
  int saveFrames = 4; //!< annotated frames written headless, evenly spaced
};

//! Adds --input, --out, --max-frames, --save-frames, --display and the output-folder help to \e app.
void vpAddRecordedSequenceOptions(CLI::App &app, vpRecordedSequenceOptions &o);

/*!
  Parses the command line (vpParseCommandLine()) and checks the common options: returns -1 to go on, else the exit
  code (0 after -h, 2 after a command-line error such as a missing --input or --out).
  \exception vpException::ioError when the input folder does not exist.
*/
int vpParseRecordedSequenceCommandLine(CLI::App &app, int argc, char **argv, const vpRecordedSequenceOptions &o);

//! How a recorded-sequence tutorial handles a bad frame, for the end of its -h description.
std::string vpRecordedFrameHandlingHelp();

#endif
