/*
 * vispnmpc Python module: ViSP types <-> numpy arrays at the boundary, with checked shapes, dtypes and values.
 * GPL-2.0-or-later.
 */
#ifndef VISPNMPC_PYTHON_CONVERT_H
#define VISPNMPC_PYTHON_CONVERT_H

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpRotationMatrix.h>

namespace vispnmpc_py {
namespace py = pybind11;

// Python -> ViSP. Every converter raises TypeError for a non-numeric input (strings, objects, complex, bool) and
// ValueError for a wrong shape or a NaN / infinite value; the message names the argument. A float64 C-contiguous
// numpy array is read in place; any other array-like is converted by numpy.asarray first.

//! 1-D array-like of real numbers; \e size >= 0 requires that many entries.
vpColVector toColVector(const py::handle &obj, const char *name, int size = -1);
//! 2-D array-like of real numbers; \e rows, \e cols >= 0 require that shape.
vpMatrix toMatrix(const py::handle &obj, const char *name, int rows = -1, int cols = -1);
//! Quaternion (x, y, z, w), 4 finite entries.
vpQuaternionVector toQuaternion(const py::handle &obj, const char *name);
//! 3x3 rotation matrix (orthonormal, determinant +1, within 1e-6).
vpRotationMatrix toRotation(const py::handle &obj, const char *name);
//! 4x4 homogeneous transformation (rotation block as toRotation(), last row (0, 0, 0, 1)).
vpHomogeneousMatrix toHomogeneous(const py::handle &obj, const char *name);
//! Grayscale image: a 2-D uint8 array (H, W); TypeError for another dtype.
vpImage<unsigned char> toImage(const py::handle &obj, const char *name);
//! A finite real number.
double toFinite(double x, const char *name);

// ViSP -> numpy (new arrays, float64).
py::array_t<double> toNumpy(const vpColVector &v);
py::array_t<double> toNumpy(const vpMatrix &M);
py::array_t<double> toNumpy(const vpRotationMatrix &R);
py::array_t<double> toNumpy(const vpHomogeneousMatrix &M);
py::array_t<double> toNumpy(const vpQuaternionVector &q);
//! An image point as (u, v) = (column, row) pixels.
py::array_t<double> toNumpy(const vpImagePoint &ip);
py::array_t<uint8_t> toNumpy(const vpImage<unsigned char> &I);
} // namespace vispnmpc_py

#endif
