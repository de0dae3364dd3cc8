/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpProgramSpawn.h>

#include <cerrno>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>

#include <visp3/core/vpException.h>

extern char **environ;

int vpSpawnAndWait(const std::vector<std::string> &argv)
{
  if (argv.empty() || argv[0].empty())
    throw vpException(vpException::badValue, "vpSpawnAndWait: empty command");
  std::vector<char *> args;
  args.reserve(argv.size() + 1);
  for (const std::string &a : argv)
    args.push_back(const_cast<char *>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0)
    return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      return 127;
  }
  if (WIFEXITED(status))
    return WEXITSTATUS(status);
  if (WIFSIGNALED(status))
    return 128 + WTERMSIG(status);
  return 127;
}

std::string vpQuoteCommandLine(const std::vector<std::string> &argv)
{
  std::string line;
  for (const std::string &a : argv) {
    if (!line.empty())
      line += ' ';
    line += '\'';
    for (char c : a) {
      if (c == '\'')
        line += "'\\''";
      else
        line += c;
    }
    line += '\'';
  }
  return line;
}
