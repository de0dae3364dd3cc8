/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpInputFile.h
  \brief The input files of the programs: checked to be regular files of bounded size before they are read, and their
  numbers parsed strictly. Header-only, so that the library readers (vpAprilTagSequence) use the same rules.
*/
#ifndef VP_INPUT_FILE_H
#define VP_INPUT_FILE_H

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <visp3/core/vpException.h>

//! Default size cap of an input file read whole (states.csv, sequence.json, runs.csv, shard.json, camera XML).
static const size_t vpInputFileMaxBytes = 256u * 1024u * 1024u;

/*!
  Strict number: \e text must be entirely one number as the programs write them ("1.5", "-2e-3", "nan", "inf"): no
  leading or trailing characters (spaces, "1.5abc", "0,5" with a decimal comma), no hexadecimal. \return false when
  \e text is not such a number; \e x is then unchanged.
*/
inline bool vpStrictNumber(const std::string &text, double &x)
{
  if (text.empty() || text.size() > 64)
    return false;
  for (const char c : text)
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E' || c == 'n' || c == 'a' ||
          c == 'i' || c == 'f' || c == 'N' || c == 'A' || c == 'I' || c == 'F'))
      return false;
  const char *begin = text.c_str();
  char *end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0')
    return false;
  x = v;
  return true;
}

namespace vpInputFileDetail {
inline const char *kindOf(mode_t m)
{
  if (S_ISDIR(m))
    return "a folder";
  if (S_ISFIFO(m))
    return "a FIFO";
  if (S_ISCHR(m))
    return "a character device";
  if (S_ISBLK(m))
    return "a block device";
  if (S_ISSOCK(m))
    return "a socket";
  return "not a regular file";
}

//! Opens \e path for reading without blocking (a FIFO would block open() and read()), checks it is a regular file of
//! at most \e maxBytes; returns the descriptor (O_CLOEXEC) and its size.
inline int openChecked(const std::string &path, size_t maxBytes, size_t &size)
{
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0)
    throw vpException(vpException::ioError, "cannot read %s (%s)", path.c_str(), std::strerror(errno));
  struct stat st;
  if (fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw vpException(vpException::ioError, "cannot read %s (%s)", path.c_str(), std::strerror(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw vpException(vpException::ioError, "%s is %s: an input must be a regular file", path.c_str(),
                      kindOf(st.st_mode));
  }
  if (st.st_size < 0 || static_cast<unsigned long long>(st.st_size) > maxBytes) {
    ::close(fd);
    throw vpException(vpException::ioError, "%s is %lld bytes, more than the %zu bytes an input may have", path.c_str(),
                      static_cast<long long>(st.st_size), maxBytes);
  }
  size = static_cast<size_t>(st.st_size);
  return fd;
}
} // namespace vpInputFileDetail

/*!
  Checks that \e path is a regular file (a symbolic link to one is accepted) of at most \e maxBytes, without
  blocking on a FIFO or reading a device; for files a library reader opens itself (camera XML, images).
  \exception vpException::ioError naming the file and what it is.
*/
inline void vpCheckInputFile(const std::string &path, size_t maxBytes = vpInputFileMaxBytes)
{
  size_t size = 0;
  ::close(vpInputFileDetail::openChecked(path, maxBytes, size));
}

/*!
  The bytes of the regular file \e path (vpCheckInputFile() rules), read whole and unchanged.
  \exception vpException::ioError naming the file.
*/
inline std::string vpReadInputBytes(const std::string &path, size_t maxBytes = vpInputFileMaxBytes)
{
  size_t size = 0;
  const int fd = vpInputFileDetail::openChecked(path, maxBytes, size);
  std::string text;
  text.reserve(size);
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw vpException(vpException::ioError, "cannot read %s (%s)", path.c_str(), std::strerror(e));
    }
    if (n == 0)
      break;
    text.append(buf, static_cast<size_t>(n));
    if (text.size() > maxBytes) { // the file grew while being read
      ::close(fd);
      throw vpException(vpException::ioError, "%s grows beyond the %zu bytes an input may have", path.c_str(),
                        maxBytes);
    }
  }
  ::close(fd);
  return text;
}

/*!
  The content of the regular file \e path (vpCheckInputFile() rules), read whole; a UTF-8 byte order mark at its
  start is dropped. \exception vpException::ioError naming the file.
*/
inline std::string vpReadInputFile(const std::string &path, size_t maxBytes = vpInputFileMaxBytes)
{
  std::string text = vpReadInputBytes(path, maxBytes);
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0)
    text.erase(0, 3);
  return text;
}

/*!
  Checks a camera XML file (vpXmlParserCamera) before the parser reads it: a regular file of bounded size whose
  numbers (<px>188</px>, ...) are strict numbers (vpStrictNumber()): the parser would read "188,5" as 188.
  \exception vpException::ioError naming the file and the element.
*/
inline void vpCheckCameraXml(const std::string &path)
{
  const std::string text = vpReadInputFile(path, 16u * 1024u * 1024u);
  for (const char *tag : {"image_width", "image_height", "px", "py", "u0", "v0", "kud", "kdu", "subsampling_width",
                          "subsampling_height"}) {
    const std::string open = std::string("<") + tag + ">", close = std::string("</") + tag + ">";
    for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
      const size_t b = at + open.size(), e = text.find(close, b);
      if (e == std::string::npos)
        break;
      std::string v = text.substr(b, e - b);
      const size_t first = v.find_first_not_of(" \t\r\n"), last = v.find_last_not_of(" \t\r\n");
      v = first == std::string::npos ? std::string() : v.substr(first, last - first + 1);
      double x = 0;
      if (!vpStrictNumber(v, x))
        throw vpException(vpException::ioError, "%s: <%s> is \"%s\", not a number", path.c_str(), tag, v.c_str());
    }
  }
}

#endif
