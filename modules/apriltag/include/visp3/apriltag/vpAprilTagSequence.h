/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpAprilTagSequence.h
  \brief Metadata and per-frame vehicle state of a recorded AprilTag image sequence (a directory of data/).
*/
#ifndef VP_APRILTAG_SEQUENCE_H
#define VP_APRILTAG_SEQUENCE_H

#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/detection/vpDetectorAprilTag.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpAprilTagSequence
  \ingroup group_apriltag
  \brief Reads what tutorial-apriltag-record-sequence writes beside the frames of a sequence directory:
  - `camera.xml`: the intrinsics of the frames (vpXmlParserCamera, camera "Camera", no distortion);
  - `sequence.json`: tag family, id and black-border size, control period, r*, camera extrinsics
    \f${}^B\mathbf{M}_C\f$, image size and image bound;
  - `states.csv`: per frame the time, \f$\mathbf{v}_W\f$, \f$\mathbf{q}_{WB}\f$ (x, y, z, w),
  \f$\boldsymbol{\omega}_B\f$, and the true target pixel and range.

  The frames themselves are `%06d.png` (getFramePath()).

  \code
  vpAprilTagSequence seq("data/gate");
  vpImage<unsigned char> I;
  for (unsigned int k = 0; k < seq.getNbFrames(); ++k) {
    vpImageIo::read(I, seq.getFramePath(k)); // frame k, whatever happened to the others
    const vpAprilTagSequence::vpFrameState &x = seq.getState(k);
  }
  \endcode
*/
class VISPNMPC_EXPORT vpAprilTagSequence
{
public:
  //! Recorded vehicle state and truth of one frame.
  struct vpFrameState
  {
    double time = 0.0;        //!< s
    vpColVector v_W;          //!< velocity in W (3), m/s
    vpQuaternionVector q_WB;  //!< attitude, maps B into W
    vpColVector w_B;          //!< body rates (3), rad/s
    double trueU = 0.0;       //!< true tag-centre pixel column (NaN when behind the camera)
    double trueV = 0.0;       //!< true tag-centre pixel row
    double trueRange = 0.0;   //!< true camera-to-tag range, m
    bool trueInImage = false; //!< the true centre projects inside the image
    //! the vehicle state is usable: finite time, v_W, w_B and a unit q_WB (a bad row is one bad frame)
    bool valid = true;
  };

  /*!
    Read the sequence description in \e dir. Everything is checked before use: image size, tag family/id/size, dt,
    r* > 0, bMc, image bound and the camera intrinsics (positive focal lengths, principal point in the image);
    states.csv columns are found by name (each needed one must be there, none twice), every row has the header's
    number of cells, all numbers, row k is frame k, time increases, and the number of rows equals sequence.json's
    "frames". A row whose vehicle state is not finite is kept with vpFrameState::valid = false.
    \exception vpException::ioError if a file is missing or malformed (the message names the file and the value).
  */
  explicit vpAprilTagSequence(const std::string &dir);

  //! Pattern for vpVideoReader::setFileName(): dir/%06d.png.
  std::string getFramePattern() const;
  //! Path of frame \e k: dir/%06d.png with k. Reading frames by index keeps frame k paired with getState(k).
  std::string getFramePath(unsigned int k) const;
  /*!
    Read a grayscale image as the frames are read. The size in a PNG or PGM/PPM header is checked with
    vpAprilTagFeatureDetector::checkImageSize() before anything is decoded (a small file can declare a huge image).
    \exception vpException::ioError if the file cannot be read or decoded, or declares an unsupported size; any
    decoder exception comes out as a vpException.
  */
  static void readImage(const std::string &path, vpImage<unsigned char> &I);

  //! Number of frames listed in states.csv.
  unsigned int getNbFrames() const { return static_cast<unsigned int>(m_states.size()); }
  /*!
    State of frame \e k.
    \exception vpException::badValue if k is out of range.
  */
  const vpFrameState &getState(unsigned int k) const;

  const vpCameraParameters &getCameraParameters() const { return m_cam; }     //!< intrinsics of the frames
  unsigned int getWidth() const { return m_width; }                           //!< image width, pixels
  unsigned int getHeight() const { return m_height; }                         //!< image height, pixels
  double getTagSize() const { return m_tagSize; }                             //!< tag black border, m
  int getTagId() const { return m_tagId; }                                    //!< tag id of the target
  vpDetectorAprilTag::vpAprilTagFamily getFamily() const { return m_family; } //!< tag family
  double getDt() const { return m_dt; }                                       //!< control period, s
  double getRStar() const { return m_rStar; }                                 //!< desired range r*, m
  const vpHomogeneousMatrix &get_bMc() const { return m_bMc; }                //!< camera pose in the body frame
  //! Image bound [uMin, uMax, vMin, vMax] in pixels of the frames (centred; the scenario's bound scaled).
  vpColVector getImageBound() const { return m_bound; }

private:
  std::string m_dir;
  vpCameraParameters m_cam;
  unsigned int m_width = 0, m_height = 0;
  double m_tagSize = 0.0;
  int m_tagId = 0;
  vpDetectorAprilTag::vpAprilTagFamily m_family = vpDetectorAprilTag::TAG_36h11;
  double m_dt = 0.05;
  double m_rStar = 2.0;
  vpHomogeneousMatrix m_bMc;
  vpColVector m_bound;
  std::vector<vpFrameState> m_states;
};

#endif
