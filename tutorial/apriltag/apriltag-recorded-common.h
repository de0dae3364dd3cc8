/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
// Shared by the two recorded-sequence tutorials: command line (CLI11), annotated frames, display and summary helpers.
#ifndef APRILTAG_RECORDED_COMMON_H
#define APRILTAG_RECORDED_COMMON_H

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramJson.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImageConvert.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/core/vpRect.h>
#include <visp3/gui/vpDisplayX.h>
#include <visp3/io/vpImageIo.h>

#include <visp3/apriltag/vpAprilTagDetection.h>
#include <visp3/apriltag/vpAprilTagSequence.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>

namespace apriltag_recorded {
inline const char *outputFolderHelp();

struct Options
{
  std::string input, out;
  int maxFrames = -1; // all frames
  bool display = false;
  int saveFrames = 4; // annotated frames written headless, evenly spaced
};

//! Adds the options both recorded-sequence tutorials have (--input, --out, --max-frames, --save-frames, --display).
inline void addCommonOptions(CLI::App &app, Options &o)
{
  app.add_option("--input", o.input, "recorded sequence folder (required)")->type_name("DIR");
  app.add_option("--out", o.out, "output folder (required)")->type_name("DIR");
  vpAddIntegerOption(app, "--max-frames", o.maxFrames, 1, 10000000, "stop after N frames (-1: all)");
  vpAddIntegerOption(app, "--save-frames", o.saveFrames, 0, 2147483647,
                     "annotated frames to write, evenly spaced (at most one per frame)");
  app.add_flag("--display", o.display, "show the frames in a vpDisplayX window (needs an X server)");
  app.footer(outputFolderHelp());
}

/*!
  Parses the command line (vpParseCommandLine()) and checks the common options: returns -1 to go on, else the exit
  code (0 after -h, 2 after a command-line error such as a missing --input or --out).
  \exception vpException::ioError when the input folder does not exist.
*/
inline int parseCommandLine(CLI::App &app, int argc, char **argv, const Options &o)
{
  if (const int rc = vpParseCommandLine(app, argc, argv); rc >= 0)
    return rc;
  if (o.input.empty() || o.out.empty())
    return vpReportUsageError(app, "--input DIR and --out DIR are required");
  if (!vpIoTools::checkDirectory(o.input))
    throw vpException(vpException::ioError, "input directory \"%s\" does not exist", o.input.c_str());
  return -1;
}

//! Number of frames to process: all of the sequence's, or at most maxFrames when > 0.
inline int frameCount(const vpAprilTagSequence &seq, int maxFrames)
{
  return maxFrames > 0 ? std::min<int>(maxFrames, static_cast<int>(seq.getNbFrames())) : seq.getNbFrames();
}

/*!
  Reads frame \e k (file seq.getFramePath(k)) into I. Frames are addressed by their index, so that frame k is always
  paired with state row k: a missing, unreadable or wrongly sized frame is not skipped but reported, and the caller
  treats it as an outage. Returns an empty string on success, else why the frame cannot be used.
*/
inline std::string readFrame(const vpAprilTagSequence &seq, unsigned int k, vpImage<unsigned char> &I)
{
  const std::string path = seq.getFramePath(k);
  struct stat st;
  if (stat(path.c_str(), &st) != 0)
    return "missing";
  try {
    vpAprilTagSequence::readImage(path, I);
  } catch (const vpException &e) {
    return "unreadable (" + e.getStringMessage() + ")";
  }
  if (I.getWidth() != seq.getWidth() || I.getHeight() != seq.getHeight()) {
    std::ostringstream os;
    os << "wrong size " << I.getWidth() << "x" << I.getHeight() << " (camera.xml: " << seq.getWidth() << "x"
       << seq.getHeight() << ")";
    return os.str();
  }
  return std::string();
}

//! The short status of a frame for commands.csv: ok, or the first word of the reason readFrame() gave.
inline std::string frameStatusToken(const std::string &reason)
{
  if (reason.empty())
    return "ok";
  std::string t = reason.substr(0, reason.find(" ("));
  std::replace(t.begin(), t.end(), ' ', '_');
  return t;
}

//! Reports a frame that cannot be used (stderr): it counts as an outage.
inline void reportBadFrame(const vpAprilTagSequence &seq, unsigned int k, const std::string &reason)
{
  std::cerr << "warning: frame " << k << " (" << seq.getFramePath(k) << "): " << reason << "; counted as an outage"
            << std::endl;
}

//! One frame of a recorded sequence, read and detected: problem is empty when the frame (image and state row) is
//! usable, found when the tag was detected with a usable range; detectMs is the detection time (NaN if not run).
struct FrameDetection
{
  std::string problem;
  bool ok = false, found = false;
  double detectMs = NAN;
};

//! Reads frame k into I (a bad state row or image is reported and counted in badFrames), detects the tag into d and
//! records the detection time in detectMs.
template <typename Detector>
FrameDetection detectFrame(const vpAprilTagSequence &seq, unsigned int k, Detector &detector, vpImage<unsigned char> &I,
                           vpAprilTagDetection &d, int &badFrames, std::vector<double> &detectMs)
{
  FrameDetection f;
  f.problem =
      seq.getState(k).valid ? readFrame(seq, k, I) : "bad_state (non-finite or non-unit vehicle state in states.csv)";
  f.ok = f.problem.empty();
  if (!f.ok) {
    reportBadFrame(seq, k, f.problem);
    ++badFrames;
    return f;
  }
  f.found = detector.detect(I, seq.getTagId(), d) && (d.poseValid || std::isfinite(d.rangeSize));
  f.detectMs = detector.getLastDetectionTime();
  detectMs.push_back(f.detectMs);
  return f;
}

//! The sequence's image bound (u_min, u_max, v_min, v_max) as a rectangle.
inline vpRect boundRect(const vpAprilTagSequence &seq)
{
  const vpColVector b = seq.getImageBound();
  return vpRect(vpImagePoint(b[2], b[0]), vpImagePoint(b[3], b[1]));
}

inline bool allFinite(const vpColVector &v)
{
  for (unsigned int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      return false;
  return true;
}

//! Runs a tutorial's main body; an exception escaping it is printed and gives its exit code (vpReportRunError()).
template <typename Body> int runReportingErrors(Body body)
{
  try {
    return body();
  } catch (const std::exception &e) {
    return vpReportRunError(e); // 2 for a refused output folder, else 1
  }
}

inline double median(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline std::string num(double x)
{
  if (!std::isfinite(x))
    return "nan";
  std::ostringstream os;
  os << std::setprecision(9) << x;
  return os.str();
}

// Colour overlay: image bound (yellow), true target (blue cross), detected tag outline and centre (green), and a
// predicted feature path (red) when given.
inline void annotate(const vpImage<unsigned char> &I, vpImage<vpRGBa> &C, const vpRect &bound, bool detected,
                     const vpAprilTagDetection &d, double trueU, double trueV,
                     const std::vector<vpImagePoint> &predicted)
{
  vpImageConvert::convert(I, C);
  vpImageDraw::drawRectangle(C, bound, vpColor::yellow, false, 1);
  if (std::isfinite(trueU) && std::isfinite(trueV))
    vpImageDraw::drawCross(C, vpImagePoint(trueV, trueU), 9, vpColor::blue, 1);
  if (detected) {
    vpImageDraw::drawPolygon(C, d.corners, vpColor::green, 1, true);
    vpImageDraw::drawCross(C, d.centre, 13, vpColor::green, 1);
  }
  for (size_t i = 1; i < predicted.size(); ++i)
    vpImageDraw::drawLine(C, predicted[i - 1], predicted[i], vpColor::red, 1);
}

// Optional vpDisplayX window; --display without X11 support or without an X server is a clear error.
class Viewer
{
public:
  void open(vpImage<vpRGBa> &C, bool enabled)
  {
    if (!enabled)
      return;
#if defined(VISP_HAVE_X11)
    m_display = std::make_unique<vpDisplayX>(C, 0, 0, "AprilTag sequence");
#else
    (void)C;
    throw vpException(vpException::fatalError, "--display needs ViSP built with X11");
#endif
  }
  void show(const vpImage<vpRGBa> &C)
  {
#if defined(VISP_HAVE_X11)
    if (m_display) {
      vpDisplay::display(C);
      vpDisplay::flush(C);
    }
#else
    (void)C;
#endif
  }

private:
#if defined(VISP_HAVE_X11)
  std::unique_ptr<vpDisplayX> m_display;
#endif
};

//! How both tutorials handle a bad frame, for the end of their -h description.
inline std::string frameHandlingHelp()
{
  return "Frame k is read from DIR/%06d.png by its index and paired with row k of states.csv: a missing,\n"
         "unreadable or wrongly sized frame is reported on stderr, counted in summary.json (bad_frames) and\n"
         "handled as an outage of that frame (commands.csv column frame_status says why); the run goes on.";
}

//! The first columns of a commands.csv row: frame, time, detected, u, v (tag centre, px), range (NaN when not found).
inline void writeDetectionColumns(std::ostream &csv, int k, double time, bool found, const vpAprilTagDetection &d,
                                  const vpFeatureSphereSO3 &s)
{
  csv << k << "," << num(time) << "," << (found ? 1 : 0) << "," << num(found ? d.centre.get_u() : NAN) << ","
      << num(found ? d.centre.get_v() : NAN) << "," << num(found ? s.getRange() : NAN);
}

//! Which of the nFrames frames get an annotated copy: nSave of them (at most all), evenly spaced, first and last
//! included. Computed once, O(min(nSave, nFrames)).
inline std::vector<bool> savedFrames(int nFrames, int nSave)
{
  std::vector<bool> saved(static_cast<size_t>(std::max(0, nFrames)), false);
  const int n = std::min(nSave, nFrames);
  for (int i = 0; i < n; ++i)
    saved[static_cast<size_t>(n > 1 ? static_cast<long long>(i) * (nFrames - 1) / (n - 1) : 0)] = true;
  return saved;
}

//! Writes the annotated frame \e k as OUT/annotated_%06d.png.
inline void saveAnnotatedFrame(const vpImage<vpRGBa> &C, vpOutputFolder &out, int k)
{
  char name[40];
  std::snprintf(name, sizeof(name), "annotated_%06d.png", k);
  out.writeImage(name, C); // encoded in memory, written new and checked, renamed
}

/*!
  The annotated frames of a run: every usable frame shown in the vpDisplayX window with --display, else
  Options::saveFrames of them written to the output folder (savedFrames()).
*/
class AnnotatedFrames
{
public:
  AnnotatedFrames(const Options &o, int nFrames, const vpAprilTagSequence &seq)
      : m_display(o.display), m_saved(savedFrames(nFrames, o.saveFrames)), m_C(seq.getHeight(), seq.getWidth()),
        m_bound(boundRect(seq))
  {
    m_viewer.open(m_C, o.display);
  }
  //! Whether frame k is drawn (shown or written); never a bad frame.
  bool wanted(int k, bool frameOk) const { return frameOk && (m_display || m_saved[static_cast<size_t>(k)]); }
  //! Draws frame k (annotate()) with the predicted feature path, shows it and, headless, writes it to folder.
  void draw(int k, const vpImage<unsigned char> &I, bool found, const vpAprilTagDetection &d,
            const vpAprilTagSequence::vpFrameState &x, const std::vector<vpImagePoint> &predicted,
            vpOutputFolder &folder)
  {
    annotate(I, m_C, m_bound, found, d, x.trueU, x.trueV, predicted);
    m_viewer.show(m_C);
    if (!m_display)
      saveAnnotatedFrame(m_C, folder, k);
  }

private:
  bool m_display;
  std::vector<bool> m_saved;
  vpImage<vpRGBa> m_C;
  vpRect m_bound;
  Viewer m_viewer;
};

//! The files a recorded-sequence tutorial writes in its output folder (see outputFolderHelp()).
inline vpOutputFolder outputFolder(const std::string &out, const std::string &program)
{
  return vpOutputFolder(out, program);
}

//! The output-folder behaviour, for -h.
inline const char *outputFolderHelp()
{
  return vpOutputFolderHelp(); // commands.csv, annotated_*.png, then summary.json last
}

//! Runs \e body (which writes the outputs) in the prepared folder: on an exception the folder is marked failed (see
//! vpOutputFolder::fail()) and the exception goes on; on success the INCOMPLETE marker is removed.
template <typename Body> void writeOutputs(vpOutputFolder &folder, Body body)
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

//! Per-sequence counters of a recorded-sequence tutorial; write() gives summary.json and the console line.
struct Summary
{
  int frames = 0;
  int detections = 0;
  int nanCommands = 0;
  int badFrames = 0; //!< frames that could not be used (missing, unreadable, wrong size): outages
  std::vector<double> detectMs;
  std::vector<double> solveMs;
  bool hasSolver = false; //!< the controller solves an optimisation: solve_ms_median is reported

  //! Writes summary.json (atomically, naming \e program, "complete": true) and prints the console line.
  void write(vpOutputFolder &out, const std::string &program) const
  {
    const double rate = frames > 0 ? static_cast<double>(detections) / frames : 0.0;
    const bool solver = hasSolver;
    vpJson js;
    js["program"] = program;
    js["complete"] = true;
    js["frames"] = frames;
    js["detections"] = detections;
    js["detection_rate"] = vpJsonNumber(rate, 9);
    js["nan_commands"] = nanCommands;
    js["bad_frames"] = badFrames;
    if (solver)
      js["solve_ms_median"] = vpJsonNumber(median(solveMs), 9);
    js["detect_ms_median"] = vpJsonNumber(median(detectMs), 9);
    out.writeFile("summary.json", vpJsonText(js));
    std::cout << "frames " << frames << ", detections " << detections << " (rate " << rate << "), nan commands "
              << nanCommands << ", bad frames " << badFrames;
    if (solver)
      std::cout << ", solve " << median(solveMs) << " ms, detect " << median(detectMs) << " ms (medians)" << std::endl;
    else
      std::cout << ", detect " << median(detectMs) << " ms (median)" << std::endl;
  }
};

//! Closes commands.csv (an I/O error throws), renames it into place, then writes the summary: last, so that a
//! complete summary.json always comes with complete results.
inline void finishRun(vpOutputFile &csv, vpOutputFolder &folder, const Summary &summary, const std::string &program)
{
  if (summary.frames == 0)
    throw vpException(vpException::badValue, "no frame was processed: no result to report");
  csv.commit();
  summary.write(folder, program);
}
} // namespace apriltag_recorded

#endif
