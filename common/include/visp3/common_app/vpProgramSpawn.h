/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpProgramSpawn.h
  \brief Runs a helper program (e.g. a plotting script) from an argument vector, without a shell.
*/
#ifndef VP_PROGRAM_SPAWN_H
#define VP_PROGRAM_SPAWN_H

#include <string>
#include <vector>

class vpOutputFolder;

/*!
  Runs \e argv[0] (looked up in PATH when it has no '/') with the arguments \e argv[1..] and waits for it. The
  arguments reach the program verbatim: no shell parses them, so quotes, `$(...)`, `;` or spaces in a path are just
  characters of that path.

  \return the program's exit status (0 on success), 128 + the signal number when a signal ended it, or 127 when it
  could not be started.
  \exception vpException::badValue if \e argv is empty.
*/
int vpSpawnAndWait(const std::vector<std::string> &argv);

/*!
  As vpSpawnAndWait(), with the program's standard output and standard error captured into \e output (interleaved
  as written). Same return values.
*/
int vpSpawnAndCapture(const std::vector<std::string> &argv, std::string &output);

/*!
  Path of one of the project's helper scripts (e.g. "plot_flight.py"), relative to the running program:
  <directory of the executable>/../share/vispnmpc/tools/<name>. The build copies tools/\*.py there, next to bin/,
  so that no source path is compiled into a program.
*/
std::string vpProgramScriptPath(const std::string &name);

//! \e argv as one line for messages, each argument single-quoted as a POSIX shell would need it (display only).
std::string vpQuoteCommandLine(const std::vector<std::string> &argv);

/*!
  Draws figures into \e folder: declares \e figures (what the script writes) as files of the run, then runs
  `/usr/bin/python3 <script> <folder>` (vpProgramScriptPath(), no shell: the folder reaches the script as one
  argument, whatever characters it holds). On a non-zero status prints the error and the command, marks the folder
  failed ("plotting failed") and returns false.
*/
bool vpPlotIntoFolder(vpOutputFolder &folder, const std::string &script, const std::vector<std::string> &figures);

#endif
