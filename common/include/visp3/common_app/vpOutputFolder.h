/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpOutputFolder.h
  \brief The output-folder policy of every program: a folder is reused only when the run record of the same program
  says what is in it, one run at a time, and every file is created new, checked and renamed into place.
*/
#ifndef VP_OUTPUT_FOLDER_H
#define VP_OUTPUT_FOLDER_H

#include <map>
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

#include <visp3/core/vpException.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>

/*!
  \class vpOutputFolderRefused
  \brief The output folder or file cannot be used (the folder holds something this program did not write, another
  run uses it, a link is planted in it; an output file's name is taken, vpNewFile): the programs exit with status 2,
  as for any other bad command-line value, and the folder or file is left as it was.
*/
class vpOutputFolderRefused : public vpException
{
public:
  explicit vpOutputFolderRefused(const std::string &msg) : vpException(vpException::badValue, msg) {}
};

class vpOutputFolder;

//! The output-folder policy in a few lines, for the -h of every program.
inline const char *vpOutputFolderHelp()
{
  return "Output folder: created if needed and locked while the run writes it (a second run into it is refused).\n"
         "An existing folder must be empty or hold a previous run of this same program: its run record\n"
         ".vispnmpc-run.json (written first, listing every file the run writes and what each holds) and only the\n"
         "files it lists, unchanged since, which are then removed. Anything else (a file the record does not list, a\n"
         "file edited since, a link, another program's record, a folder without one) is refused with exit status 2\n"
         "and left untouched. The folder may be given through a\n"
         "symbolic link (resolved once); links inside it are never followed. Files are created new under a\n"
         "temporary name and renamed when written and checked; INCOMPLETE stays (with the reason of a failure)\n"
         "until every file is in place. A failed run removes a folder it created when nothing else is left.\n";
}

/*!
  \class vpOutputFile
  \brief One output file, written as a stream: created new (O_CREAT|O_EXCL|O_NOFOLLOW) in the folder under a
  temporary name (vpOutputFolder::partialName()), every write checked; commit() closes it (checked) and renames it to
  its name. Destroyed without commit() (an exception), the temporary file is removed: no truncated file ever has the
  final name.
*/
class vpOutputFile : public std::ostream
{
public:
  vpOutputFile(vpOutputFolder &folder, const std::string &name);
  ~vpOutputFile() override;
  vpOutputFile(const vpOutputFile &) = delete;
  vpOutputFile &operator=(const vpOutputFile &) = delete;
  //! Flushes and closes the file and renames it into place. \exception vpException::ioError with the system's reason
  //! (e.g. "No space left on device") when any write or the close failed.
  void commit();

private:
  class Buffer;
  vpOutputFolder &m_folder;
  std::string m_name;
  std::unique_ptr<Buffer> m_buf;
};

/*!
  \class vpOutputFolder
  \brief Output folder of one program run (the policy of README.md, "Output folders").

  - prepare() opens the folder once (a symbolic link given as the folder is resolved once, when the run starts; no
    link inside the folder is ever followed), creating it when it does not exist, and locks it (flock): a second run
    into the same folder is refused while the first one runs. The folder must be empty, or carry the run record
    recordName() of \e the \e same program and nothing but the files that record lists (a previous run, complete or
    not): those files, and only those, are then removed, and only if each still holds what the run wrote (its size
    and hash, recorded before the file took its name). Anything else (a file or folder the record does not list, a
    file changed since the run wrote it, a symbolic link, another program's record, files of a run without a
    record) refuses the folder with vpOutputFolderRefused, naming the folder and the entry, and leaves it
    byte-identical.
  - The run record is written first; every file is entered in it before it is created (so that a killed run's files
    are known to the next run). The marker `INCOMPLETE` is written next and stays until finish().
  - Files are written with vpOutputFile, writeFile() or writeImage(): new, under a temporary name, checked, renamed.
  - expectFiles() enters the files another process (a plotting script) writes; finish() checks them.
  - finish() checks that every file of the run is in place, then removes `INCOMPLETE`: only then is the run
    complete. fail() writes the reason into `INCOMPLETE` and removes the temporary files; a folder prepare() created
    is removed when nothing else is left.
*/
class vpOutputFolder
{
public:
  //! Name of the marker of an unfinished run.
  static const char *incompleteMarker() { return "INCOMPLETE"; }
  //! Name of the run record (JSON: program, files, content: the size and FNV-1a hash of each file written).
  static const char *recordName() { return ".vispnmpc-run.json"; }

