/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpNewFile.h
  \brief A single output file named by the user (a benchmark report, a per-frame table): only ever a new file,
  written under a temporary name and given its name when complete, never over an existing name.
*/
#ifndef VP_NEW_FILE_H
#define VP_NEW_FILE_H

#include <cstddef>
#include <memory>
#include <ostream>
#include <string>

#include <visp3/common_app/vpOutputFolder.h>

/*!
  \class vpNewFile
  \brief One output file at a path, written as a stream.

  The constructor refuses (vpOutputFolderRefused, naming the file) a name that exists, whatever it is (a file, a
  symbolic link, even a dangling one, a folder), a folder that does not exist, and a path that names no file; the
  folder itself may be given through a link. It then creates the temporary file `stem.partial-PID.ext` next to it,
  new (O_CREAT|O_EXCL|O_NOFOLLOW, mode 0644). Every write is checked; commit() closes the file (checked) and gives it
  its name with link(2), which never replaces an existing name, then removes the temporary name. Destroyed without
  commit(), the temporary file is removed: an interrupted or failed run leaves no file under the name.
*/
class vpNewFile : public std::ostream
{
public:
  //! \exception vpOutputFolderRefused when the name is taken or its folder is missing; vpException::ioError when
  //! the temporary file cannot be created.
  explicit vpNewFile(const std::string &path);
  ~vpNewFile() override;
  vpNewFile(const vpNewFile &) = delete;
  vpNewFile &operator=(const vpNewFile &) = delete;

  //! The path as given.
  const std::string &getPath() const { return m_path; }
  //! The path of the temporary file.
  std::string getTemporaryPath() const;
  /*!
    Closes the file and gives it its name. \exception vpException::ioError with the system's reason when a write or
    the close failed (the temporary file is removed), or when the name was taken while the file was written (the
    complete file is then kept under its temporary name, which the message gives).
  */
  void commit();

private:
  class Buffer;
  std::string m_path, m_dir, m_name, m_partial;
  int m_dirFd = -1;
  unsigned long long m_dev = 0, m_ino = 0;
  std::unique_ptr<Buffer> m_buf;
  bool m_committed = false;
};

/*!
  Writes \e size bytes of \e data to a new file `dir/stem-PID-N.ext`, N the first number whose name is free
  (O_CREAT|O_EXCL|O_NOFOLLOW, mode 0644: an existing file or a link of that name is never touched), and returns its
  path. Only system calls: usable on a failure path (a fuzzing finding before abort()).
  \exception vpException::ioError with the reason.
*/
std::string vpWriteNewUniqueFile(const std::string &dir, const std::string &stem, const std::string &ext,
                                 const void *data, size_t size);

#endif
