/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*
  The file-system steps vpOutputFolder and vpOutputFile share (internal to common/src): folder entries, what an
  entry is, complete writes, and the errors of the output-folder policy.
*/
#ifndef VP_OUTPUT_FOLDER_IO_H
#define VP_OUTPUT_FOLDER_IO_H

#include <visp3/common_app/vpOutputFolder.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace vpOutputFolderIo {
inline std::string errorText(int e)
{
  return std::strerror(e);
}

[[noreturn]] inline void refuse(const std::string &msg)
{
  throw vpOutputFolderRefused(msg);
}

[[noreturn]] inline void ioFailure(const std::string &msg)
{
  throw vpException(vpException::ioError, "%s", msg.c_str());
}

//! A plain file name: not empty, no '/', not "." or "..".
inline bool plainName(const std::string &n)
{
  return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos;
}

//! The entries of the folder open as \e fd, sorted.
inline std::vector<std::string> entries(int fd, const std::string &dir)
{
  const int dup = fcntl(fd, F_DUPFD_CLOEXEC, 0);
  DIR *d = dup >= 0 ? fdopendir(dup) : nullptr;
  if (!d) {
    const int e = errno;
    if (dup >= 0)
      close(dup);
    ioFailure("output folder \"" + dir + "\" cannot be read (" + errorText(e) + ")");
  }
  std::vector<std::string> names;
  while (const dirent *e = readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..")
      names.push_back(n);
  }
  closedir(d);
  std::sort(names.begin(), names.end());
  return names;
}

//! What the entry \e name of the folder \e fd is, for messages; empty for a regular file.
inline std::string entryKind(int fd, const std::string &name)
{
  struct stat st;
  if (fstatat(fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0)
    return "unreadable (" + errorText(errno) + ")";
  if (S_ISREG(st.st_mode))
    return std::string();
  if (S_ISLNK(st.st_mode))
    return "a symbolic link";
  if (S_ISDIR(st.st_mode))
    return "a folder";
  return "not a regular file";
}

inline bool exists(int fd, const std::string &name)
{
  struct stat st;
  return fstatat(fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0;
}

//! Writes all of \e data to \e fd; false with errno set on failure.
inline bool writeAll(int fd, const char *data, size_t n)
{
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0) {
      if (w == 0)
        errno = EIO;
      return false;
    }
    data += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}
} // namespace vpOutputFolderIo

#endif