  vpOutputFolder(const std::string &dir, const std::string &program);
  ~vpOutputFolder();
  vpOutputFolder(const vpOutputFolder &) = delete;
  vpOutputFolder &operator=(const vpOutputFolder &) = delete;
  vpOutputFolder(vpOutputFolder &&other) noexcept;

  /*!
    Opens, checks and locks the folder (see the class description), writes the run record and `INCOMPLETE`.
    \exception vpOutputFolderRefused naming the folder and the offending entry; vpException::ioError when the folder
    cannot be created or written.
  */
  void prepare();
  //! The folder as given (for messages).
  const std::string &getDirectory() const { return m_dir; }
  //! The folder's resolved path (absolute, no link), valid after prepare(): what a plotting script is given.
  const std::string &getResolvedDirectory() const { return m_resolved; }
  //! DIR/name.
  std::string path(const std::string &name) const;
  //! The temporary name of \e name: stem.partial.ext for stem.ext (the extension stays last), name.partial otherwise.
  static std::string partialName(const std::string &name);
  //! Writes \e content as file \e name (vpOutputFile). \exception vpException::ioError
  void writeFile(const std::string &name, const std::string &content);
  //! Writes \e I as the PNG file \e name, encoded in memory and written like writeFile(). \exception vpException
  void writeImage(const std::string &name, const vpImage<vpRGBa> &I);
  void writeImage(const std::string &name, const vpImage<unsigned char> &I, int pngCompression = 3);
  //! Enters the files \e names (and their temporary names) that another process writes into the folder.
  void expectFiles(const std::vector<std::string> &names);
  //! The run is complete: every file entered is there (else vpException::ioError), `INCOMPLETE` is removed.
  void finish();
  //! The run failed: writes \e reason into `INCOMPLETE`, removes temporary files, removes a folder prepare() created
  //! if nothing else is left. Never throws.
  void fail(const std::string &reason) noexcept;

private:
  friend class vpOutputFile;
  //! Enters \e name (and its temporary name) in the run record before it is created.
  void enter(const std::string &name);
  //! Records the content fingerprint of the output \e name (before it is renamed into place).
  void recordContent(const std::string &name, const std::string &fingerprint);
  //! Creates \e name new in the folder (O_CREAT|O_EXCL|O_NOFOLLOW): a file descriptor. \exception vpException
  int createNew(const std::string &name);
  //! Renames \e from to \e to inside the folder. \exception vpException::ioError
  void renameInside(const std::string &from, const std::string &to);
  void writeRecord();
  void writeMarker(const std::string &text);
  //! Writes \e text as the whole of \e name: created new under its temporary name, then renamed into place.
  //! \exception vpException::ioError "cannot write <what> (<reason>)"
  void writeWhole(const std::string &name, const std::string &text, const std::string &what);

  std::string m_dir;
  std::string m_resolved;
  std::string m_program;
  int m_fd = -1;
  bool m_created = false;
  bool m_prepared = false;
  std::vector<std::string> m_files;             //!< every file of the run (final and temporary names), in the record
  std::vector<std::string> m_outputs;           //!< the final names, checked by finish()
  std::map<std::string, std::string> m_content; //!< final name -> content fingerprint, in the record
};

/*!
  Prepares \e folder, runs \e body (which writes the outputs) and finishes the folder (the INCOMPLETE marker goes); on
  an exception the folder is marked failed (vpOutputFolder::fail()) and the exception goes on.
*/
template <typename Body> void vpWriteOutputs(vpOutputFolder &folder, Body body)
{
  folder.prepare();
  try {
    body();
  } catch (const vpException &e) {
    folder.fail(e.getStringMessage());
    throw;
  } catch (const std::exception &e) {
    folder.fail(e.what());
    throw;
  }
  folder.finish();
}

#endif
