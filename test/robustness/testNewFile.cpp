/*
 * The single output files of the programs (vpNewFile: benchmark reports, per-frame tables) and the new files of a
 * fuzzing finding (vpWriteNewUniqueFile): never over an existing name, never through a link, a name only when
 * complete; and the exact bytes of an input (vpReadInputBytes). Checked against the file system: contents, inodes and
 * link targets before and after.
 */
#include <visp3/common_app/vpInputFile.h>
#include <visp3/common_app/vpNewFile.h>

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

namespace {
class NewFile : public ::testing::Test
{
protected:
  void SetUp() override
  {
    char tmpl[] = "/tmp/vispnmpc-newfile-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    m_dir = tmpl;
  }
  void TearDown() override
  {
    for (const std::string &n : names())
      std::remove((m_dir + "/" + n).c_str());
    rmdir(m_dir.c_str());
  }
  std::string path(const std::string &n) const { return m_dir + "/" + n; }
  void put(const std::string &n, const std::string &text) const { std::ofstream(path(n), std::ios::binary) << text; }
  std::string content(const std::string &n) const
  {
    std::ifstream f(path(n), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  ino_t inode(const std::string &n) const
  {
    struct stat st;
    return lstat(path(n).c_str(), &st) == 0 ? st.st_ino : 0;
  }
  std::string linkTarget(const std::string &n) const
  {
    char buf[4096];
    const ssize_t k = readlink(path(n).c_str(), buf, sizeof(buf));
    return k < 0 ? std::string() : std::string(buf, static_cast<size_t>(k));
  }
  std::set<std::string> names() const
  {
    std::set<std::string> out;
    if (DIR *d = opendir(m_dir.c_str())) {
      while (const dirent *e = readdir(d))
        if (std::string(e->d_name) != "." && std::string(e->d_name) != "..")
          out.insert(e->d_name);
      closedir(d);
    }
    return out;
  }
  std::string m_dir;
};

TEST_F(NewFile, UniqueFileNeverReplacesAnExistingNameNorFollowsALink)
{
  const std::string pid = std::to_string(getpid());
  put("fuzz-finding-" + pid + "-0.bin", "user");
  put("target.txt", "secret");
  ASSERT_EQ(symlink(path("target.txt").c_str(), path("fuzz-finding-" + pid + "-1.bin").c_str()), 0);
  const ino_t userInode = inode("fuzz-finding-" + pid + "-0.bin");

  const std::string a = vpWriteNewUniqueFile(m_dir, "fuzz-finding", "bin", "abc", 3);
  const std::string b = vpWriteNewUniqueFile(m_dir, "fuzz-finding", "bin", "\0\1", 2);
  EXPECT_EQ(a, path("fuzz-finding-" + pid + "-2.bin"));
  EXPECT_EQ(b, path("fuzz-finding-" + pid + "-3.bin"));
  EXPECT_EQ(content("fuzz-finding-" + pid + "-2.bin"), "abc");
  EXPECT_EQ(content("fuzz-finding-" + pid + "-3.bin"), std::string("\0\1", 2));
  EXPECT_EQ(content("fuzz-finding-" + pid + "-0.bin"), "user");
  EXPECT_EQ(inode("fuzz-finding-" + pid + "-0.bin"), userInode);
  EXPECT_EQ(linkTarget("fuzz-finding-" + pid + "-1.bin"), path("target.txt"));
  EXPECT_EQ(content("target.txt"), "secret");
  EXPECT_THROW(vpWriteNewUniqueFile(path("missing"), "fuzz-finding", "bin", "x", 1), vpException);
}

TEST_F(NewFile, RefusesAnExistingNameALinkAFolderAndAMissingFolder)
{
  put("report.json", "{\"mine\": 1}");
  put("target.txt", "secret");
  ASSERT_EQ(symlink(path("target.txt").c_str(), path("link.json").c_str()), 0);
  ASSERT_EQ(symlink(path("absent.json").c_str(), path("dangling.json").c_str()), 0);
  ASSERT_EQ(mkdir(path("folder.json").c_str(), 0755), 0);
  const std::set<std::string> before = names();
  const ino_t reportInode = inode("report.json");
  for (const char *n : {"report.json", "link.json", "dangling.json", "folder.json", "missing/r.json", "folder.json/"})
    EXPECT_THROW(vpNewFile f(path(n)), vpOutputFolderRefused) << n;
  EXPECT_EQ(names(), before);
  EXPECT_EQ(content("report.json"), "{\"mine\": 1}");
  EXPECT_EQ(inode("report.json"), reportInode);
  EXPECT_EQ(content("target.txt"), "secret");
  EXPECT_EQ(linkTarget("dangling.json"), path("absent.json"));
  rmdir(path("folder.json").c_str());
}

TEST_F(NewFile, TakesItsNameOnlyWhenComplete)
{
  {
    vpNewFile f(path("r.json"));
    f << "{\"complete\": true}";
    EXPECT_EQ(names(), std::set<std::string>({"r.partial-" + std::to_string(getpid()) + ".json"}));
    f.commit();
  }
  EXPECT_EQ(names(), std::set<std::string>({"r.json"}));
  EXPECT_EQ(content("r.json"), "{\"complete\": true}");
  struct stat st;
  ASSERT_EQ(lstat(path("r.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0022, 0u); // 0644 at most
  {                                 // destroyed without commit (an exception, an interrupted benchmark): nothing stays
    vpNewFile f(path("s.json"));
    f << "half";
  }
  EXPECT_EQ(names(), std::set<std::string>({"r.json"}));
}

TEST_F(NewFile, NeverReplacesANameTakenWhileItWasWritten)
{
  vpNewFile f(path("r.json"));
  const std::string partial = f.getTemporaryPath();
  f << "report";
  put("r.json", "user");
  EXPECT_THROW(f.commit(), vpException);
  EXPECT_EQ(content("r.json"), "user");
  std::ifstream kept(partial, std::ios::binary); // the complete output stays under its temporary name
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), std::istreambuf_iterator<char>()), "report");
}

TEST_F(NewFile, AWriteErrorLeavesNoFile)
{
  struct rlimit old;
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  void (*oldHandler)(int) = std::signal(SIGXFSZ, SIG_IGN);
  bool threw = false;
  {
    vpNewFile f(path("big.csv"));
    struct rlimit small = old;
    small.rlim_cur = 1000;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    f << std::string(200000, 'x');
    try {
      f.commit();
    } catch (const vpException &e) {
      threw = std::string(e.getStringMessage()).find("big.partial") != std::string::npos;
    }
    setrlimit(RLIMIT_FSIZE, &old);
  }
  std::signal(SIGXFSZ, oldHandler);
  EXPECT_TRUE(threw);
  EXPECT_TRUE(names().empty());
}

TEST_F(NewFile, InputBytesAreExact)
{
  put("bom.bin", "\xEF\xBB\xBFtext");
  EXPECT_EQ(vpReadInputBytes(path("bom.bin")), "\xEF\xBB\xBFtext");
  EXPECT_EQ(vpReadInputFile(path("bom.bin")), "text");
  ASSERT_EQ(mkfifo(path("fifo").c_str(), 0600), 0);
  EXPECT_THROW(vpReadInputBytes(path("fifo")), vpException);
  EXPECT_THROW(vpReadInputBytes("/dev/zero"), vpException);
  EXPECT_THROW(vpReadInputBytes(m_dir), vpException);
}
} // namespace
