// Numpy arrays into the C++ core, for the sorts._core bindings (private to
// src/python).
#pragma once

#include <string>

#include <Eigen/Core>
#include <pybind11/pybind11.h>

namespace sorts {

namespace py = pybind11;

// Inputs come in through the buffer protocol, not pybind11's numpy casters:
// the pinned numpy 2 and Debian's pybind11 2.10 disagree on the numpy C API,
// and converting a numpy array *into* Eigen / array_t calls a null API slot
// (segfault). Returning Eigen results to Python is unaffected.
inline py::buffer_info float64_buffer(const py::buffer& b, int ndim, const char* what) {
  py::buffer_info info = b.request();
  if (info.format != py::format_descriptor<double>::format() || info.ndim != ndim)
    throw py::type_error(std::string(what) + ": expected a " + std::to_string(ndim) +
                         "-D float64 array (use numpy.asarray(..., dtype=float))");
  return info;
}

inline Eigen::Matrix3Xd trajectory_from(const py::buffer& b) {
  const py::buffer_info info = float64_buffer(b, 2, "trajectory");
  if (info.shape[0] != 3) throw py::value_error("trajectory: expected shape (3, N)");
  Eigen::Matrix3Xd out(3, info.shape[1]);
  const char* base = static_cast<const char*>(info.ptr);
  for (py::ssize_t r = 0; r < 3; ++r)
    for (py::ssize_t c = 0; c < info.shape[1]; ++c)
      out(r, c) = *reinterpret_cast<const double*>(base + r * info.strides[0] + c * info.strides[1]);
  return out;
}

struct Column {  // a strided 1-D float64 view
  const char* base;
  py::ssize_t stride, size;
  double operator[](py::ssize_t i) const { return *reinterpret_cast<const double*>(base + i * stride); }
};

inline Column column_from(const py::buffer_info& info) {
  return {static_cast<const char*>(info.ptr), info.strides[0], info.shape[0]};
}

inline Eigen::VectorXd vector_from(const py::buffer& b, const char* what) {
  const Column c = column_from(float64_buffer(b, 1, what));
  Eigen::VectorXd out(c.size);
  for (py::ssize_t i = 0; i < c.size; ++i) out(i) = c[i];
  return out;
}

}  // namespace sorts
