/*
 * vispnmpc Python module: ViSP types <-> numpy arrays. GPL-2.0-or-later.
 */
#include "convert.h"

#include <cmath>
#include <cstring>

namespace vispnmpc_py {
namespace {
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shapeText(const py::array &a)
{
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i)
    s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// numpy.asarray, looked up at the first conversion that needs it and kept for the life of the process.
py::handle asarray()
{
  static const py::handle f = py::object(py::module_::import("numpy").attr("asarray")).release();
  return f;
}

void checkFinite(const Array &d, const char *name)
{
  const double *p = d.data();
  for (py::ssize_t i = 0; i < d.size(); ++i)
    if (!std::isfinite(p[i]))
      throw py::value_error(std::string(name) + ": entry " + std::to_string(i) + " is not finite");
}

void checkDimensions(const py::array &a, const char *name, py::ssize_t ndim)
{
  if (a.ndim() != ndim)
    throw py::value_error(std::string(name) + ": expected a " + std::to_string(ndim) + "-D array, got shape " +
                          shapeText(a));
}

// A float64 C-contiguous view (a float64 C-contiguous numpy array itself, else a converted copy) of a real-valued
// array-like with \e ndim dimensions, every entry finite.
Array toRealArray(const py::handle &obj, const char *name, py::ssize_t ndim)
{
  if (Array::check_(obj)) {
    Array d = py::reinterpret_borrow<Array>(obj);
    checkDimensions(d, name, ndim);
    checkFinite(d, name);
    return d;
  }
  if (obj.is_none() || py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj))
    throw py::type_error(std::string(name) + ": expected an array of real numbers, got " +
                         std::string(py::str(py::type::of(obj).attr("__name__"))));
  py::array a;
  try {
    a = asarray()(obj);
  } catch (py::error_already_set &) {
    throw py::type_error(std::string(name) + ": expected an array of real numbers");
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(std::string(name) + ": expected an array of real numbers, got dtype " +
                         std::string(py::str(a.dtype())));
  checkDimensions(a, name, ndim);
  Array d = Array::ensure(a);
  checkFinite(d, name);
  return d;
}

py::array_t<double> newArray(std::vector<py::ssize_t> shape, const double *data)
{
  py::array_t<double> a(shape);
  if (a.size() > 0)
    std::memcpy(a.mutable_data(), data, sizeof(double) * static_cast<size_t>(a.size()));
  return a;
}
} // namespace

vpColVector toColVector(const py::handle &obj, const char *name, int size)
{
  const Array a = toRealArray(obj, name, 1);
  if (size >= 0 && a.shape(0) != size)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(size) + ",), got (" +
                          std::to_string(a.shape(0)) + ",)");
  vpColVector v(static_cast<unsigned int>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    v[static_cast<unsigned int>(i)] = a.data()[i];
  return v;
}

vpMatrix toMatrix(const py::handle &obj, const char *name, int rows, int cols)
{
  const Array a = toRealArray(obj, name, 2);
  if ((rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols))
    throw py::value_error(std::string(name) + ": expected shape (" + (rows >= 0 ? std::to_string(rows) : "n") + ", " +
                          (cols >= 0 ? std::to_string(cols) : "m") + "), got " + shapeText(a));
  vpMatrix M(static_cast<unsigned int>(a.shape(0)), static_cast<unsigned int>(a.shape(1)));
  if (M.size() > 0)
    std::memcpy(M.data, a.data(), sizeof(double) * M.size());
  return M;
}

vpQuaternionVector toQuaternion(const py::handle &obj, const char *name)
{
  const vpColVector q = toColVector(obj, name, 4);
  return vpQuaternionVector(q[0], q[1], q[2], q[3]);
}

vpRotationMatrix toRotation(const py::handle &obj, const char *name)
{
  const vpMatrix M = toMatrix(obj, name, 3, 3);
  vpRotationMatrix R;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      R[i][j] = M[i][j];
  if (!R.isARotationMatrix(1e-6))
    throw py::value_error(std::string(name) + ": not a rotation matrix (orthonormal, determinant +1)");
  return R;
}

vpHomogeneousMatrix toHomogeneous(const py::handle &obj, const char *name)
{
  const vpMatrix M = toMatrix(obj, name, 4, 4);
  if (std::abs(M[3][0]) > 1e-9 || std::abs(M[3][1]) > 1e-9 || std::abs(M[3][2]) > 1e-9 || std::abs(M[3][3] - 1) > 1e-9)
    throw py::value_error(std::string(name) + ": the last row of a homogeneous matrix must be (0, 0, 0, 1)");
  vpHomogeneousMatrix H;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      H[i][j] = M[i][j];
  vpRotationMatrix R;
  H.extract(R);
  if (!R.isARotationMatrix(1e-6))
    throw py::value_error(std::string(name) + ": the rotation block is not a rotation matrix");
  return H;
}

vpImage<unsigned char> toImage(const py::handle &obj, const char *name)
{
  if (!py::isinstance<py::array>(obj))
    throw py::type_error(std::string(name) + ": expected a numpy uint8 array of shape (H, W)");
  py::array a = py::reinterpret_borrow<py::array>(obj);
  if (!a.dtype().is(py::dtype::of<uint8_t>()))
    throw py::type_error(std::string(name) + ": expected dtype uint8, got " + std::string(py::str(a.dtype())));
  if (a.ndim() != 2)
    throw py::value_error(std::string(name) + ": expected a 2-D (H, W) array, got shape " + shapeText(a));
  auto c = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
  vpImage<unsigned char> I(static_cast<unsigned int>(c.shape(0)), static_cast<unsigned int>(c.shape(1)));
  if (I.getSize() > 0)
    std::memcpy(I.bitmap, c.data(), I.getSize());
  return I;
}

double toFinite(double x, const char *name)
{
  if (!std::isfinite(x))
    throw py::value_error(std::string(name) + ": must be finite");
  return x;
}

py::array_t<double> toNumpy(const vpColVector &v)
{
  return newArray({static_cast<py::ssize_t>(v.size())}, v.data);
}

py::array_t<double> toNumpy(const vpMatrix &M)
{
  return newArray({static_cast<py::ssize_t>(M.getRows()), static_cast<py::ssize_t>(M.getCols())}, M.data);
}

py::array_t<double> toNumpy(const vpRotationMatrix &R)
{
  return newArray({3, 3}, R.data);
}

py::array_t<double> toNumpy(const vpHomogeneousMatrix &M)
{
  return newArray({4, 4}, M.data);
}

py::array_t<double> toNumpy(const vpQuaternionVector &q)
{
  return newArray({4}, q.data);
}

py::array_t<double> toNumpy(const vpImagePoint &ip)
{
  const double uv[2] = {ip.get_u(), ip.get_v()};
  return newArray({2}, uv);
}

py::array_t<uint8_t> toNumpy(const vpImage<unsigned char> &I)
{
  py::array_t<uint8_t> a({static_cast<py::ssize_t>(I.getHeight()), static_cast<py::ssize_t>(I.getWidth())});
  if (I.getSize() > 0)
    std::memcpy(a.mutable_data(), I.bitmap, I.getSize());
  return a;
}
} // namespace vispnmpc_py
