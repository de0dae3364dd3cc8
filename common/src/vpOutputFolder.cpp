/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpOutputFolder.h>

#include "vpOutputFolderIo.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <dirent.h>
#include <fcntl.h>
#include <map>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

using namespace vpOutputFolderIo;

namespace {
const size_t recordMaxBytes = 64u * 1024u * 1024u;

//! mkdir -p; true when the last component was created by this call.
bool makeDirectories(const std::string &dir)
{
  std::string partial = dir[0] == '/' ? "/" : "";
  size_t start = 0;
  bool created = false;
  while (start <= dir.size()) {
    size_t slash = dir.find('/', start);
    if (slash == std::string::npos)
      slash = dir.size();
    const std::string part = dir.substr(start, slash - start);
    start = slash + 1;
    if (part.empty())
      continue;
    partial += part;
    if (mkdir(partial.c_str(), 0777) == 0)
      created = true;
    else if (errno == EEXIST)
      created = false;
    else
      ioFailure("cannot create output folder \"" + dir + "\" (" + partial + ": " + errorText(errno) + ")");
    partial += '/';
  }
  return created;
}

std::string nowText()
{
  const std::time_t now = std::time(nullptr);
  char when[32] = "";
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::strftime(when, sizeof(when), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return when;
}
} // namespace

// ---------------------------------------------------------------------------------------------------------------
// vpOutputFolder

vpOutputFolder::vpOutputFolder(const std::string &dir, const std::string &program) : m_dir(dir), m_program(program)
{
  if (dir.empty())
    refuse("empty output folder name");
}

vpOutputFolder::vpOutputFolder(vpOutputFolder &&o) noexcept
    : m_dir(std::move(o.m_dir)), m_resolved(std::move(o.m_resolved)), m_program(std::move(o.m_program)), m_fd(o.m_fd),
      m_created(o.m_created), m_prepared(o.m_prepared), m_files(std::move(o.m_files)),
      m_outputs(std::move(o.m_outputs)), m_content(std::move(o.m_content))
{
  o.m_fd = -1;
  o.m_prepared = false;
}

vpOutputFolder::~vpOutputFolder()
{
  if (m_fd >= 0)
    close(m_fd); // releases the lock
}

std::string vpOutputFolder::path(const std::string &name) const
{
  return m_dir + "/" + name;
}

std::string vpOutputFolder::partialName(const std::string &name)
{
  const size_t dot = name.rfind('.');
  if (dot == std::string::npos || dot == 0)
    return name + ".partial";
  return name.substr(0, dot) + ".partial" + name.substr(dot);
}

void vpOutputFolder::prepare()
{
  if (m_fd >= 0)
    ioFailure("output folder \"" + m_dir + "\" is already prepared");
  int fd = open(m_dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0 && errno == ENOENT) {
    m_created = makeDirectories(m_dir);
    fd = open(m_dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  }
  if (fd < 0) {
    if (errno == ENOTDIR)
      refuse("output folder \"" + m_dir + "\" exists and is not a folder");
    ioFailure("cannot open output folder \"" + m_dir + "\" (" + errorText(errno) + ")");
  }
  m_fd = fd;
  char buf[PATH_MAX];
  m_resolved = realpath(m_dir.c_str(), buf) ? std::string(buf) : m_dir;
  if (flock(m_fd, LOCK_EX | LOCK_NB) != 0)
    refuse("output folder \"" + m_dir +
           "\" is in use by another run (it is locked): wait for that run to end or "
           "choose another folder");

  const std::vector<std::string> names = entries(m_fd, m_dir);
  const std::string record = recordName(), recordTmp = partialName(recordName());
  std::vector<std::string> listed;
  if (!names.empty()) {
    const auto firstOther =
        std::find_if(names.begin(), names.end(), [&](const std::string &n) { return n != record && n != recordTmp; });
    const std::string example = firstOther != names.end() ? *firstOther : names.front();
    if (!std::binary_search(names.begin(), names.end(), record))
      refuse("output folder \"" + m_dir + "\" is not empty and holds \"" + example + "\", which no run of " +
             m_program + " recorded (no run record " + record +
             "): choose an empty or new folder, or the folder of a previous run of " + m_program);
    if (!entryKind(m_fd, record).empty())
      refuse("output folder \"" + m_dir + "\": its run record " + record + " is " + entryKind(m_fd, record));
    std::string text;
    if (!readRegularFile(m_fd, record, recordMaxBytes, [&](const char *data, size_t n) { text.append(data, n); }))
      refuse("output folder \"" + m_dir + "\": its run record " + record + " cannot be read");
    std::string program;
    std::map<std::string, std::string> content;
    try {
      const nlohmann::json j = nlohmann::json::parse(text);
      program = j.at("program").get<std::string>();
      if (program == m_program) {
        for (const nlohmann::json &f : j.at("files")) {
          const std::string n = f.get<std::string>();
          if (!plainName(n))
            refuse("output folder \"" + m_dir + "\": its run record " + record + " lists \"" + n +
                   "\", not a file name");
          listed.push_back(n);
        }
        if (j.contains("content"))
          content = j.at("content").get<std::map<std::string, std::string>>();
      }
    } catch (const nlohmann::json::exception &e) {
      refuse("output folder \"" + m_dir + "\": its run record " + record + " is not valid (" + e.what() +
             "): choose an empty or new folder");
    }
    if (program != m_program)
      refuse("output folder \"" + m_dir + "\" holds a run of " + program + ", not of " + m_program +
             ": choose an empty or new folder");
    std::sort(listed.begin(), listed.end());
    for (const std::string &n : names) {
      if (n != record && n != recordTmp && !std::binary_search(listed.begin(), listed.end(), n))
        refuse("output folder \"" + m_dir + "\" holds \"" + n + "\", which the previous run of " + m_program +
               " did not write: move it away or choose another folder");
      const std::string kind = entryKind(m_fd, n);
      if (!kind.empty())
        refuse("output folder \"" + m_dir + "\": \"" + n + "\" is " + kind + ", not a file " + m_program +
               " wrote: remove it or choose another folder");
      // An output (not the marker, not a temporary file) goes only if it still holds what the run wrote.
      const bool scratch = n == record || n == recordTmp || n == incompleteMarker() ||
                           n == partialName(incompleteMarker()) ||
                           std::any_of(listed.begin(), listed.end(),
                                       [&](const std::string &l) { return l != n && partialName(l) == n; });
      if (scratch)
        continue;
      const auto c = content.find(n);
      if (c == content.end())
        refuse("output folder \"" + m_dir + "\": the run record of " + m_program + " does not say what \"" + n +
               "\" held, so it may not be the file that run wrote: move it away or choose another folder");
      if (fileFingerprint(m_fd, n) != c->second)
        refuse("output folder \"" + m_dir + "\" holds \"" + n + "\", changed since the previous run of " + m_program +
               " wrote it: move it away or choose another folder");
    }
    // The previous run's files, and only those; the record last (rewritten just below).
    for (const std::string &n : names)
      if (n != record && unlinkat(m_fd, n.c_str(), 0) != 0)
        ioFailure("cannot remove the previous output \"" + path(n) + "\" (" + errorText(errno) + ")");
  }
  m_prepared = true;
  m_files = {incompleteMarker(), partialName(incompleteMarker())};
  m_content.clear();
  writeRecord();
  writeMarker(m_program + " run started " + nowText() +
              " has not finished: the files here are not a complete result\n");
}

void vpOutputFolder::writeRecord()
{
  nlohmann::ordered_json j;
  j["program"] = m_program;
  j["files"] = m_files;
  j["content"] = m_content;
  writeWhole(recordName(), j.dump(1) + "\n", "the run record " + path(recordName()));
}

void vpOutputFolder::writeMarker(const std::string &text)
{
  writeWhole(incompleteMarker(), text, path(incompleteMarker()));
}

void vpOutputFolder::writeWhole(const std::string &name, const std::string &text, const std::string &what)
{
  const std::string tmp = partialName(name);
  unlinkat(m_fd, tmp.c_str(), 0);
  const int fd = createNew(tmp);
  if (!writeAll(fd, text.data(), text.size()) || close(fd) != 0) {
    const int e = errno;
    unlinkat(m_fd, tmp.c_str(), 0);
    ioFailure("cannot write " + what + " (" + errorText(e) + ")");
  }
  renameInside(tmp, name);
}

void vpOutputFolder::recordContent(const std::string &name, const std::string &fingerprint)
{
  m_content[name] = fingerprint;
  writeRecord();
}

void vpOutputFolder::enter(const std::string &name)
{
  if (!m_prepared)
    ioFailure("output folder \"" + m_dir + "\" is not prepared: cannot write " + name);
  if (!plainName(name) || name == recordName() || name == incompleteMarker())
    ioFailure("\"" + name + "\" is not a valid output file name");
  if (std::find(m_outputs.begin(), m_outputs.end(), name) != m_outputs.end())
    return;
  m_outputs.push_back(name);
  m_files.push_back(name);
  m_files.push_back(partialName(name));
  writeRecord();
}

int vpOutputFolder::createNew(const std::string &name)
{
  const int fd = openat(m_fd, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0)
    ioFailure("cannot create " + path(name) + " (" + errorText(errno) + ")");
  return fd;
}

void vpOutputFolder::renameInside(const std::string &from, const std::string &to)
{
  if (renameat(m_fd, from.c_str(), m_fd, to.c_str()) != 0)
    ioFailure("cannot rename " + path(from) + " to " + path(to) + " (" + errorText(errno) + ")");
}

void vpOutputFolder::expectFiles(const std::vector<std::string> &names)
{
  for (const std::string &n : names)
    enter(n);
}

void vpOutputFolder::finish()
{
  if (!m_prepared)
    return;
  for (const std::string &n : m_outputs) {
    const std::string kind = exists(m_fd, n) ? entryKind(m_fd, n) : std::string("missing");
    if (!kind.empty())
      ioFailure(path(n) + " is " + kind + ": the run is not complete");
    if (exists(m_fd, partialName(n)))
      ioFailure(path(partialName(n)) + " is left over: the run is not complete");
    if (m_content.find(n) == m_content.end()) // written by another process (a plotting script)
      m_content[n] = fileFingerprint(m_fd, n);
  }
  writeRecord();
  if (unlinkat(m_fd, incompleteMarker(), 0) != 0)
    ioFailure("cannot remove " + path(incompleteMarker()) + " (" + errorText(errno) + ")");
  m_prepared = false;
}

void vpOutputFolder::fail(const std::string &reason) noexcept
{
  if (!m_prepared || m_fd < 0)
    return;
  m_prepared = false;
  try {
    bool outputLeft = false;
    for (const std::string &n : m_outputs) {
      unlinkat(m_fd, partialName(n).c_str(), 0);
      outputLeft = outputLeft || exists(m_fd, n);
    }
    if (m_created && !outputLeft) { // nothing of this run is worth keeping in the folder it created
      unlinkat(m_fd, incompleteMarker(), 0);
      unlinkat(m_fd, partialName(incompleteMarker()).c_str(), 0);
      unlinkat(m_fd, recordName(), 0);
      unlinkat(m_fd, partialName(recordName()).c_str(), 0);
      if (entries(m_fd, m_dir).empty())
        rmdir(m_resolved.c_str());
      return;
    }
    // Appended in place: a few bytes at the end of a small file still fit when the disk is full.
    const std::string line = m_program + " failed: " + reason + "\n";
    const int fd = openat(m_fd, incompleteMarker(), O_WRONLY | O_APPEND | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    struct stat st;
    const bool appended =
        fd >= 0 && fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && writeAll(fd, line.data(), line.size());
    if (fd >= 0)
      close(fd);
    if (!appended)
      writeMarker(line);
  } catch (...) {
  }
}
