/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
// vpAprilTagSequence reads a hand-written sequence to the numbers written in it, and reads states.csv columns by name:
// reordering the columns or adding one changes no state.
#include <cmath>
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

//! A new empty folder under /tmp.
std::string tempDir()
{
  char tmpl[] = "/tmp/test-sequence-XXXXXX";
  return mkdtemp(tmpl);
}

void removeSequence(const std::string &dir)
{
  for (const char *f : {"camera.xml", "sequence.json", "states.csv"})
    std::remove((dir + "/" + f).c_str());
  rmdir(dir.c_str());
}

// A copy of data/gate whose states.csv has v_x moved to the last column and a column "note" inserted after time.
std::string reorderedCopy()
{
  const std::string dir = tempDir();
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
  removeSequence(dir);
}

// Every value the reader returns is the number written in the files below (an absolute anchor: no value is derived
// from another reading of the same files). The columns are in an order of their own, with one the reader ignores,
// and the third row has a non-unit quaternion (kept, marked invalid).
TEST(vpAprilTagSequence, ReadsTheNumbersWrittenInTheFiles)
{
  const std::string dir = tempDir();
  std::ofstream(dir + "/sequence.json") << R"({"frames": 3, "dt": 0.025, "image_width": 320, "image_height": 200,
    "tag_family": "25h9", "tag_id": 7, "tag_size": 0.125, "r_star": 1.5,
    "image_bound": [12.5, 300, 8, 190.25],
    "bMc": [0, 0, 1, 0.2, -1, 0, 0, 0.01, 0, -1, 0, -0.03, 0, 0, 0, 1]})";
  std::ofstream(dir + "/camera.xml") << R"(<?xml version="1.0"?>
<root><camera><name>Camera</name><image_width>320</image_width><image_height>200</image_height>
<model><type>perspectiveProjWithoutDistortion</type><px>250.5</px><py>251.25</py><u0>160.5</u0><v0>99.75</v0></model>
</camera></root>
)";
  std::ofstream(dir + "/states.csv")
      << "w_z,frame,q_w,v_y,time,q_x,extra,v_x,q_y,v_z,q_z,w_x,w_y,true_u,true_v,true_range,true_in_image\n"
         "0.3,0,1,-0.5,0,0,9,1.5,0,0.25,0,0.1,0.2,160.5,99.75,4,1\n"
         "-0.3,1,0.8,0.5,0.025,0.6,9,2.5,0,-0.25,0,-0.1,-0.2,170.25,80.5,3.5,1\n"
         "0,2,2,0,0.05,0,9,0,0,0,0,0,0,nan,nan,3.25,0\n";
  const vpAprilTagSequence seq(dir);
  EXPECT_EQ(seq.getNbFrames(), 3u);
  EXPECT_EQ(seq.getDt(), 0.025);
  EXPECT_EQ(seq.getWidth(), 320u);
  EXPECT_EQ(seq.getHeight(), 200u);
  EXPECT_EQ(seq.getFamily(), vpDetectorAprilTag::TAG_25h9);
  EXPECT_EQ(seq.getTagId(), 7);
  EXPECT_EQ(seq.getTagSize(), 0.125);
  EXPECT_EQ(seq.getRStar(), 1.5);
  const vpColVector b = seq.getImageBound();
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[0], 12.5);
  EXPECT_EQ(b[1], 300.0);
  EXPECT_EQ(b[2], 8.0);
  EXPECT_EQ(b[3], 190.25);
  const double bMc[16] = {0, 0, 1, 0.2, -1, 0, 0, 0.01, 0, -1, 0, -0.03, 0, 0, 0, 1};
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_EQ(seq.get_bMc()[i][j], bMc[4 * i + j]) << i << "," << j;
  const vpCameraParameters &cam = seq.getCameraParameters();
  EXPECT_EQ(cam.get_px(), 250.5);
  EXPECT_EQ(cam.get_py(), 251.25);
  EXPECT_EQ(cam.get_u0(), 160.5);
  EXPECT_EQ(cam.get_v0(), 99.75);
  EXPECT_EQ(seq.getFramePath(2), dir + "/000002.png");
  EXPECT_EQ(seq.getFramePattern(), dir + "/%06d.png");

  const vpAprilTagSequence::vpFrameState &s1 = seq.getState(1);
  EXPECT_EQ(s1.time, 0.025);
  EXPECT_EQ(s1.v_W[0], 2.5);
  EXPECT_EQ(s1.v_W[1], 0.5);
  EXPECT_EQ(s1.v_W[2], -0.25);
  EXPECT_EQ(s1.q_WB.x(), 0.6);
  EXPECT_EQ(s1.q_WB.y(), 0.0);
  EXPECT_EQ(s1.q_WB.z(), 0.0);
  EXPECT_EQ(s1.q_WB.w(), 0.8);
  EXPECT_EQ(s1.w_B[0], -0.1);
  EXPECT_EQ(s1.w_B[1], -0.2);
  EXPECT_EQ(s1.w_B[2], -0.3);
  EXPECT_EQ(s1.trueU, 170.25);
  EXPECT_EQ(s1.trueV, 80.5);
  EXPECT_EQ(s1.trueRange, 3.5);
  EXPECT_TRUE(s1.trueInImage);
  EXPECT_TRUE(s1.valid);
  EXPECT_EQ(seq.getState(0).v_W[0], 1.5);
  EXPECT_EQ(seq.getState(0).w_B[2], 0.3);
  const vpAprilTagSequence::vpFrameState &s2 = seq.getState(2);
  EXPECT_EQ(s2.time, 0.05);
  EXPECT_TRUE(std::isnan(s2.trueU));
  EXPECT_EQ(s2.trueRange, 3.25);
  EXPECT_FALSE(s2.trueInImage);
  EXPECT_FALSE(s2.valid); // |q| = 2
  removeSequence(dir);
}
