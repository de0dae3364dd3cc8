/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpOutputFolder.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <dirent.h>
#include <fnmatch.h>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include <visp3/core/vpException.h>

namespace {
std::vector<std::string> entries(const std::string &dir)
{
  std::vector<std::string> names;
  DIR *d = opendir(dir.c_str());
  if (!d)
    throw vpException(vpException::ioError, "output folder \"%s\" cannot be read (%s)", dir.c_str(),
                      std::strerror(errno));
  while (const dirent *e = readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..")
      names.push_back(n);
  }
  closedir(d);
  return names;
}

bool isRegularFile(const std::string &path)
{
  struct stat st;
  return lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool makeDirectories(const std::string &dir)
{
  std::string partial;
  std::istringstream parts(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/')
    partial = "/";
  while (std::getline(parts, part, '/')) {
    if (part.empty())
      continue;
    partial += part;
    if (mkdir(partial.c_str(), 0777) != 0 && errno != EEXIST)
      return false;
    partial += '/';
  }
  struct stat st;
  return stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
} // namespace

vpOutputFolder::vpOutputFolder(const std::string &dir, const std::string &program,
                               const std::vector<std::string> &outputs, const std::string &identityFile)
    : m_dir(dir), m_program(program), m_outputs(outputs), m_identity(identityFile)
{
  if (dir.empty())
    throw vpException(vpException::badValue, "empty output folder name");
  m_outputs.push_back(incompleteMarker());
}

bool vpOutputFolder::owned(const std::string &entry) const
{
  if (isPartial(entry))
    return true;
  for (const std::string &p : m_outputs)
    if (fnmatch(p.c_str(), entry.c_str(), FNM_PERIOD) == 0)
      return true;
  return false;
}

std::string vpOutputFolder::path(const std::string &name) const
{
  return m_dir + "/" + name;
}

std::string vpOutputFolder::partialPath(const std::string &name) const
{
  // stem.partial.ext keeps the extension, which image writers use to choose the format.
  const size_t dot = name.rfind('.');
  if (dot == std::string::npos || dot == 0)
    return path(name) + ".partial";
  return path(name.substr(0, dot) + ".partial" + name.substr(dot));
}

bool vpOutputFolder::isPartial(const std::string &entry)
{
  return fnmatch("*.partial", entry.c_str(), FNM_PERIOD) == 0 || fnmatch("*.partial.*", entry.c_str(), FNM_PERIOD) == 0;
}

void vpOutputFolder::prepare()
{
  struct stat st;
  if (stat(m_dir.c_str(), &st) != 0) {
    if (!makeDirectories(m_dir))
      throw vpException(vpException::ioError, "cannot create output folder \"%s\" (%s)", m_dir.c_str(),
                        std::strerror(errno));
    m_created = true;
  } else {
    if (!S_ISDIR(st.st_mode))
      throw vpException(vpException::ioError, "output folder \"%s\" exists and is not a folder", m_dir.c_str());
    const std::vector<std::string> names = entries(m_dir);
    for (const std::string &n : names) {
      if (!owned(n) || !isRegularFile(path(n)))
        throw vpException(vpException::ioError,
                          "output folder \"%s\" is not empty and \"%s\" is not an output of %s: choose an empty or "
                          "new folder, or one that holds only a previous run of %s",
                          m_dir.c_str(), n.c_str(), m_program.c_str(), m_program.c_str());
    }
    if (!m_identity.empty() && isRegularFile(path(m_identity))) {
      std::ifstream f(path(m_identity));
      std::stringstream ss;
      ss << f.rdbuf();
      if (ss.str().find("\"program\": \"" + m_program + "\"") == std::string::npos)
        throw vpException(vpException::ioError,
                          "output folder \"%s\" holds a %s that %s did not write: choose an empty or new folder",
                          m_dir.c_str(), m_identity.c_str(), m_program.c_str());
    }
    for (const std::string &n : names)
      if (std::remove(path(n).c_str()) != 0)
        throw vpException(vpException::ioError, "cannot remove the previous output \"%s\" (%s)", path(n).c_str(),
                          std::strerror(errno));
  }
  std::ofstream marker(path(incompleteMarker()));
  const std::time_t now = std::time(nullptr);
  char when[32] = "";
  std::strftime(when, sizeof(when), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  marker << m_program << " run started " << when << " has not finished: the files here are not a complete result\n";
  if (!marker)
    throw vpException(vpException::ioError, "cannot write in output folder \"%s\"", m_dir.c_str());
  m_prepared = true;
}

void vpOutputFolder::commit(const std::string &name)
{
  if (std::rename(partialPath(name).c_str(), path(name).c_str()) != 0)
    throw vpException(vpException::ioError, "cannot rename %s to %s (%s)", partialPath(name).c_str(),
                      path(name).c_str(), std::strerror(errno));
}

void vpOutputFolder::writeFile(const std::string &name, const std::string &content)
{
  {
    std::ofstream f(partialPath(name), std::ios::binary);
    f << content;
    f.flush();
    if (!f)
      throw vpException(vpException::ioError, "cannot write %s", partialPath(name).c_str());
  }
  commit(name);
}

void vpOutputFolder::finish()
{
  if (m_prepared && std::remove(path(incompleteMarker()).c_str()) != 0)
    throw vpException(vpException::ioError, "cannot remove %s (%s)", path(incompleteMarker()).c_str(),
                      std::strerror(errno));
  m_prepared = false;
}

void vpOutputFolder::fail(const std::string &reason) noexcept
{
  if (!m_prepared)
    return;
  try {
    bool onlyMarker = true;
    for (const std::string &n : entries(m_dir)) {
      if (isPartial(n))
        std::remove(path(n).c_str());
      else if (n != incompleteMarker())
        onlyMarker = false;
    }
    if (m_created && onlyMarker) {
      std::remove(path(incompleteMarker()).c_str());
      rmdir(m_dir.c_str());
    } else {
      std::ofstream marker(path(incompleteMarker()), std::ios::app);
      marker << m_program << " failed: " << reason << "\n";
    }
  } catch (...) {
  }
  m_prepared = false;
}
