/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpOutputFolder.h
  \brief The output-folder policy of the programs: refuse a folder that holds anything but a previous run of the same
  program, replace files atomically, and mark a run that did not finish.
*/
#ifndef VP_OUTPUT_FOLDER_H
#define VP_OUTPUT_FOLDER_H

#include <string>
#include <vector>

/*!
  \class vpOutputFolder
  \brief Output folder of one program run.

  - prepare(): creates the folder, or accepts an existing one when it is empty or when every entry in it is a file
    this program writes (the \e outputs patterns, fnmatch syntax): a previous run of the same program, whose files are
    then deleted so that no stale result (e.g. a PNG of a longer earlier run) stays beside the new ones. Anything else
    (another program's files, a subfolder, a file of the user) makes prepare() throw, naming the folder and the entry.
    When \e identityFile is given and exists, it must contain `"program": "<program>"` (two programs writing the same
    file names are told apart). prepare() then writes the marker file `INCOMPLETE`.
  - Files are written under a partial name (partialPath()) and renamed by commit(), so that a reader never sees a
    half-written `NAME`; writeFile() does both.
  - finish() removes `INCOMPLETE`: a folder that still has it holds an interrupted or failed run.
  - fail() records why in `INCOMPLETE` and deletes the partial files; a folder prepare() created is removed when
    nothing but the marker is left.
*/
class vpOutputFolder
{
public:
  //! Name of the marker of an unfinished run.
  static const char *incompleteMarker() { return "INCOMPLETE"; }

  vpOutputFolder(const std::string &dir, const std::string &program, const std::vector<std::string> &outputs,
                 const std::string &identityFile = std::string());

  /*!
    Creates or checks the folder (see the class description) and writes the `INCOMPLETE` marker.
    \exception vpException::ioError naming the folder and the offending entry.
  */
  void prepare();
  //! DIR/name.
  std::string path(const std::string &name) const;
  //! Where \e name is written before commit(): DIR/stem.partial.ext for stem.ext (the extension stays last, image
  //! writers choose the format from it), DIR/name.partial without extension.
  std::string partialPath(const std::string &name) const;
  //! Renames partialPath(name) to DIR/name (atomic within the folder). \exception vpException::ioError
  void commit(const std::string &name);
  //! Writes \e content to partialPath(name) and commits it. \exception vpException::ioError
  void writeFile(const std::string &name, const std::string &content);
  //! The run is complete: removes the `INCOMPLETE` marker.
  void finish();
  //! The run failed: writes \e reason into the marker, deletes partial files, removes a folder prepare() created if
  //! only the marker is left. Never throws.
  void fail(const std::string &reason) noexcept;

  const std::string &getDirectory() const { return m_dir; }

private:
  static bool isPartial(const std::string &entry);
  bool owned(const std::string &entry) const;

  std::string m_dir;
  std::string m_program;
  std::vector<std::string> m_outputs;
  std::string m_identity;
  bool m_created = false;
  bool m_prepared = false;
};

#endif
