/*
 * libFuzzer targets for every file the recorded-sequence programs read: camera.xml, sequence.json, states.csv and a
 * PNG frame. One source, compiled once per file (FUZZ_SEQUENCE_FILE = 0 camera.xml, 1 sequence.json, 2 states.csv,
 * 3 frame): the input replaces that file in an otherwise valid one-frame sequence, written to a private temporary
 * folder, which is then read exactly as the tutorials read it (vpAprilTagSequence, then the frame through
 * vpImageIo and vpAprilTagFeatureDetector).
 *
 * Contract: either a vpException-derived exception, or a sequence whose checked values are usable (finite, positive
 * intrinsics and sizes, tag id in range, states flagged valid only when finite) and detections with finite values.
 * Anything else (another exception, a NaN, a crash, a sanitizer report) is a finding.
 */
#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagSequence.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImage.h>
#include <visp3/io/vpImageIo.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <unistd.h>

#ifndef FUZZ_SEQUENCE_FILE
#error "define FUZZ_SEQUENCE_FILE (0 camera.xml, 1 sequence.json, 2 states.csv, 3 frame)"
#endif

namespace {
const char *kCameraXml = R"(<?xml version="1.0"?>
<root>
  <camera>
    <name>Camera</name>
    <image_width>64</image_width>
    <image_height>48</image_height>
    <model>
      <type>perspectiveProjWithoutDistortion</type>
      <px>64</px>
      <py>64</py>
      <u0>31.5</u0>
      <v0>23.5</v0>
    </model>
  </camera>
</root>
)";

const char *kSequenceJson = R"({
  "frames": 2,
  "dt": 0.05,
  "image_width": 64,
  "image_height": 48,
  "tag_family": "36h11",
  "tag_id": 0,
  "tag_size": 0.5,
  "r_star": 2,
  "image_bound": [8, 56, 6, 42],
  "bMc": [0, 0, 1, 0.1, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 1]
}
)";

const char *kStatesCsv = "frame,time,v_x,v_y,v_z,q_x,q_y,q_z,q_w,w_x,w_y,w_z,true_u,true_v,true_range,true_in_image\n"
                         "0,0,0,0,0,0,0,0,1,0,0,0,31.5,23.5,3.9,1\n"
                         "1,0.05,0.1,0,0,0,0.02,0,0.9998,0,1.8,0,31.5,22,3.9,1\n";

const char *kNames[] = {"camera.xml", "sequence.json", "states.csv", "000000.png"};

[[noreturn]] void finding(const char *what)
{
  std::fprintf(stderr, "fuzz_sequence_files: %s\n", what);
  std::abort();
}

// The private folder, created on the first input; never destroyed, so that the exit handler removing the files can
// still use its name after the static destructors have run.
const std::string &folder()
{
  static const std::string *dir = [] {
    char tmpl[] = "/tmp/fuzz-sequence-XXXXXX";
    if (!mkdtemp(tmpl))
      finding("cannot create a temporary folder");
    const std::string *d = new std::string(tmpl);
    for (const auto &file : {std::make_pair("camera.xml", kCameraXml), std::make_pair("sequence.json", kSequenceJson),
                             std::make_pair("states.csv", kStatesCsv)}) {
      std::ofstream f(*d + "/" + file.first);
      f << file.second;
      f.close();
      if (!f)
        finding("cannot write the valid sequence into the private folder");
    }
    std::atexit([] {
      for (const char *n : kNames)
        std::remove((folder() + "/" + n).c_str());
      rmdir(folder().c_str());
    });
    return d;
  }();
  return *dir;
}

bool finite(const vpColVector &v)
{
  for (unsigned int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      return false;
  return true;
}

#if FUZZ_SEQUENCE_FILE < 3
void checkSequence(const vpAprilTagSequence &seq)
{
  const vpCameraParameters &c = seq.getCameraParameters();
  if (!(c.get_px() > 0 && c.get_py() > 0 && std::isfinite(c.get_px()) && std::isfinite(c.get_py()) &&
        std::isfinite(c.get_u0()) && std::isfinite(c.get_v0())))
    finding("accepted intrinsics that are not finite and positive");
  if (!(seq.getTagSize() > 0 && std::isfinite(seq.getTagSize()) && seq.getDt() > 0 && std::isfinite(seq.getDt()) &&
        seq.getRStar() > 0 && std::isfinite(seq.getRStar()) && seq.getTagId() >= 0 && seq.getWidth() > 0 &&
        seq.getHeight() > 0 && seq.getNbFrames() > 0))
    finding("accepted an unusable sequence.json value");
  if (!finite(seq.getImageBound()))
    finding("accepted a non-finite image bound");
  for (unsigned int k = 0; k < seq.getNbFrames(); ++k) {
    const vpAprilTagSequence::vpFrameState &x = seq.getState(k);
    if (x.valid && !(std::isfinite(x.time) && finite(x.v_W) && finite(x.w_B) && std::isfinite(x.q_WB.x()) &&
                     std::isfinite(x.q_WB.y()) && std::isfinite(x.q_WB.z()) && std::isfinite(x.q_WB.w())))
      finding("a state flagged valid is not finite");
  }
}
#endif
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  const std::string dir = folder();
  const std::string path = dir + "/" + kNames[FUZZ_SEQUENCE_FILE];
  { // the input replaces the file in the private folder (the harness's own file); a failed write is no replay
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char *>(data), static_cast<std::streamsize>(size));
    f.close();
    if (!f)
      finding("cannot write the input into the private folder");
  }
  try {
#if FUZZ_SEQUENCE_FILE < 3
    const vpAprilTagSequence seq(dir);
    checkSequence(seq);
#else
    // The frame as the tutorials read it, then detection with the sequence's camera when the size fits.
    vpImage<unsigned char> I;
    vpAprilTagSequence::readImage(path, I); // what the tutorials call: decoder exceptions become vpException
    const vpCameraParameters cam(64, 64, 31.5, 23.5);
    vpAprilTagFeatureDetector detector(cam, 0.5);
    for (const vpAprilTagDetection &d : detector.detect(I)) {
      if (!std::isfinite(d.centre.get_u()) || !std::isfinite(d.centre.get_v()) || !finite(d.bearing))
        finding("a detection with a non-finite centre or bearing");
    }
#endif
  } catch (const vpException &e) {
    // refused with a message: the expected outcome for a bad file
    if (std::getenv("FUZZ_TRACE"))
      std::fprintf(stderr, "refused: %s\n", e.getStringMessage().c_str());
  } catch (const std::exception &e) {
    std::fprintf(stderr, "fuzz_sequence_files: non-ViSP exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
