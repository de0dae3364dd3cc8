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
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <streambuf>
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

/*!
  The content fingerprint of a file the run wrote, "SIZE:FNV1A64" (the size in bytes and the 64-bit FNV-1a hash of
  its bytes, hexadecimal): what tells the next run that the file is still the one it wrote. It detects a file changed
  since (by a user, another program), not a deliberate forgery.
*/
class Fingerprint
{
public:
  void add(const char *data, size_t n)
  {
    for (size_t i = 0; i < n; ++i) {
      m_hash ^= static_cast<unsigned char>(data[i]);
      m_hash *= 1099511628211ull;
    }
    m_size += n;
  }
  std::string text() const
  {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%llu:%016llx", m_size, m_hash);
    return buf;
  }

private:
  unsigned long long m_hash = 14695981039346656037ull;
  unsigned long long m_size = 0;
};

/*!
  Reads the regular file \e name of the folder \e fd (never through a link, never waiting on a FIFO) chunk by chunk
  into consume(data, n); false when it cannot be opened, is not a regular file, is larger than \e maxBytes or a read
  fails.
*/
template <typename Consume>
bool readRegularFile(int fd, const std::string &name, unsigned long long maxBytes, Consume consume)
{
  const int f = openat(fd, name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (f < 0)
    return false;
  struct stat st;
  ssize_t n = -1;
  unsigned long long total = 0;
  if (fstat(f, &st) == 0 && S_ISREG(st.st_mode) && static_cast<unsigned long long>(st.st_size) <= maxBytes) {
    char chunk[65536];
    while ((n = read(f, chunk, sizeof(chunk))) > 0 && (total += static_cast<unsigned long long>(n)) <= maxBytes)
      consume(chunk, static_cast<size_t>(n));
  }
  close(f);
  return n == 0 && total <= maxBytes;
}

//! The fingerprint of the regular file \e name of the folder \e fd; empty when it cannot be read.
inline std::string fileFingerprint(int fd, const std::string &name)
{
  Fingerprint fp;
  const bool read = readRegularFile(fd, name, ~0ull, [&](const char *data, size_t n) { fp.add(data, n); });
  return read ? fp.text() : std::string();
}

/*!
  Creates a new file (mode 0644, never through a link) in the folder \e dirFd under the first free one of the names
  nameFor(0), nameFor(1), ... (at most \e tries); returns its descriptor with \e name set to it, or -1 with errno
  (EEXIST when every name was taken).
*/
template <typename NameFor> int createUnique(int dirFd, int tries, NameFor nameFor, std::string &name)
{
  for (int n = 0; n < tries; ++n) {
    name = nameFor(n);
    const int fd = openat(dirFd, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0 || errno != EEXIST)
      return fd;
  }
  errno = EEXIST;
  return -1;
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
//! The stream buffer of a file the program writes: every write checked (the first error is kept, later writes are
//! dropped), the bytes fingerprinted; closeFile() reports the first error of any write or of the close.
class CheckedBuffer : public std::streambuf
{
public:
  explicit CheckedBuffer(int fd) : m_fd(fd), m_data(1 << 16) { setp(m_data.data(), m_data.data() + m_data.size()); }
  int fd() const { return m_fd; }
  int error() const { return m_errno; }
  //! The fingerprint of the bytes written so far.
  std::string fingerprint() const { return m_fingerprint.text(); }
  //! Writes the buffer out; closes the descriptor (checked). Returns 0, else errno.
  int closeFile()
  {
    if (sync() != 0 && m_errno == 0)
      m_errno = EIO;
    if (m_fd >= 0) {
      if (::close(m_fd) != 0 && m_errno == 0)
        m_errno = errno;
      m_fd = -1;
    }
    return m_errno;
  }
  void abandon()
  {
    if (m_fd >= 0)
      ::close(m_fd);
    m_fd = -1;
  }

protected:
  int_type overflow(int_type c) override
  {
    if (sync() != 0)
      return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override
  {
    const size_t n = static_cast<size_t>(pptr() - pbase());
    if (n == 0)
      return m_errno == 0 ? 0 : -1;
    if (m_errno == 0 && (m_fd < 0 || !writeAll(m_fd, pbase(), n)))
      m_errno = m_fd < 0 ? EBADF : errno;
    m_fingerprint.add(pbase(), n);
    setp(m_data.data(), m_data.data() + m_data.size());
    return m_errno == 0 ? 0 : -1;
  }

private:
  int m_fd;
  int m_errno = 0;
  std::vector<char> m_data;
  Fingerprint m_fingerprint;
};
} // namespace vpOutputFolderIo

#endif
