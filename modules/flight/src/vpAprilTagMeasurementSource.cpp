/*
 * ViSP-NMPC: the image-in-the-loop measurement of the scenarios. GPL-2.0-or-later.
 */
#include <visp3/flight/vpAprilTagMeasurementSource.h>

#include <algorithm>
#include <memory>

#include <visp3/apriltag/vpAprilTagMeasurement.h>

void vpAprilTagDetectionStats::add(const vpAprilTagMeasurementResult &m)
{
  ++steps;
  detectMs.push_back(m.detectMs);
  if (m.valid)
    ++detections;
}

double vpAprilTagDetectionStats::detectionRate() const
{
  return steps > 0 ? static_cast<double>(detections) / steps : 0.0;
}

double vpAprilTagDetectionStats::detectMsMedian() const
{
  if (detectMs.empty())
    return 0.0;
  std::vector<double> v = detectMs;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

vpCameraMeasurement vpCameraMeasurementOf(const vpAprilTagMeasurementResult &m)
{
  vpCameraMeasurement out;
  out.inFront = m.trueInFront;
  out.inImage = m.trueInImage;
  if (m.valid) {
    out.valid = true;
    out.u = m.u;
    out.v = m.v;
    out.bearing = m.bearing;
    out.range = m.range;
  }
  return out;
}

vpQuadrotorScenario::vpMeasurementSource vpMakeAprilTagSource(const vpQuadrotorScenario &sc,
                                                              vpAprilTagDetectionStats &stats)
{
  const vpCameraSensorModel camera = sc.makeCamera();
  auto tagCam = std::make_shared<vpAprilTagMeasurement>(sc.cameraParameters(), camera.getWidth(), camera.getHeight());
  tagCam->setTag(sc.options().camera.tagSize);
  // tag_detection = roi (default): detect in a region of interest around the previous detection (moved by its last
  // image displacement), the full frame when the ROI misses, both at a decimation suited to the last detection's
  // size (adaptiveDecimationSide: 2 over a 96 px box, 3 over 144 px; corners refined at full resolution), else at
  // decimation 1: the same detections at a fraction of the cost (doc/latency.md). tag_detection = full: every frame
  // is detected in full at decimation 1.
  vpAprilTagDetectorOptions detectorOptions;
  detectorOptions.useRoi = sc.options().camera.tagDetection == vpCameraSensorModelOptions::TAG_DETECTION_ROI;
  if (detectorOptions.useRoi)
    detectorOptions.adaptiveDecimationSide = 48.0;
  tagCam->setDetectorOptions(detectorOptions);
  const vpHomogeneousMatrix bMc = camera.get_bMc();
  return [tagCam, bMc, &stats](const vpHomogeneousMatrix &wMb, const vpColVector &p_W, double) {
    const vpAprilTagMeasurementResult &m = tagCam->measure(wMb * bMc, vpAprilTagMeasurement::targetPose(p_W));
    stats.add(m);
    return vpCameraMeasurementOf(m);
  };
}
