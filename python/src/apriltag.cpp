/*
 * vispnmpc Python module: AprilTag detection into spherical features (vpAprilTagFeatureDetector), its options, its
 * detections, and the recorded sequences (vpAprilTagSequence). GPL-2.0-or-later.
 */
#include "bind.h"

#include <visp3/apriltag/vpAprilTagDetection.h>
#include <visp3/apriltag/vpAprilTagDetectorOptions.h>
#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagSequence.h>

namespace vispnmpc_py {
namespace {
using Detector = vpAprilTagFeatureDetector;
using Range = vpFeatureBuilderSphereSO3::vpRangeMethod;

// The grayscale PNG / PGM at path as a uint8 array (H, W).
py::array_t<uint8_t> readImage(const std::string &path)
{
  vpImage<unsigned char> I;
  vpAprilTagSequence::readImage(path, I);
  return toNumpy(I);
}

void bindOptions(py::module_ &m)
{
  using A = vpDetectorAprilTag;
  enumOf<A::vpAprilTagFamily>(m, "AprilTagFamily", "Tag family (vpDetectorAprilTag).",
                              {{"TAG_36h11", A::TAG_36h11},
                               {"TAG_25h9", A::TAG_25h9},
                               {"TAG_16h5", A::TAG_16h5},
                               {"TAG_STANDARD41h12", A::TAG_STANDARD41h12}});
  enumOf<Range>(m, "RangeMethod", "Which range a detection's feature takes.",
                {{"RANGE_FROM_POSE", vpFeatureBuilderSphereSO3::RANGE_FROM_POSE},
                 {"RANGE_FROM_APPARENT_SIZE", vpFeatureBuilderSphereSO3::RANGE_FROM_APPARENT_SIZE}});

  using O = vpAprilTagDetectorOptions;
  py::class_<O> o =
      configClass<O>(m, "AprilTagDetectorOptions", "Settings of AprilTagFeatureDetector (vpAprilTagDetectorOptions).");
  fields(o, {
                {"family", &O::family, "Tag family"},
                {"decimation", &O::decimation, "Quad decimation of a full frame, in [1, 8]"},
                {"threads", &O::threads, "Threads, in [1, 64]"},
                {"refineEdges", &O::refineEdges, "Refine the quad edges"},
                {"useRoi", &O::useRoi, "Search a region of interest first"},
                {"roiDecimation", &O::roiDecimation, "Decimation inside the ROI"},
                {"roiMarginPx", &O::roiMarginPx, "Margin added to the ROI half side, px"},
                {"adaptiveDecimationSide", &O::adaptiveDecimationSide, "Adaptive decimation, px; 0: off"},
                {"roiGrowth", &O::roiGrowth, "Relative growth of the ROI"},
                {"roiMinSide", &O::roiMinSide, "Smallest ROI side, px"},
                {"roiMaxAge", &O::roiMaxAge, "Frames a detection seeds the ROI"},
                {"roiPredictMotion", &O::roiPredictMotion, "Move the ROI by the last displacement"},
                {"fallbackFullFrame", &O::fallbackFullFrame, "Full frame when the ROI misses"},
            });
}

void bindDetection(py::module_ &m)
{
  using D = vpAprilTagDetection;
  py::class_<D>(m, "AprilTagDetection",
                "One detected tag (vpAprilTagDetection): centre and corners in pixels (u, v) = (column, row), unit "
                "bearing of the centre (camera frame), range from the pose and from the apparent size, pose cMo.")
      .def_readonly("id", &D::id, "Decoded tag id.")
      .def_property_readonly("centre", numpyOfMember(&D::centre), "Tag centre (u, v), pixels.")
      .def_property_readonly(
          "corners",
          [](const D &d) {
            vpMatrix C(static_cast<unsigned int>(d.corners.size()), 2);
            for (unsigned int i = 0; i < C.getRows(); ++i) {
              C[i][0] = d.corners[i].get_u();
              C[i][1] = d.corners[i].get_v();
            }
            return toNumpy(C);
          },
          "(4, 2) corners (u, v), pixels, detector order.")
      .def_property_readonly("bearing", numpyOfMember(&D::bearing), "Unit bearing of the centre (3, camera frame).")
      .def_readonly("rangePose", &D::rangePose, "Range from the tag pose, m (NaN when the pose failed).")
      .def_readonly("rangeSize", &D::rangeSize, "Range from the apparent size, m.")
      .def_property_readonly("cMo", numpyOfMember(&D::cMo),
                             "Tag pose in the camera frame (4, 4), valid when poseValid.")
      .def_readonly("poseValid", &D::poseValid, "The pose estimation succeeded.")
      .def("__repr__", [](const py::object &self) {
        return reprOf(self, {"id", "centre", "rangePose"});
      });
}

void bindDetector(py::module_ &m)
{
  py::class_<Detector> d(
      m, "AprilTagFeatureDetector",
      "Detects AprilTags of known size in a grayscale image (uint8 array (H, W)) and turns each into "
      "a spherical measurement (vpAprilTagFeatureDetector). The GIL is released during detection.");
  enumOf<Detector::vpDetectionMode>(d, "DetectionMode", "How the last detect() found its result.",
                                    {{"DETECTION_NONE", Detector::DETECTION_NONE},
                                     {"DETECTION_FULL_FRAME", Detector::DETECTION_FULL_FRAME},
                                     {"DETECTION_ROI", Detector::DETECTION_ROI},
                                     {"DETECTION_ROI_FULL_FRAME", Detector::DETECTION_ROI_FULL_FRAME},
                                     {"DETECTION_ROI_MISSED", Detector::DETECTION_ROI_MISSED}});
  d.def(py::init<const vpCameraParameters &, double, const vpAprilTagDetectorOptions &>(), py::arg("cam"),
        py::arg("tag_size"), py::arg("options") = vpAprilTagDetectorOptions(),
        "Detector for the intrinsics cam and the tag black-border side tag_size (m), with options.")
      .def(
          "detect",
          [](Detector &det, const py::object &image) {
            const vpImage<unsigned char> I = toImage(image, "image");
            return withoutGil([&] { return det.detect(I); });
          },
          py::arg("image"), "Every tag of the image (uint8 (H, W)): a list of AprilTagDetection.")
      .def(
          "detect_id",
          [](Detector &det, const py::object &image, int id) -> py::object {
            const vpImage<unsigned char> I = toImage(image, "image");
            vpAprilTagDetection out;
            const bool found = withoutGil([&] { return det.detect(I, id, out); });
            return found ? py::cast(out) : py::none();
          },
          py::arg("image"), py::arg("id"),
          "The one tag with id (any tag when id < 0), or None when absent or ambiguous (several of that id).")
      .def(
          "build_feature",
          [](const Detector &det, const vpAprilTagDetection &dd, Range method) {
            vpFeatureSphereSO3 s;
            det.buildFeature(dd, s, method);
            return s;
          },
          py::arg("detection"), py::arg("method") = vpFeatureBuilderSphereSO3::RANGE_FROM_POSE,
          "The FeatureSphereSO3 of a detection: its bearing with the range chosen by method.")
      .def("set_options", &Detector::setOptions, py::arg("options"), "Apply options (validated first).")
      .def_property_readonly("options", &Detector::getOptions, py::return_value_policy::copy, "A copy of the options.")
      .def(
          "set_roi_hint",
          [](Detector &det, const py::object &centre, double radius) {
            const vpColVector c = toColVector(centre, "centre", 2);
            det.setRoiHint(vpImagePoint(c[1], c[0]), radius);
          },
          py::arg("centre"), py::arg("radius"),
          "Expected tag centre (u, v) and ROI half side (px) for the next detect().")
      .def("reset_roi", &Detector::resetRoi, "Forget the ROI hint and track.")
      .def_property("border_margin", &Detector::getBorderMargin, &Detector::setBorderMargin,
                    "Reject tags with a corner closer than this to the border, px (default 2).")
      .def_property_readonly("last_detection_mode", &Detector::getLastDetectionMode, "DetectionMode of the last call.")
      .def_property_readonly("last_detection_time", &Detector::getLastDetectionTime,
                             "Wall time of the last detect(), ms.")
      .def_property_readonly("camera_parameters", &Detector::getCameraParameters, py::return_value_policy::copy,
                             "The intrinsics.")
      .def_property_readonly("tag_size", &Detector::getTagSize, "Tag size, m.");
}

void bindSequence(py::module_ &m)
{
  using S = vpAprilTagSequence;
  py::class_<S>(m, "AprilTagSequence",
                "A recorded AprilTag image sequence (a directory of data/, vpAprilTagSequence): intrinsics, tag, "
                "control period, r*, extrinsics, image bound, and per frame the PNG and the recorded vehicle state.")
      .def(py::init<const std::string &>(), py::arg("directory"), "Read the description (RuntimeError on a bad file).")
      .def_property_readonly("nb_frames", &S::getNbFrames, "Number of frames.")
      .def("frame_path", &S::getFramePath, py::arg("k"), "Path of the PNG of frame k.")
      .def(
          "read_frame", [](const S &seq, unsigned int k) { return readImage(seq.getFramePath(k)); }, py::arg("k"),
          "Frame k as a uint8 array (H, W).")
      .def(
          "state",
          [](const S &seq, unsigned int k) {
            const S::vpFrameState &x = seq.getState(k);
            py::dict d;
            d["time"] = x.time;
            d["v_W"] = toNumpy(x.v_W);
            d["q_WB"] = toNumpy(x.q_WB);
            d["w_B"] = toNumpy(x.w_B);
            d["true_u"] = x.trueU;
            d["true_v"] = x.trueV;
            d["true_range"] = x.trueRange;
            d["true_in_image"] = x.trueInImage;
            d["valid"] = x.valid;
            return d;
          },
          py::arg("k"), "Recorded state of frame k: dict of time, v_W, q_WB, w_B, true_u, true_v, true_range, ...")
      .def_property_readonly("camera_parameters", &S::getCameraParameters, py::return_value_policy::copy,
                             "Intrinsics of the frames.")
      .def_property_readonly("width", &S::getWidth, "Image width, px.")
      .def_property_readonly("height", &S::getHeight, "Image height, px.")
      .def_property_readonly("tag_size", &S::getTagSize, "Tag black border, m.")
      .def_property_readonly("tag_id", &S::getTagId, "Tag id of the target.")
      .def_property_readonly("family", &S::getFamily, "Tag family.")
      .def_property_readonly("dt", &S::getDt, "Control period, s.")
      .def_property_readonly("r_star", &S::getRStar, "Desired range, m.")
      .def_property_readonly("bMc", numpyOf(&S::get_bMc), "Camera pose in the body frame (4, 4).")
      .def_property_readonly("image_bound", numpyOf(&S::getImageBound),
                             "Image bound [u_min, u_max, v_min, v_max], px.");

  m.def("read_image", &readImage, py::arg("path"),
        "Read a grayscale PNG / PGM as a uint8 array (H, W) (RuntimeError if unreadable).");
}
} // namespace

void bindAprilTag(py::module_ &m)
{
  bindOptions(m);
  bindDetection(m);
  bindDetector(m);
  bindSequence(m);
}
} // namespace vispnmpc_py
