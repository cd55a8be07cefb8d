// The Python module `shs`: the engine's sets, densities and samplers for numpy users. Errors of
// the engine become shs.Error (its code and message); arrays are checked here (bindings.h).
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstring>
#include <string>

#include "bindings.h"
#include "shs/basis.h"
#include "shs/error.h"

namespace shs::python {

Directions ReadDirections(const py::handle& dirs, const char* where) {
  const py::array raw = py::array::ensure(dirs);
  if (!raw) {
    throw py::type_error(std::string(where) + ": dirs must be an array-like of numbers, not " +
                         Str(py::type::of(dirs).attr("__name__")));
  }
  // Integers are exact directions too ([0, 0, 1]); complex, bool or object arrays are not.
  const char kind = raw.dtype().kind();
  const bool float32 = kind == 'i' || kind == 'u' ? false : IsFloat32(raw.dtype(), where, "dirs");
  if (raw.ndim() < 1 || raw.shape(raw.ndim() - 1) != 3) {
    throw py::value_error(std::string(where) + ": dirs must have shape (..., 3), not " +
                          Str(raw.attr("shape")));
  }
  const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  Directions out;
  out.shape.assign(raw.shape(), raw.shape() + raw.ndim() - 1);
  const size_t n = static_cast<size_t>(values.size() / 3);
  out.x.resize(n);
  out.y.resize(n);
  out.z.resize(n);
  const double* w = values.data();
  for (size_t k = 0; k < n; ++k) {
    double x = w[3 * k], y = w[3 * k + 1], z = w[3 * k + 2];
    // A float32 direction is unit only to float's rounding; the engine checks double's, so it
    // is renormalized, within float's tolerance only (anything further off stays an error).
    const double norm2 = x * x + y * y + z * z;
    if (float32 && std::abs(norm2 - 1) <= double(kUnitTolerance<float>)) {
      const double scale = 1 / std::sqrt(norm2);
      x *= scale, y *= scale, z *= scale;
    }
    out.x[k] = x, out.y[k] = y, out.z[k] = z;
  }
  return out;
}

py::array_t<double> ToArray(const std::vector<double>& values,
                            const std::vector<py::ssize_t>& shape) {
  py::array_t<double> out(shape);
  if (!values.empty())
    std::memcpy(out.mutable_data(), values.data(), values.size() * sizeof(double));
  return out;
}

bool IsFloat32(const py::dtype& dtype, const char* where, const char* argument) {
  if (dtype.kind() == 'f' && (dtype.itemsize() == 4 || dtype.itemsize() == 8)) {
    return dtype.itemsize() == 4;
  }
  throw py::type_error(std::string(where) + ": " + argument + " must be float32 or float64, not " +
                       Str(dtype));
}

}  // namespace shs::python

PYBIND11_MODULE(shs, m) {
  namespace py = pybind11;
  m.doc() =
      "Importance sampling of spherical harmonic densities: numpy in, numpy out.\n\n"
      "Directions are arrays of shape (n, 3), unit vectors (x, y, z), z up; a coefficient "
      "vector of degree L has (L+1)^2 entries, index l(l+1) + m (real SH without the "
      "Condon-Shortley phase). pdfs are per steradian.";
  m.attr("__version__") = SHS_VERSION;

  // shs.Error: the engine's shs::Error, with .code its ErrorCodeName ("invalid argument", ...)
  // and .message its text.
  static py::exception<shs::Error> error(m, "Error", PyExc_RuntimeError);
  // By value: pybind11 takes a plain function of std::exception_ptr.
  py::register_exception_translator(
      [](std::exception_ptr p) {  // NOLINT(performance-unnecessary-value-param)
        try {
          if (p) std::rethrow_exception(p);
        } catch (const shs::Error& e) {
          py::object instance = py::reinterpret_borrow<py::object>(error)(e.what());
          instance.attr("code") = shs::ErrorCodeName(e.code());
          instance.attr("message") = e.what();
          PyErr_SetObject(error.ptr(), instance.ptr());
        }
      });

  m.def("simd_target", &shs::SimdTargetName,
        "The SIMD target the batch kernels dispatch to on this CPU (\"AVX3\", \"AVX2\", ...).");
  shs::python::RegisterSet(m);
  shs::python::RegisterDensity(m);
  shs::python::RegisterSampler(m);
}
