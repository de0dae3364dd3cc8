/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
// tutorial-nmpc-apriltag-live on a video file: the first frames of the recorded gate sequence (data/gate) are
// written as an MJPG video (OpenCV VideoWriter), the live tutorial reads it back through VideoCapture, and its
// detections must match those of the PNG tutorial (tutorial-nmpc-apriltag-recorded) on the same frames, with
// finite commands; an absent camera device is a clear error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <visp3/apriltag/vpAprilTagSequence.h>
#include <visp3/common_app/vpProgramSpawn.h>
#include <visp3/core/vpIoTools.h>

namespace {
constexpr int kFrames = 40;

// commands.csv as columns by name.
std::map<std::string, std::vector<std::string>> readCsv(const std::string &path)
{
  std::ifstream f(path);
  std::map<std::string, std::vector<std::string>> cols;
  std::string line;
  std::vector<std::string> names;
  if (!std::getline(f, line))
    return cols;
  std::stringstream hs(line);
  for (std::string n; std::getline(hs, n, ',');)
    names.push_back(n);
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    size_t i = 0;
    for (std::string v; std::getline(ls, v, ',') && i < names.size(); ++i)
      cols[names[i]].push_back(v);
  }
  return cols;
}

std::string freshDir(const std::string &name)
{
  const std::string d = std::string(VISPNMPC_TEST_OUTPUT) + "/" + name;
  if (vpIoTools::checkDirectory(d))
    vpIoTools::remove(d);
  return d;
}
} // namespace

TEST(tutorialNmpcAprilTagLive, VideoFileMatchesThePngTutorial)
{
  const std::string data = std::string(VISPNMPC_DATA_DIR) + "/gate";
  vpIoTools::makeDirectory(VISPNMPC_TEST_OUTPUT);
  const std::string video = std::string(VISPNMPC_TEST_OUTPUT) + "/gate.avi";

  // The video: the first kFrames frames, MJPG (OpenCV's own encoder: no codec library needed), 20 fps.
  const vpAprilTagSequence seq(data);
  {
    cv::VideoWriter writer(video, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20.0,
                           cv::Size(static_cast<int>(seq.getWidth()), static_cast<int>(seq.getHeight())), true);
    ASSERT_TRUE(writer.isOpened());
    vpImage<unsigned char> I;
    for (int k = 0; k < kFrames; ++k) {
      vpAprilTagSequence::readImage(seq.getFramePath(static_cast<unsigned int>(k)), I);
      cv::Mat m(static_cast<int>(I.getHeight()), static_cast<int>(I.getWidth()), CV_8UC1, I.bitmap), bgr;
      cv::merge(std::vector<cv::Mat>{m, m, m}, bgr); // colour frames: what a camera gives, and what every decoder reads
      writer.write(bgr);
    }
  }

  const std::string liveOut = freshDir("live-video"), pngOut = freshDir("live-video-png");
  std::ostringstream tagSize;
  tagSize << seq.getTagSize();
  ASSERT_EQ(vpSpawnAndWait({VISPNMPC_LIVE_TUTORIAL, "--video", video, "--camera-xml", data + "/camera.xml",
                            "--tag-size", tagSize.str(), "--out", liveOut}),
            0);
  ASSERT_EQ(vpSpawnAndWait({VISPNMPC_PNG_TUTORIAL, "--input", data, "--out", pngOut, "--max-frames",
                            std::to_string(kFrames), "--save-frames", "0"}),
            0);

  auto live = readCsv(liveOut + "/commands.csv"), png = readCsv(pngOut + "/commands.csv");
  ASSERT_EQ(live["frame"].size(), static_cast<size_t>(kFrames));
  ASSERT_EQ(png["frame"].size(), static_cast<size_t>(kFrames));
  int same = 0, bothDetected = 0, roi = 0;
  std::vector<double> du;
  for (int k = 0; k < kFrames; ++k) {
    for (const char *c : {"c", "w_x", "w_y", "w_z", "latency_ms"})
      EXPECT_TRUE(std::isfinite(std::stod(live[c][k]))) << c << " at frame " << k;
    const bool a = live["detected"][k] == "1", b = png["detected"][k] == "1";
    same += a == b ? 1 : 0;
    roi += live["roi"][k] == "1" ? 1 : 0;
    if (a && b) {
      ++bothDetected;
      du.push_back(std::hypot(std::stod(live["u"][k]) - std::stod(png["u"][k]),
                              std::stod(live["v"][k]) - std::stod(png["v"][k])));
    }
  }
  std::sort(du.begin(), du.end());
  ASSERT_FALSE(du.empty());
  std::printf("[live] %d/%d frames with the same detection outcome, %d detected by both (%d in the ROI); centre "
              "difference median %.3f px, max %.3f px (MJPG compression)\n",
              same, kFrames, bothDetected, roi, du[du.size() / 2], du.back());
  EXPECT_GE(same, kFrames - 1);      // measured: 40/40
  EXPECT_GE(bothDetected, 28);       // the PNG tutorial detects 31 of these 40 frames
  EXPECT_LE(du[du.size() / 2], 0.5); // MJPG at OpenCV's default quality
  EXPECT_LE(du.back(), 2.0);
}

TEST(tutorialNmpcAprilTagLive, AbsentDeviceIsAClearError)
{
  const std::string out = freshDir("live-no-device");
  EXPECT_NE(vpSpawnAndWait({VISPNMPC_LIVE_TUTORIAL, "--device", "/dev/video-absent-device", "--out", out}), 0);
  EXPECT_FALSE(vpIoTools::checkDirectory(out)); // refused before any output
  EXPECT_NE(vpSpawnAndWait({VISPNMPC_LIVE_TUTORIAL, "--video", out + "/missing.avi", "--out", out}), 0);
  EXPECT_NE(vpSpawnAndWait({VISPNMPC_LIVE_TUTORIAL, "--out", out}), 0); // no input at all
  // The message names the device; on a machine without a camera, --device 0 gives the same error for /dev/video0.
  std::string msg;
  // An absent input is a bad input: exit 2, as for a bad option.
  EXPECT_EQ(vpSpawnAndCapture({VISPNMPC_LIVE_TUTORIAL, "--device", "/dev/video-absent-device", "--out", out}, msg), 2);
  EXPECT_NE(msg.find("camera device /dev/video-absent-device is not present"), std::string::npos) << msg;
  struct stat st;
  if (stat("/dev/video0", &st) != 0) {
    EXPECT_EQ(vpSpawnAndCapture({VISPNMPC_LIVE_TUTORIAL, "--device", "0", "--out", out}, msg), 2);
    EXPECT_NE(msg.find("camera device /dev/video0 is not present"), std::string::npos) << msg;
  }
  EXPECT_FALSE(vpIoTools::checkDirectory(out));
}
