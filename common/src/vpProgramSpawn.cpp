/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpProgramSpawn.h>

#include <visp3/common_app/vpOutputFolder.h>

#include <cerrno>
#include <climits>
#include <iostream>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <visp3/core/vpException.h>

extern char **environ;

namespace {
// Spawns argv (PATH lookup) with the given file actions, waits, and maps the status as vpSpawnAndWait() documents;
// \p whileRunning is called after the spawn and before the wait (e.g. to drain a pipe).
template <typename F>
int spawnWait(const std::vector<std::string> &argv, const posix_spawn_file_actions_t *actions, F whileRunning)
{
  if (argv.empty() || argv[0].empty())
    throw vpException(vpException::badValue, "vpSpawnAndWait: empty command");
  std::vector<char *> args;
  args.reserve(argv.size() + 1);
  for (const std::string &a : argv)
    args.push_back(const_cast<char *>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, args[0], actions, nullptr, args.data(), environ) != 0)
    return 127;
  whileRunning();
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
} // namespace

int vpSpawnAndWait(const std::vector<std::string> &argv)
{
  // The child's stdout goes to stderr: what it prints is diagnostics, and a closed stdout of this program (| head -c1)
  // must not fail it.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, 2, 1);
  const int rc = spawnWait(argv, &actions, [] {});
  posix_spawn_file_actions_destroy(&actions);
  return rc;
}

int vpSpawnAndCapture(const std::vector<std::string> &argv, std::string &output)
{
  output.clear();
  if (argv.empty() || argv[0].empty())
    throw vpException(vpException::badValue, "vpSpawnAndCapture: empty command");
  int fd[2];
  if (pipe(fd) != 0)
    return 127;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fd[1], 1);
  posix_spawn_file_actions_adddup2(&actions, fd[1], 2);
  posix_spawn_file_actions_addclose(&actions, fd[0]);
  posix_spawn_file_actions_addclose(&actions, fd[1]);
  const int rc = spawnWait(argv, &actions, [&] {
    close(fd[1]);
    fd[1] = -1;
    char buf[512];
    ssize_t n;
    while ((n = read(fd[0], buf, sizeof buf)) != 0) {
      if (n < 0) {
        if (errno == EINTR)
          continue;
        break;
      }
      output.append(buf, static_cast<size_t>(n));
    }
  });
  posix_spawn_file_actions_destroy(&actions);
  if (fd[1] >= 0)
    close(fd[1]);
  close(fd[0]);
  return rc;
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

std::string vpProgramScriptPath(const std::string &name)
{
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  std::string dir = ".";
  if (n > 0) {
    const std::string path(exe, static_cast<size_t>(n));
    const size_t slash = path.rfind('/');
    dir = slash == std::string::npos ? "." : path.substr(0, slash);
  }
  return dir + "/../share/vispnmpc/tools/" + name;
}

bool vpPlotIntoFolder(vpOutputFolder &folder, const std::string &script, const std::vector<std::string> &figures)
{
  folder.expectFiles(figures);
  const std::vector<std::string> cmd = {"/usr/bin/python3", vpProgramScriptPath(script), folder.getResolvedDirectory()};
  const int rc = vpSpawnAndWait(cmd);
  if (rc == 0)
    return true;
  std::cerr << "error: plotting failed with status " << rc << " (" << vpQuoteCommandLine(cmd) << ")\n";
  folder.fail("plotting failed");
  return false;
}
