/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
// vpAprilTagSequence reads states.csv columns by name: reordering the columns or adding one changes no state.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include <visp3/apriltag/vpAprilTagSequence.h>
#include <visp3/core/vpException.h>

#ifndef VISPNMPC_DATA_DIR
#error "VISPNMPC_DATA_DIR must name the data/ folder"
#endif

namespace {
std::string read(const std::string &path)
{
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<std::string> split(const std::string &line)
{
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');)
    cells.push_back(c);
  return cells;
}

// A copy of data/gate whose states.csv has v_x moved to the last column and a column "note" inserted after time.
std::string reorderedCopy()
{
  char tmpl[] = "/tmp/test-sequence-XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  const std::string src = std::string(VISPNMPC_DATA_DIR) + "/gate/";
  std::ofstream(dir + "/camera.xml") << read(src + "camera.xml");
  std::ofstream(dir + "/sequence.json") << read(src + "sequence.json");
  std::stringstream in(read(src + "states.csv"));
  std::ofstream out(dir + "/states.csv");
  bool header = true;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> c = split(line);
    const std::string vx = c[2];
    c.erase(c.begin() + 2);
    c.push_back(vx);
    c.insert(c.begin() + 2, header ? "note" : "0");
    header = false;
    for (size_t i = 0; i < c.size(); ++i)
      out << (i ? "," : "") << c[i];
    out << "\n";
  }
  return dir;
}
} // namespace

TEST(vpAprilTagSequence, ColumnsAreFoundByName)
{
  const vpAprilTagSequence original(std::string(VISPNMPC_DATA_DIR) + "/gate");
  const std::string dir = reorderedCopy();
  const vpAprilTagSequence moved(dir);
  ASSERT_EQ(original.getNbFrames(), moved.getNbFrames());
  for (unsigned int k = 0; k < original.getNbFrames(); ++k) {
    const vpAprilTagSequence::vpFrameState &a = original.getState(k), &b = moved.getState(k);
    EXPECT_EQ(a.time, b.time) << "frame " << k;
    for (unsigned int i = 0; i < 3; ++i) {
      EXPECT_EQ(a.v_W[i], b.v_W[i]) << "frame " << k;
      EXPECT_EQ(a.w_B[i], b.w_B[i]) << "frame " << k;
    }
    for (unsigned int i = 0; i < 4; ++i)
      EXPECT_EQ(a.q_WB[i], b.q_WB[i]) << "frame " << k;
    EXPECT_EQ(a.valid, b.valid);
  }
  for (const char *f : {"camera.xml", "sequence.json", "states.csv"})
    std::remove((dir + "/" + f).c_str());
  rmdir(dir.c_str());
}
