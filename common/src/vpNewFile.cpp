/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*
  A single output file named by the user: the name must be free, the file is written under a temporary name and
  linked to its name when complete (vpNewFile); a new file under a unique name (vpWriteNewUniqueFile()).
*/
#include <visp3/common_app/vpNewFile.h>

#include "vpOutputFolderIo.h"

#include <cstdio>
#include <unistd.h>

using namespace vpOutputFolderIo;

class vpNewFile::Buffer : public CheckedBuffer
{
public:
  using CheckedBuffer::CheckedBuffer;
};

namespace {
//! Opens the folder \e dir (a link to a folder is followed: the folder may be given through one).
int openFolder(const std::string &dir, const std::string &path)
{
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0)
    return fd;
  const int e = errno;
  if (e == ENOENT || e == ENOTDIR)
    refuse(path + ": the folder \"" + dir + "\" does not exist");
  ioFailure(path + ": cannot open the folder \"" + dir + "\" (" + errorText(e) + ")");
}
} // namespace

vpNewFile::vpNewFile(const std::string &path) : std::ostream(nullptr), m_path(path)
{
  const size_t slash = path.find_last_of('/');
  m_dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  m_name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (!plainName(m_name))
    refuse("\"" + path + "\" names no file");
  m_dirFd = openFolder(m_dir, path);
  if (exists(m_dirFd, m_name)) {
    const std::string kind = entryKind(m_dirFd, m_name);
    ::close(m_dirFd);
    m_dirFd = -1;
    refuse(path + " exists" + (kind.empty() ? std::string() : " (" + kind + ")") +
           ": the program writes only a new file, it never replaces one");
  }
  const std::string partial = vpOutputFolder::partialName(m_name);
  const size_t dot = partial.rfind(".partial");
  const std::string head = partial.substr(0, dot + 8), tail = partial.substr(dot + 8);
  const std::string pid = std::to_string(::getpid());
  const int fd = createUnique(
      m_dirFd, 1000,
      [&](int n) { return head + "-" + pid + (n == 0 ? std::string() : "-" + std::to_string(n)) + tail; }, m_partial);
  if (fd < 0) {
    const int e = errno;
    ::close(m_dirFd);
    m_dirFd = -1;
    if (e == EEXIST)
      ioFailure("cannot create a temporary file for " + path + ": every name is taken");
    ioFailure("cannot create " + getTemporaryPath() + " (" + errorText(e) + ")");
  }
  struct stat st;
  if (fstat(fd, &st) == 0) {
    m_dev = static_cast<unsigned long long>(st.st_dev);
    m_ino = static_cast<unsigned long long>(st.st_ino);
  }
  m_buf = std::make_unique<Buffer>(fd);
  rdbuf(m_buf.get());
}

std::string vpNewFile::getTemporaryPath() const
{
  if (m_path.find('/') == std::string::npos)
    return m_partial;
  return (m_dir == "/" ? m_dir : m_dir + "/") + m_partial;
}

vpNewFile::~vpNewFile()
{
  if (m_buf && !m_committed) { // not committed: the temporary file goes, if it is still the one created
    m_buf->abandon();
    struct stat st;
    if (fstatat(m_dirFd, m_partial.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 &&
        static_cast<unsigned long long>(st.st_dev) == m_dev && static_cast<unsigned long long>(st.st_ino) == m_ino)
      unlinkat(m_dirFd, m_partial.c_str(), 0);
  }
  if (m_dirFd >= 0)
    ::close(m_dirFd);
}

void vpNewFile::commit()
{
  flush();
  const int e = m_buf->closeFile();
  if (e != 0)
    ioFailure("cannot write " + getTemporaryPath() + " (" + errorText(e) + ")");
  // link(2) fails on an existing name (a file or a link planted meanwhile) instead of replacing it; a file system
  // without hard links gets the equivalent rename that never replaces.
  int r = linkat(m_dirFd, m_partial.c_str(), m_dirFd, m_name.c_str(), 0);
  bool linked = r == 0;
  if (r != 0 && (errno == EPERM || errno == EOPNOTSUPP || errno == ENOSYS))
    r = renameat2(m_dirFd, m_partial.c_str(), m_dirFd, m_name.c_str(), RENAME_NOREPLACE);
  if (r != 0) {
    const int le = errno;
    m_committed = le == EEXIST; // the complete file stays under its temporary name
    if (le == EEXIST)
      ioFailure(m_path +
                " was created by someone else while the program wrote it: it is left alone, the complete "
                "output is " +
                getTemporaryPath());
    ioFailure("cannot name " + getTemporaryPath() + " " + m_path + " (" + errorText(le) + ")");
  }
  m_committed = true;
  if (linked)
    unlinkat(m_dirFd, m_partial.c_str(), 0);
}

std::string vpWriteNewUniqueFile(const std::string &dir, const std::string &stem, const std::string &ext,
                                 const void *data, size_t size)
{
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0)
    ioFailure("cannot open the folder \"" + dir + "\" (" + errorText(errno) + ")");
  std::string name;
  const std::string pid = std::to_string(::getpid());
  const int fd = createUnique(
      dfd, 100000, [&](int n) { return stem + "-" + pid + "-" + std::to_string(n) + "." + ext; }, name);
  int e = fd < 0 ? errno : 0;
  ::close(dfd);
  if (e == EEXIST)
    ioFailure("cannot write a new file " + dir + "/" + stem + "-*." + ext + ": every name is taken");
  const std::string path = dir + "/" + name;
  if (fd >= 0 && !writeAll(fd, static_cast<const char *>(data), size))
    e = errno;
  if (fd >= 0 && ::close(fd) != 0 && e == 0)
    e = errno;
  if (e != 0)
    ioFailure("cannot write " + path + " (" + errorText(e) + ")");
  return path;
}
